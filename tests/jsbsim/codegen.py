#!/usr/bin/env python3
"""The generated C of a JSBSim aircraft (`flightlin codegen`) against the
crate's own numbers, through the command line.

    python3 tests/jsbsim/codegen.py AIRCRAFT [--n 1000] [--trims 1000]
        [--min-trims 0] [--fd-n 200] [--seed 1] [--tol 1e-13]
        [--flightlin target/release/flightlin] [--cc cc] [--root DIR]
        [--keep DIR]

`flightlin codegen ROOT/aircraft/A/A.xml --lang c` is compiled with
`cc -std=c99 -Wall -Wextra -Werror -pedantic -O2 -fPIC` (a warning fails)
into a shared library that this script calls through ctypes. The crate's
numbers come from the binary alone (the generated functions are traced at a
fixed density: no altitude, sea level's speed of sound, so every command
below runs at `--density` / `rho` with altitude 0 and 340.29398 m/s):

* at `--n` random points `(x', x, u, rho)` (alpha -0.35..0.6, beta
  +-0.35, rates, attitude, accelerations, alphadot and betadot, every
  command -1..1, thrust, density 0.3..1.3): `NAME_actions` against
  `flightlin actions` (aerodynamic plus propulsive force and moment), and
  `NAME_residual` against (2.36a-i) with those actions and the crate's mass
  properties (`MASS`, `G` of `flightlin codegen --lang rust`); and
  `NAME_trim_level` at as many random `(alpha, de, dT; V, gamma, rho)`
  against the same rows scaled to accelerations;
* at `--trims` random trims (`flightlin linearize --density RHO --format
  json`: level, climbing, pull-up, turning and sideslipping references,
  each kind where the crate trims it): `M`, `K`, `U`, `A`, `B` of
  `NAME_state_space` at the trim against the crate's dual-number ones,
  `NAME_actions_jacobian` against the same (its columns but `rho`, from
  `M`, `K`, `U` less the rigid-body terms), `NAME_trim_level` vanishing at
  the level and climbing trims and `NAME_trim_level_jacobian` against
  `K`, `U` there;
* at `--fd-n` of the random points: `NAME_actions_jacobian` against
  central differences of `flightlin actions` (the crate's values) in its
  inputs, to finite-difference accuracy (1e-6; a column whose forward and
  backward differences disagree, a kink inside the step, is skipped and
  counted). This is the only check of the derivatives away from trims,
  and for an aircraft the crate does not trim (the c172p) the only one.

Every exact comparison is the largest difference relative to the largest
entry of the crate's value, as `tests/all/codegen.rs` compares the
trainer, to `--tol` (1e-13). Prints one JSON summary line with the worst
differences; exit status 1 when a comparison fails or fewer than
`--min-trims` trims converged, 2 on a harness failure (a compiler error
is a failure: 1).
"""
import argparse
import cmath
import ctypes
import json
import math
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
# the speed of sound of a condition at a fixed density (flightlin's
# aero::jsbsim::catalogue::SEA_LEVEL_SPEED_OF_SOUND), as the generated code
# is traced
SOUND = 340.29398
INPUTS = ["thrust-input-N", "fcs/elevator-cmd-norm", "fcs/aileron-cmd-norm", "fcs/rudder-cmd-norm"]
CFLAGS = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-O2", "-fPIC"]
FD_TOL = 1e-6


class Failure(Exception):
    """A harness failure (exit status 2)."""


def run(cmd, stdin=None):
    r = subprocess.run(cmd, input=stdin, capture_output=True, text=True)
    return r.returncode, r.stdout, r.stderr


# ---- the generated library -------------------------------------------------

D = ctypes.c_double


def arr(n, values=None):
    a = (D * n)()
    if values is not None:
        for i, v in enumerate(values):
            a[i] = v
    return a


