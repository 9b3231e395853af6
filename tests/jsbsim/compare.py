#!/usr/bin/env python3
"""Compare `flightlin actions` on a JSBSim aircraft with JSBSim itself.

    python3 tests/jsbsim/compare.py AIRCRAFT [--n 1000] [--seed 1] [--tol 1e-9]
        [--flightlin target/release/flightlin] [--json]

Random states (wide alpha, beta, rates, commands; engines off) go to
`reference.py` (JSBSim, see README.md) and to `flightlin actions` with
JSBSim's own density and speed of sound at each altitude. The aerodynamic
force and moment about the CG must agree to `tol`, relative to each
vector's norm (floored at 1e-6 of qbar S and qbar S cbar, for the states
where the vector nearly vanishes). States where JSBSim's repeated
evaluation does not settle (a flight-control loop that its iteration does
not converge) have no steady state to compare with: they are counted and
left out, at most a fraction of them (--max-unsettled, 0.1). Prints one JSON summary line; exit
status 1 when a state differs by more than `tol`, 2 on a harness failure.
"""
import argparse
import json
import math
import os
import random
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
FT = 0.3048
SLUG_FT3 = 14.593902937206364 / FT**3
LBF = 4.4482216152605


def states(n, seed, aircraft):
    rng = random.Random(seed)
    out = []
    for _ in range(n):
        st = {
            "altitude": rng.uniform(0.0, 11000.0),
            "airspeed": rng.uniform(20.0, 260.0),
            "alpha": rng.uniform(-0.35, 0.6),
            "beta": rng.uniform(-0.35, 0.35),
            "p": rng.uniform(-1.0, 1.0),
            "q": rng.uniform(-0.6, 0.6),
            "r": rng.uniform(-0.6, 0.6),
            "phi": 0.0, "theta": 0.0, "psi": 0.0,
            "controls": {
                "fcs/elevator-cmd-norm": rng.uniform(-1, 1),
                "fcs/aileron-cmd-norm": rng.uniform(-1, 1),
                "fcs/rudder-cmd-norm": rng.uniform(-1, 1),
            },
        }
        out.append(st)
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("aircraft")
    ap.add_argument("--n", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--tol", type=float, default=1e-9)
    ap.add_argument("--flightlin", default=os.path.join(HERE, "..", "..", "target", "release", "flightlin"))
    ap.add_argument("--max-unsettled", type=float, default=0.1,
                    help="the largest fraction of states JSBSim may leave unsettled")
    ap.add_argument("--set", action="append", default=[], help="PROPERTY=VALUE held in both")
    args = ap.parse_args()
    import jsbsim
    root = jsbsim.get_default_root_dir()
    xml = os.path.join(root, "aircraft", args.aircraft, args.aircraft + ".xml")
    held = {}
    for s in args.set:
        k, v = s.split("=", 1)
        held[k] = float(v)
    sts = states(args.n, args.seed, args.aircraft)
    for st in sts:
        st["engines"] = "off"
        if held:
            st["set"] = held
    ref_in = "".join(json.dumps(s) + "\n" for s in sts)
    ref = subprocess.run([sys.executable, os.path.join(HERE, "reference.py"), args.aircraft],
                         input=ref_in, capture_output=True, text=True)
    if ref.returncode != 0:
        print(json.dumps({"aircraft": args.aircraft, "error": "reference.py failed: " + ref.stderr[-500:]}))
        return 2
    refs = [json.loads(l) for l in ref.stdout.splitlines() if l.strip()]
    fl_in = []
    for st, r in zip(sts, refs):
        if "error" in r:
            print(json.dumps({"aircraft": args.aircraft, "error": "JSBSim: " + r["error"]}))
            return 2
        q = {k: v for k, v in st.items() if k != "engines"}
        q["rho"] = r["properties"]["atmosphere/rho-slugs_ft3"] * SLUG_FT3
        q["speed_of_sound"] = r["properties"]["atmosphere/a-fps"] * FT
        fl_in.append(json.dumps(q) + "\n")
    cmd = [args.flightlin, "actions", xml, "--points", "-"]
    fl = subprocess.run(cmd, input="".join(fl_in), capture_output=True, text=True)
    if fl.returncode != 0:
        print(json.dumps({"aircraft": args.aircraft, "error": "flightlin: " + fl.stderr.strip()}))
        return 2
    outs = [json.loads(l) for l in fl.stdout.splitlines() if l.strip()]
    worst = {"force": 0.0, "moment": 0.0}
    where = {}
    unsettled = 0
    nonfinite = 0
    for i, (st, r, o) in enumerate(zip(sts, refs, outs)):
        if not r.get("settled", False):
            # JSBSim's repeated evaluation did not reach a steady state (a
            # flight-control loop that does not converge by iteration):
            # there is no steady value to compare with
            unsettled += 1
            continue
        if any(x is None for x in o["aero_force"] + o["aero_moment"]):
            nonfinite += 1
            worst["force"] = math.inf
            where["force"] = {"index": i, "state": st, "flightlin": o["aero_force"], "jsbsim": r["aero_force"]}
            continue
        p = r["properties"]
        qs = p["aero/qbar-psf"] * LBF / FT**2 * o.get("_s", 1.0)
        for key, kind in (("aero_force", "force"), ("aero_moment", "moment")):
            a, b = o[key], r[key]
            norm = math.sqrt(sum(x * x for x in b))
            floor = 1e-6 * max(qs, 1e-300)
            err = max(abs(x - y) for x, y in zip(a, b)) / max(norm, floor)
            if err > worst[kind]:
                worst[kind] = err
                where[kind] = {"index": i, "state": st, "flightlin": a, "jsbsim": b}
    # at most a fraction of the states may be without JSBSim's steady state
    ok = max(worst.values()) <= args.tol and unsettled <= args.max_unsettled * len(outs)
    summary = {"aircraft": args.aircraft, "states": len(outs), "max_rel_force": worst["force"],
               "max_rel_moment": worst["moment"], "unsettled": unsettled,
               "nonfinite": nonfinite, "ok": ok}
    if not ok:
        summary["worst"] = where
    print(json.dumps(summary))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
