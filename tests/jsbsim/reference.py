#!/usr/bin/env python3
"""JSBSim 1.3.x reference harness: evaluate aerodynamic forces/moments of a
shipped aircraft at a given state without stepping time.

Usage:
    python3 tests/jsbsim/reference.py AIRCRAFT [--root DIR] [--reuse]

Reads one JSON object per stdin line, writes one JSON object per stdout line.
See README.md next to this file for the recipe and the JSBSim quirks.
"""

import argparse
import json
import math
import os
import sys
import time

import jsbsim

FT = 0.3048                      # m per ft (exact)
LBF = 4.4482216152605            # N per lbf
LBFFT = 1.3558179483314004       # N m per lbf ft
SLUG = 14.593902937206364        # kg per slug

MAX_ITER = 50                    # max settling run_ic() calls per state

BASE_PROPS = [
    "aero/alpha-rad", "aero/beta-rad", "aero/qbar-psf",
    "aero/alphadot-rad_sec", "aero/betadot-rad_sec",
    "velocities/u-aero-fps", "velocities/v-aero-fps", "velocities/w-aero-fps",
    "velocities/p-aero-rad_sec", "velocities/q-aero-rad_sec",
    "velocities/r-aero-rad_sec",
    "velocities/mach", "velocities/vt-fps",
    "atmosphere/rho-slugs_ft3", "atmosphere/a-fps",
    "aero/h_b-mac-ft", "aero/h_b-cg-ft", "position/h-agl-ft",
    "aero/cl-squared",
    "fcs/elevator-pos-rad", "fcs/left-aileron-pos-rad", "fcs/rudder-pos-rad",
]

FORCE_PROPS = [
    "forces/fbx-aero-lbs", "forces/fby-aero-lbs", "forces/fbz-aero-lbs",
    "moments/l-aero-lbsft", "moments/m-aero-lbsft", "moments/n-aero-lbsft",
    "forces/fbx-prop-lbs", "forces/fby-prop-lbs", "forces/fbz-prop-lbs",
    "moments/l-prop-lbsft", "moments/m-prop-lbsft", "moments/n-prop-lbsft",
]

MASS_PROPS = [
    "inertia/mass-slugs", "inertia/weight-lbs",
    "inertia/cg-x-in", "inertia/cg-y-in", "inertia/cg-z-in",
    "inertia/ixx-slugs_ft2", "inertia/iyy-slugs_ft2", "inertia/izz-slugs_ft2",
    "inertia/ixy-slugs_ft2", "inertia/ixz-slugs_ft2", "inertia/iyz-slugs_ft2",
]

STATE_KEYS = ["altitude", "airspeed", "alpha", "beta", "p", "q", "r",
              "phi", "theta", "psi"]


def jnum(x):
    """JSON-safe float (NaN/inf -> None). repr() round-trips exactly."""
    x = float(x)
    return x if math.isfinite(x) else None