class Generated:
    """The compiled `gen_*` functions."""

    def __init__(self, so):
        self.lib = ctypes.CDLL(so)

    def _point(self, xd, x, u):
        return arr(9, xd), arr(9, x), arr(4, u)

    def residual(self, xd, x, u, rho):
        F = arr(9)
        s = self.lib.gen_residual(*self._point(xd, x, u), D(rho), F)
        return s, list(F)

    def state_space(self, xd, x, u, rho):
        M, K, U, A, B = arr(81), arr(81), arr(36), arr(81), arr(36)
        s = self.lib.gen_state_space(*self._point(xd, x, u), D(rho), M, K, U, A, B)
        return s, [list(M), list(K), list(U), list(A), list(B)]

    def actions(self, xd, x, u, rho):
        FM = arr(6)
        s = self.lib.gen_actions(*self._point(xd, x, u), D(rho), FM)
        return s, list(FM)

    def actions_jacobian(self, xd, x, u, rho):
        FM, J = arr(6), arr(84)
        s = self.lib.gen_actions_jacobian(*self._point(xd, x, u), D(rho), FM, J)
        return s, list(FM), [list(J[14 * i:14 * i + 14]) for i in range(6)]

    def domain(self, x, u, rho):
        return self.lib.gen_domain(arr(9, x), arr(4, u), D(rho))

    def trim_level(self, z, p, jacobian=False):
        r = arr(3)
        if jacobian:
            J = arr(9)
            s = self.lib.gen_trim_level_jacobian(arr(3, z), arr(3, p), r, J)
            return s, list(r), [list(J[3 * i:3 * i + 3]) for i in range(3)]
        s = self.lib.gen_trim_level(arr(3, z), arr(3, p), r)
        return s, list(r)


def build(flightlin, xml, root, work, cc):
    """Generate, compile (strict flags) and load the C; the crate's mass
    properties and gravity from the generated Rust."""
    c = os.path.join(work, "gen.c")
    code, _, err = run([flightlin, "codegen", xml, "--jsbsim-root", root, "--lang", "c",
                        "--name", "gen", "--out", c])
    if code != 0:
        raise Failure("flightlin codegen: " + err.strip())
    obj, so = os.path.join(work, "gen.o"), os.path.join(work, "libgen.so")
    code, _, err = run([cc] + CFLAGS + ["-c", c, "-o", obj])
    if code != 0:
        return None, "the generated C does not compile cleanly: " + err.strip()[:2000]
    code, _, err = run([cc, "-shared", obj, "-o", so, "-lm"])
    if code != 0:
        raise Failure("link: " + err.strip())
    code, rust, err = run([flightlin, "codegen", xml, "--jsbsim-root", root, "--lang", "rust",
                           "--name", "gen"])
    if code != 0:
        raise Failure("flightlin codegen --lang rust: " + err.strip())
    mass = re.search(r"pub const MASS: \[f64; 5\] = \[([^\]]*)\];", rust)
    g = re.search(r"pub const G: f64 = ([^;]*);", rust)
    if not (mass and g):
        raise Failure("no MASS or G in the generated Rust")
    m, jx, jy, jz, jxz = (float(v) for v in mass.group(1).split(","))
    J = [[jx, 0.0, -jxz], [0.0, jy, 0.0], [-jxz, 0.0, jz]]
    return (Generated(so), (m, J, float(g.group(1)))), None


# ---- the rigid-body equations (2.36a-i), as src/model/equations.rs --------

def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def matvec(A, v):
    return [sum(A[i][k] * v[k] for k in range(3)) for i in range(3)]


def residual_ref(mp, xd, x, act):
    """F of (2.36a-i) with the actions `act` (X, Y, Z, L, M, N)."""
    m, J, g = mp
    v, om, vd, omd = x[0:3], x[3:6], xd[0:3], xd[3:6]
    phi, th = x[6], x[7]
    sf, cf, st, ct = math.sin(phi), math.cos(phi), math.sin(th), math.cos(th)
    w = m * g
    fg = [-st * w, ct * sf * w, ct * cf * w]
    c = cross(om, v)
    ti = [(vd[i] + c[i]) * m for i in range(3)]
    jw, jwd = matvec(J, om), matvec(J, omd)
    cw = cross(om, jw)
    ri = [jwd[i] + cw[i] for i in range(3)]
    ed = xd[6:9]
    se = [ed[0] - st * ed[2], cf * ed[1] + ct * sf * ed[2], -sf * ed[1] + ct * cf * ed[2]]
    return ([ti[i] - act[i] - fg[i] for i in range(3)]
            + [ri[i] - act[3 + i] for i in range(3)]
            + [se[i] - om[i] for i in range(3)])


def inv3(A):
    (a, b, c), (d, e, f), (g, h, i) = A
    det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)
    return [[(e * i - f * h) / det, (c * h - b * i) / det, (b * f - c * e) / det],
            [(f * g - d * i) / det, (a * i - c * g) / det, (c * d - a * f) / det],
            [(d * h - e * g) / det, (b * g - a * h) / det, (a * e - b * d) / det]]


def scaled(mp, rows):
    """The dynamic rows (6) scaled to accelerations: forces over m, moments
    through J^-1 (the trim's RowScale)."""
    m, J, _ = mp
    ji = inv3(J)
    return [rows[i] / m for i in range(3)] + matvec(ji, rows[3:6])


def skew(a):
    return [[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]]


def rigid_jacobian(mp, x):
    """d(rigid-body terms of rows 0-5)/d(U, V, W, p, q, r) (6 x 6) and
    d/d(U', V', W') (6 x 3): what M, K hold besides the actions."""
    m, J, _ = mp
    v, om = x[0:3], x[3:6]
    wx, vx = skew(om), skew(v)
    jwx = skew(matvec(J, om))
    wxj = [[sum(wx[i][k] * J[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
    dv = [[m * wx[i][j] for j in range(3)] + [-m * vx[i][j] for j in range(3)] for i in range(3)]
    dv += [[0.0] * 3 + [wxj[i][j] - jwx[i][j] for j in range(3)] for i in range(3)]
    dvd = [[m if i == j else 0.0 for j in range(3)] for i in range(3)] + [[0.0] * 3] * 3
    return dv, dvd


# ---- points ------------------------------------------------------------------

def air(s, trig=math):
    """The CLI point s = (V, alpha, beta, p, q, r, alphadot, betadot, dT,
    de, da, dr, rho) as the generated functions' arguments (v, omega, v',
    u, rho), as `flightlin actions` builds its air data (body_velocity, v'
    at constant airspeed)."""
    V, a, b = s[0], s[1], s[2]
    sa, ca, sb, cb = trig.sin(a), trig.cos(a), trig.sin(b), trig.cos(b)
    uw = V * cb
    uwd = -V * sb * s[7]
    v = [V * ca * cb, V * sb, V * sa * cb]
    vd = [uwd * ca - uw * sa * s[6], V * cb * s[7], uwd * sa + uw * ca * s[6]]
    return v + list(s[3:6]) + vd + list(s[8:12]) + [s[12]]


def cli_line(s):
    return json.dumps({
        "altitude": 0.0, "airspeed": s[0], "alpha": s[1], "beta": s[2],
        "p": s[3], "q": s[4], "r": s[5], "alphadot": s[6], "betadot": s[7],
        "rho": s[12], "speed_of_sound": SOUND,
        "controls": dict(zip(INPUTS, s[8:12])),
    })


def random_points(rng, n, thrust_max):
    """(s, xd, x, u): the CLI point, and the generated functions' arguments
    with a random attitude, angular accelerations and Euler rates."""
    out = []
    for _ in range(n):
        s = [rng.uniform(20.0, 260.0), rng.uniform(-0.35, 0.6), rng.uniform(-0.35, 0.35),
             rng.uniform(-1.0, 1.0), rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6),
             rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5),
             rng.uniform(0.0, thrust_max), rng.uniform(-1, 1), rng.uniform(-1, 1),
             rng.uniform(-1, 1), rng.uniform(0.3, 1.3)]
        a = air(s)
        x = a[0:6] + [rng.uniform(-1.5, 1.5), rng.uniform(-1.2, 1.2), rng.uniform(-3.0, 3.0)]
        xd = a[6:9] + [rng.uniform(-5.0, 5.0) for _ in range(3)] + [rng.uniform(-1.0, 1.0) for _ in range(3)]
        out.append((s, xd, x, a[9:13]))
    return out


def level_point(z, p):
    """The level kernel's state and controls (wings level, no sideslip,
    theta = alpha + gamma) as the CLI point and the arguments."""
    alpha, de, dT = z
    V, gamma, rho = p
    s = [V, alpha, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, dT, de, 0.0, 0.0, rho]
    a = air(s)
    return s, [0.0] * 9, a[0:6] + [0.0, alpha + gamma, 0.0], a[9:13]


def actions_of(flightlin, xml, root, lines):
    """The crate's actions (aero plus thrust) at the CLI points."""
    code, out, err = run([flightlin, "actions", xml, "--jsbsim-root", root, "--points", "-"],
                         "".join(l + "\n" for l in lines))
    if code != 0:
        raise Failure("flightlin actions: " + err.strip())
    res = []
    for l in out.splitlines():
        if l.strip():
            o = json.loads(l)
            f = [a + b for a, b in zip(o["aero_force"], o["thrust_force"])]
            mo = [a + b for a, b in zip(o["aero_moment"], o["thrust_moment"])]
            res.append((f + mo, o["mass"]))
    if len(res) != len(lines):
        raise Failure(f"flightlin actions: {len(res)} lines for {len(lines)} points")
    return res


def rel(a, b):
    """Largest difference relative to the largest entry of b (as
    tests/all/codegen.rs)."""
    big = max(max(abs(y) for y in b), 1e-300)
    return max(abs(x - y) for x, y in zip(a, b)) / big


def flat(rows):
    return [v for r in rows for v in r]


# ---- trims -------------------------------------------------------------------

def random_condition(rng, aircraft):
    """A random reference for `flightlin linearize`: its kind, the options,
    and the level kernel's parameters (V, gamma, rho) for a level or
    climbing one (else None)."""
    if aircraft == "c172p":
        V, rho = rng.uniform(35.0, 65.0), rng.uniform(0.8, 1.225)
    else:
        V, rho = rng.uniform(120.0, 250.0), rng.uniform(0.35, 1.225)
    kind = rng.choice(["level", "climb", "pull-up", "turn", "sideslip"])
    opts = ["--speed", repr(V), "--density", repr(rho)]
    gamma = 0.0
    if kind == "climb":
        gamma = rng.uniform(-0.08, 0.08)
        opts += ["--gamma", repr(gamma)]
    elif kind == "pull-up":
        opts += ["--pull-up", repr(rng.uniform(0.7, 1.8))]
    elif kind == "turn":
        opts += ["--turn-rate", repr(rng.uniform(-0.04, 0.04))]
    elif kind == "sideslip":
        opts += ["--sideslip", repr(rng.uniform(-0.05, 0.05))]
    level = (V, gamma, rho) if kind in ("level", "climb") else None
    return kind, opts, level


def reference_xdot(x):
    """x0' = (0, 0, 0, 0, 0, 0, S321^-1 omega0) (linearize::reference_xdot)."""
    phi, th = x[6], x[7]
    sf, cf, tt, ct = math.sin(phi), math.cos(phi), math.tan(th), math.cos(th)
    p, q, r = x[3:6]
    return [0.0] * 6 + [p + sf * tt * q + cf * tt * r, cf * q - sf * r, (sf * q + cf * r) / ct]


# ---- main --------------------------------------------------------------------

def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("aircraft")
    ap.add_argument("--n", type=int, default=1000)
    ap.add_argument("--trims", type=int, default=1000)
    ap.add_argument("--min-trims", type=int, default=0)
    ap.add_argument("--fd-n", type=int, default=200)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--tol", type=float, default=1e-13)
    ap.add_argument("--flightlin", default=os.path.join(HERE, "..", "..", "target", "release", "flightlin"))
    ap.add_argument("--cc", default=os.environ.get("CC", "cc"))
    ap.add_argument("--root", help="the JSBSim root (default: the jsbsim package's)")
    ap.add_argument("--keep", help="build in this directory and keep it")
    args = ap.parse_args()
    root = args.root
    if root is None:
        import jsbsim
        root = jsbsim.get_default_root_dir()
    xml = os.path.join(root, "aircraft", args.aircraft, args.aircraft + ".xml")
    work = args.keep or tempfile.mkdtemp(prefix="flightlin-codegen-")
    os.makedirs(work, exist_ok=True)
    summary = {"aircraft": args.aircraft}
    try:
        built, err = build(args.flightlin, xml, root, work, args.cc)
        if built is None:
            summary.update(ok=False, error=err)
            print(json.dumps(summary))
            return 1
        gen, mp = built
        ok, worst, where = check(args, xml, root, gen, mp, summary)
    except Failure as e:
        summary["error"] = str(e)
        print(json.dumps(summary))
        return 2
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)
    summary["worst_rel"] = worst
    exact = [e for k, e in worst.items() if k != "trim_level_at_trim"]
    summary["worst_exact"] = max(exact) if exact else None
    summary["ok"] = ok
    if not ok:
        summary["where"] = where
    print(json.dumps(summary))
    return 0 if ok else 1


def check(args, xml, root, gen, mp, summary):
    rng = random.Random(args.seed)
    m = mp[0]
    worst, where, bad = {}, {}, []

    def score(key, e, at):
        # the largest difference of each kind, and where (a NaN sticks)
        if key not in worst or math.isnan(e) or e > worst[key]:
            if not math.isnan(worst.get(key, 0.0)):
                worst[key], where[key] = e, at

    # random points: actions, residual; random level-kernel points
    pts = random_points(rng, args.n, 0.5 * m * mp[2])
    kz = [([rng.uniform(-0.3, 0.5), rng.uniform(-1, 1), rng.uniform(0.0, 0.3 * m * mp[2])],
           [rng.uniform(20.0, 260.0), rng.uniform(-0.2, 0.2), rng.uniform(0.3, 1.3)])
          for _ in range(args.n)]
    kpts = [level_point(z, p) for z, p in kz]
    crate = actions_of(args.flightlin, xml, root, [cli_line(p[0]) for p in pts + kpts])
    if abs(crate[0][1] - m) > 1e-12 * m:
        bad.append(f"MASS {m} is not the crate's mass {crate[0][1]}")
    domain_outside = 0
    for (s, xd, x, u), (act, _) in zip(pts, crate[:args.n]):
        st, ga = gen.actions(xd, x, u, s[12])
        sr, gf = gen.residual(xd, x, u, s[12])
        if st or sr:
            bad.append(f"status {st} {sr} at {s}")
        domain_outside += gen.domain(x, u, s[12]) != 0
        score("actions", rel(ga, act), s)
        score("F", rel(gf, residual_ref(mp, xd, x, act)), s)
    for (z, p), (s, xd, x, u), (act, _) in zip(kz, kpts, crate[args.n:]):
        st, r = gen.trim_level(z, p)
        if st:
            bad.append(f"trim_level status {st} at {z} {p}")
        rows = scaled(mp, residual_ref(mp, xd, x, act))
        score("trim_level", rel(r, [rows[0], rows[2], rows[4]]), (z, p))
    summary["points"] = args.n
    summary["outside_domain"] = domain_outside

    # trims: M, K, U, A, B, the actions' Jacobian, the level kernel
    converged, kinds, failures = 0, {}, {}
    for _ in range(args.trims):
        kind, opts, level = random_condition(rng, args.aircraft)
        code, out, err = run([args.flightlin, "linearize", xml, "--jsbsim-root", root]
                             + opts + ["--format", "json"])
        if code != 0:
            # a reference the crate does not trim (counted by kind, with the
            # first message of each kind)
            f = failures.setdefault(kind, {"count": 0, "first": err.strip()[:300]})
            f["count"] += 1
            continue
        d = json.loads(out)
        t, full = d["trim"], d["full"]
        converged += 1
        kinds[kind] = kinds.get(kind, 0) + 1
        x = [t["state"][k] for k in ("U", "V", "W", "p", "q", "r", "phi", "theta", "psi")]
        u = [t["controls"][k] for k in INPUTS]
        rho = t["rho"]
        xd = reference_xdot(x)
        st, mats = gen.state_space(xd, x, u, rho)
        if st:
            bad.append(f"state_space status {st} at {opts}")
        for name, c in zip("MKUAB", mats):
            score(name, rel(c, flat(full[name])), opts)
        # the actions' Jacobian: M, K, U less the rigid-body terms
        sj, _, aj = gen.actions_jacobian(xd, x, u, rho)
        if sj:
            bad.append(f"actions_jacobian status {sj} at {opts}")
        dv, dvd = rigid_jacobian(mp, x)
        ref = [[dv[i][j] - full["K"][i][j] for j in range(6)]
               + [dvd[i][j] - full["M"][i][j] for j in range(3)]
               + [full["U"][i][j] for j in range(4)] for i in range(6)]
        score("actions_jacobian", rel(flat(row[:13] for row in aj), flat(ref)), opts)
        # the level kernel holds where the crate solved the symmetric
        # unknowns; for an asymmetric aircraft (the c172p's CG off the
        # centreline) the crate trims straight flight with the lateral
        # unknowns too (a turn at rate 0), which the level kernel is not
        if level is not None and t["condition"].startswith("straight"):
            z = [t["state"]["alpha"], u[1], u[0]]
            sl, r, jl = gen.trim_level(z, list(level), jacobian=True)
            if sl:
                bad.append(f"trim_level_jacobian status {sl} at {opts}")
            # the trim's own tolerance is 1e-12 on the scaled rows
            score("trim_level_at_trim", max(abs(v) for v in r), opts)
            V, a = level[0], z[0]
            dxa = [-V * math.sin(a), 0.0, V * math.cos(a), 0, 0, 0, 0, 1.0, 0]
            cols = [[sum(full["K"][i][k] * dxa[k] for k in range(9)) for i in range(6)],
                    [-full["U"][i][1] for i in range(6)], [-full["U"][i][0] for i in range(6)]]
            sc = [scaled(mp, c) for c in cols]
            ref = [[sc[j][i] for j in range(3)] for i in (0, 2, 4)]
            score("trim_level_jacobian", rel(flat(jl), flat(ref)), opts)
    summary["trims"] = {"tried": args.trims, "converged": converged, "by_kind": kinds,
                        "failed_by_kind": failures}

    # central differences of the crate's actions against the Jacobian
    fd = fd_check(args, xml, root, gen, pts[:args.fd_n], 0.5 * m * mp[2])
    summary["fd"] = fd
    ok = not bad
    for k, e in worst.items():
        lim = 1e-10 if k == "trim_level_at_trim" else args.tol
        if not e <= lim:
            ok = False
    if fd["worst_rel"] > FD_TOL or converged < args.min_trims:
        ok = False
    if bad:
        where["problems"] = bad[:10]
    return ok, worst, where


def fd_check(args, xml, root, gen, pts, thrust_max):
    """NAME_actions_jacobian times d(arguments)/d(CLI point) against central
    differences of the crate's actions in the CLI point's 13 numbers. Each
    column is scored relative to the larger of its largest entry and the
    actions' size over the number's own scale (V, thrust_max, rho; 1 for
    angles, rates and commands), so that a column that is zero to
    rounding (an action that does not depend on betadot) is not scored
    against rounding noise."""
    lines, steps = [], []
    for s, _, _, _ in pts:
        hs = []
        for k in range(13):
            h = 1e-6 * (abs(s[k]) if k in (0, 8, 12) else 1.0) or 1e-6
            hs.append(h)
            for sign in (1, -1):
                t = list(s)
                t[k] += sign * h
                lines.append(cli_line(t))
        steps.append(hs)
    lines += [cli_line(s) for s, _, _, _ in pts]
    acts = [a for a, _ in actions_of(args.flightlin, xml, root, lines)]
    centre = acts[26 * len(pts):]
    worst, skipped, checked = 0.0, 0, 0
    for n, ((s, xd, x, u), hs) in enumerate(zip(pts, steps)):
        _, _, J = gen.actions_jacobian(xd, x, u, s[12])
        f0 = centre[n]
        forces, moments = max(abs(v) for v in f0[:3]), max(abs(v) for v in f0[3:])
        for k in range(13):
            # d(arguments)/d(s_k) by the complex step (exact to rounding)
            t = [complex(v) for v in s]
            t[k] += 1e-30j
            g = [v.imag / 1e-30 for v in air(t, cmath)]
            exact = [sum(J[i][j] * g[j] for j in range(14)) for i in range(6)]
            plus, minus = acts[26 * n + 2 * k], acts[26 * n + 2 * k + 1]
            own = {0: s[0], 8: thrust_max, 12: s[12]}.get(k, 1.0)
            err = 0.0
            kink = False
            for rows, size in ((range(3), forces), (range(3, 6), moments)):
                scale = max(max(abs(exact[i]) for i in rows), size / own, 1e-300)
                for i in rows:
                    cd = (plus[i] - minus[i]) / (2 * hs[k])
                    fw, bw = (plus[i] - f0[i]) / hs[k], (f0[i] - minus[i]) / hs[k]
                    kink |= abs(fw - bw) > 1e-3 * scale
                    err = max(err, abs(cd - exact[i]) / scale)
            if kink:
                skipped += 1  # a kink inside the step: not scored
                continue
            checked += 1
            worst = max(worst, err)
    return {"points": len(pts), "columns_checked": checked, "columns_at_a_kink": skipped,
            "worst_rel": worst, "tol": FD_TOL}


if __name__ == "__main__":
    sys.exit(main())