class Harness:
    def __init__(self, aircraft, root, fresh=True):
        self.aircraft = aircraft
        self.root = root
        self.fresh = fresh
        self.fdm = None
        self.locked = []          # property nodes whose WRITE attr we cleared
        self.used = False
        self.new_fdm()

    def new_fdm(self):
        fdm = jsbsim.FGFDMExec(self.root, None)
        fdm.set_debug_level(0)
        fdm.disable_output()      # some aircraft declare <output> files
        if not fdm.load_model(self.aircraft):
            raise RuntimeError("cannot load model %r" % self.aircraft)
        fdm.disable_output()
        self.fdm = fdm
        self.pm = fdm.get_property_manager()
        self.locked = []
        self.aero_fcs_names = None

    # -- property helpers -------------------------------------------------
    def node(self, name, create=False):
        return self.pm.get_node(name, create)

    def unlock_all(self):
        for n in self.locked:
            n.set_attribute(jsbsim.Attribute.WRITE, True)
        self.locked = []

    def hold(self, held):
        """Write the held values and make the nodes read-only so that FCS
        components (which write their outputs via setDoubleValue) cannot
        overwrite them during run_ic()."""
        for name, val in held.items():
            n = self.node(name, True)
            n.set_attribute(jsbsim.Attribute.WRITE, True)
            n.set_double_value(float(val))
            n.set_attribute(jsbsim.Attribute.WRITE, False)
            self.locked.append(n)

    def catalog(self, prefixes):
        out = {}
        if self.aero_fcs_names is None:
            names = []
            for line in self.fdm.get_property_catalog():
                name = line.split(" (")[0].strip()
                if name.startswith(("aero/", "fcs/")):
                    names.append(name)
            self.aero_fcs_names = names
        for name in self.aero_fcs_names:
            if name.startswith(prefixes):
                try:
                    out[name] = jnum(self.fdm[name])
                except Exception:
                    pass
        return out

    # -- evaluation -------------------------------------------------------
    def snapshot(self, extra):
        f = self.fdm
        return tuple(f[p] if self.pm.hasNode(p) else 0.0 for p in FORCE_PROPS + BASE_PROPS + extra)

    def evaluate(self, st):
        t0 = time.perf_counter()
        if self.fresh and self.used:
            self.new_fdm()
        self.used = True
        f = self.fdm
        self.unlock_all()

        adot = float(st.get("alphadot", 0.0))
        bdot = float(st.get("betadot", 0.0))
        if adot != 0.0 or bdot != 0.0:
            return {"error": "nonzero alphadot/betadot is not supported: with "
                    "forces/hold-down=1 JSBSim zeroes udot/vdot/wdot, hence "
                    "aero/alphadot-rad_sec and aero/betadot-rad_sec are "
                    "exactly 0 (read-only derived properties)"}
        missing = [k for k in STATE_KEYS if k not in st]
        if missing:
            return {"error": "missing keys: %s" % missing}

        controls = st.get("controls", {}) or {}
        held = st.get("set", {}) or {}
        read_req = list(st.get("read", []) or [])
        read = [n for n in read_req if self.pm.hasNode(n)]
        unknown = [n for n in read_req if n not in read]
        engines = st.get("engines", "steady")  # "steady" | "running" | "off"

        # 1. initial conditions (ft, fps, rad)
        f["ic/terrain-elevation-ft"] = 0.0
        f["ic/h-sl-ft"] = st["altitude"] / FT
        f["ic/vt-fps"] = st["airspeed"] / FT
        f["ic/alpha-rad"] = st["alpha"]
        f["ic/beta-rad"] = st["beta"]
        f["ic/p-rad_sec"] = st["p"]
        f["ic/q-rad_sec"] = st["q"]
        f["ic/r-rad_sec"] = st["r"]
        f["ic/phi-rad"] = st["phi"]
        f["ic/theta-rad"] = st["theta"]
        f["ic/psi-true-rad"] = st["psi"]

        # 2. reset every model (FCS filter/actuator/integrator histories,
        #    engines, tanks, commands) so that the result does not depend on
        #    previously evaluated states; RunIC is executed later.
        f.set_trim_status(False)
        f.reset_to_initial_conditions(2)  # 2 = DONT_EXECUTE_RUN_IC
        f["forces/hold-down"] = 1         # udot=vdot=wdot=0 -> alphadot=0

        for k, v in controls.items():
            f[k] = float(v)
        self.hold(held)

        # 3. trim status: actuators/kinematics/delays pass through in one
        #    evaluation (otherwise they advance by the channel dt per Run()).
        f.set_trim_status(True)
        f.run_ic()
        if engines in ("steady", "running"):
            f["propulsion/set-running"] = -1
        # 4. settle: iterate run_ic() until every output is bit-identical.
        settled = False
        prev = None
        n_iter = 0
        steady_done = engines != "steady"
        for n_iter in range(1, MAX_ITER + 1):
            f.run_ic()
            cur = self.snapshot(read)
            if cur == prev:
                if not steady_done:
                    # engines: time-march to steady thrust (FGPropulsion::
                    # GetSteadyState, dt=0.5 s, in trim mode), then re-settle
                    f.get_propulsion().get_steady_state()
                    steady_done = True
                    prev = None
                    continue
                settled = True
                break
            prev = cur
        f.set_trim_status(False)

        g = lambda p: f[p] if self.pm.hasNode(p) else 0.0
        out = {
            "aero_force": [g("forces/fbx-aero-lbs") * LBF,
                           g("forces/fby-aero-lbs") * LBF,
                           g("forces/fbz-aero-lbs") * LBF],
            "aero_moment": [g("moments/l-aero-lbsft") * LBFFT,
                            g("moments/m-aero-lbsft") * LBFFT,
                            g("moments/n-aero-lbsft") * LBFFT],
            "thrust_force": [g("forces/fbx-prop-lbs") * LBF,
                             g("forces/fby-prop-lbs") * LBF,
                             g("forces/fbz-prop-lbs") * LBF],
            "thrust_moment": [g("moments/l-prop-lbsft") * LBFFT,
                              g("moments/m-prop-lbsft") * LBFFT,
                              g("moments/n-prop-lbsft") * LBFFT],
            "mass": g("inertia/mass-slugs") * SLUG,
            "weight_lbs": g("inertia/weight-lbs"),
            "cg": [g("inertia/cg-x-in"), g("inertia/cg-y-in"),
                   g("inertia/cg-z-in")],
            "inertia": {k: g("inertia/%s-slugs_ft2" % k)
                        for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")},
            "properties": dict({p: g(p) for p in BASE_PROPS + read},
                               **{n: None for n in unknown}),
            "settled": settled,
            "iterations": n_iter,
            "engines": engines,
        }
        if unknown:
            out["unknown_properties"] = unknown
        if st.get("dump"):
            out["catalog"] = self.catalog(("aero/", "fcs/"))
        out["time_s"] = time.perf_counter() - t0
        return sanitize(out)


def sanitize(o):
    if isinstance(o, float):
        return jnum(o)
    if isinstance(o, dict):
        return {k: sanitize(v) for k, v in o.items()}
    if isinstance(o, list):
        return [sanitize(v) for v in o]
    return o


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("aircraft")
    ap.add_argument("--root", default=jsbsim.get_default_root_dir())
    ap.add_argument("--reuse", action="store_true",
                    help="reuse one FGFDMExec for all states (about 2x faster, "
                    "but results then depend on the previous state at the "
                    "1e-14 relative level through FGInitialCondition "
                    "round-off; default: fresh FGFDMExec per state, "
                    "bit-for-bit reproducible)")
    args = ap.parse_args()

    # JSBSim writes banners/diagnostics to stdout: keep stdout for JSON only.
    real_stdout = os.fdopen(os.dup(1), "w")
    os.dup2(2, 1)

    h = Harness(args.aircraft, args.root, fresh=not args.reuse)
    for line in sys.stdin:
        line = line.strip()
        if not line:
            continue
        try:
            res = h.evaluate(json.loads(line))
        except Exception as e:  # keep one output line per input line
            res = {"error": "%s: %s" % (type(e).__name__, e)}
        sys.stdout.flush()
        real_stdout.write(json.dumps(res) + "\n")
        real_stdout.flush()


if __name__ == "__main__":
    main()
