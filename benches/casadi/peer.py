#!/usr/bin/env python3
"""CasADi peer benchmark of the bench workloads W1-W4 (benches/README.md).

Builds the `trainer` model in CasADi SX from the repo's aircraft file,
generates C code for the W1 linearization and the W2/W3 trim residuals with
their exact Jacobians, compiles it with the C harness `harness.c` beside this
file (gcc -O3 -march=native, no -ffast-math), runs it and prints ONE JSON
object on stdout. See README.md beside this file.

    python3 benches/casadi/peer.py [--quick] [--aircraft-input] [--build DIR] [--dump FILE]

By default the aircraft's numbers are constants of the generated code (CasADi
folds them). With --aircraft-input every number read from the aircraft file
is an element of one extra input vector `ac` of each generated function,
whose values the harness reads at run time from a file written here.
"""

import argparse
import json
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

import casadi as ca

HERE = Path(__file__).resolve().parent
DEFAULT_AIRCRAFT = Path(__file__).resolve().parents[2] / "aircraft" / "trainer.toml"

# compile flags: the speed issue's CasADi figures were gcc -O3 -march=native;
# -ffast-math must not be used (it would change the arithmetic)
CFLAGS = ["-O3", "-march=native"]

# the bench conditions (benches/README.md)
W_AIRSPEED = 60.0  # m/s
W_ALTITUDE = 1000.0  # m
W3_TURN_RATE = 0.1  # rad/s


def load_aircraft(path):
    with open(path, "rb") as f:
        t = tomllib.load(f)
    if t.get("model") != "buildup":
        sys.exit(f"{path}: only the build-up model is supported")
    if t["aero"].get("rotation", "alpha") != "alpha":
        sys.exit(f"{path}: only aero.rotation = 'alpha' is supported")
    th = t["thrust"]
    if list(th.get("direction", [1, 0, 0])) != [1.0, 0.0, 0.0] or any(
        th.get("position", [0, 0, 0])
    ):
        sys.exit(f"{path}: only a thrust line along body x through G is supported")
    return t


AERO_TABLES = ("CL", "CY", "Cl", "Cm", "Cn")


def aircraft_numbers(ac):
    """Every number the model reads from the aircraft file, as (name, value)
    in a fixed order: the layout of the `ac` input of --aircraft-input."""
    ms, geo, th, aero = ac["mass"], ac["geometry"], ac["thrust"], ac["aero"]
    out = [("g", ac.get("g", 9.80665))]
    out += [(f"mass.{k}", ms[k]) for k in ("m", "Jx", "Jy", "Jz", "Jxz")]
    out += [(f"geometry.{k}", geo[k]) for k in ("S", "b", "c")]
    out += [("thrust.Tmax", th["Tmax"]),
            ("thrust.density_exponent", th.get("density_exponent", 1.0))]
    out += [("aero.CD.CD0", aero["CD"]["CD0"]), ("aero.CD.k", aero["CD"]["k"])]
    for t in AERO_TABLES:
        out += [(f"aero.{t}.{k}", v) for k, v in aero[t].items()]
    return [(k, float(v)) for k, v in out]


def model(ac, acsym=None):
    """SX building blocks of the trainer model; returns the residual function
    F(xd, x, u, rho) (9 rows, as flightlin's `residual_with`) and helpers.
    acsym None: the aircraft's numbers are Python floats (constants of the
    generated code); else an SX vector laid out as aircraft_numbers(ac),
    whose elements replace them."""
    nums = aircraft_numbers(ac)
    if acsym is None:
        P = dict(nums)
    else:
        assert acsym.numel() == len(nums)
        P = {k: acsym[i] for i, (k, _) in enumerate(nums)}
    g = P["g"]
    m = P["mass.m"]
    jx, jy, jz, jxz = (P[f"mass.{k}"] for k in ("Jx", "Jy", "Jz", "Jxz"))
    if acsym is None:
        J = ca.DM([[jx, 0, -jxz], [0, jy, 0], [-jxz, 0, jz]])
        Jinv = ca.DM(ca.inv(J))
    else:
        # J of (2.24) from the inertia inputs (its zeros are those of the
        # form, not numbers of the file); J^-1 symbolically (casadi.inv)
        J = ca.vertcat(ca.horzcat(jx, 0, -jxz), ca.horzcat(0, jy, 0),
                       ca.horzcat(-jxz, 0, jz))
        Jinv = ca.inv(J)
    S, b, c = (P[f"geometry.{k}"] for k in ("S", "b", "c"))
    tmax = P["thrust.Tmax"]
    nrho = P["thrust.density_exponent"]
    aero = ac["aero"]

    def lin(table, vars_):
        # sum of coefficient * variable over the keys of one coefficient table
        out = 0
        for k in aero[table]:
            out = out + P[f"aero.{table}.{k}"] * vars_[k]
        return out

    def residual(xd, x, u, rho):
        U, V, W, p, q, r, phi, theta, psi = (x[i] for i in range(9))
        dT, de, da, dr = (u[i] for i in range(4))
        uw2 = U * U + W * W
        uw = ca.sqrt(uw2)
        va2 = uw2 + V * V
        va = ca.sqrt(va2)
        alpha = ca.atan2(W, U)
        beta = ca.asin(V / va)
        alphadot = (U * xd[2] - W * xd[0]) / uw2
        qbar = 0.5 * rho * va2
        k2 = 1 / (2 * va)
        vars_ = {
            "const": 1.0,
            "alpha": alpha,
            "beta": beta,
            "ph": p * b * k2,
            "qh": q * c * k2,
            "rh": r * b * k2,
            "adh": alphadot * c * k2,
            "de": de,
            "da": da,
            "dr": dr,
        }
        CL = lin("CL", vars_)
        CD = P["aero.CD.CD0"] + P["aero.CD.k"] * CL * CL
        CY = lin("CY", vars_)
        Cl = lin("Cl", vars_)
        Cm = lin("Cm", vars_)
        Cn = lin("Cn", vars_)
        qs = qbar * S
        # sin and cos of alpha = atan2(W, U) by the identities W/|(U,W)|,
        # U/|(U,W)| (exactly equal; fewer library calls for the peer)
        sa, cal = W / uw, U / uw
        ratio = rho / 1.225
        if acsym is None:
            thrust = dT * tmax * (ratio if nrho == 1.0 else ratio ** nrho)
        else:
            # the exponent is an input: always the power (SX has no lazy branch)
            thrust = dT * tmax * ratio ** nrho
        fa = ca.vertcat(qs * (CL * sa - CD * cal) + thrust, qs * CY, qs * (-CD * sa - CL * cal))
        ma = ca.vertcat(qs * b * Cl, qs * c * Cm, qs * b * Cn)
        sf, cf, st, ct = ca.sin(phi), ca.cos(phi), ca.sin(theta), ca.cos(theta)
        w = m * g
        fg = ca.vertcat(-st * w, ct * sf * w, ct * cf * w)
        v = ca.vertcat(U, V, W)
        om = ca.vertcat(p, q, r)
        vd = xd[0:3]
        omd = xd[3:6]
        ed = xd[6:9]
        ti = m * (vd + ca.cross(om, v))
        ri = ca.mtimes(J, omd) + ca.cross(om, ca.mtimes(J, om))
        # kinematic rows as flightlin writes them: S321(e) e' - omega
        se = ca.vertcat(
            ed[0] - st * ed[2],
            cf * ed[1] + ct * sf * ed[2],
            -sf * ed[1] + ct * cf * ed[2],
        )
        return ca.vertcat(ti - fa - fg, ri - ma, se - om), fa

    def density(h):
        return 1.225 * ((288.15 - 0.0065 * h) / 288.15) ** 4.25588

    def reference_xdot(x):
        # v' = 0, omega' = 0, e' = S321(e)^-1 omega (flightlin's reference
        # derivative of the linearization; zero at the W1 point)
        p, q, r, phi, theta = x[3], x[4], x[5], x[6], x[7]
        sf, cf, st, ct = ca.sin(phi), ca.cos(phi), ca.sin(theta), ca.cos(theta)
        tt = st / ct
        return ca.vertcat(
            0, 0, 0, 0, 0, 0,
            p + sf * tt * q + cf * tt * r,
            cf * q - sf * r,
            (sf * q + cf * r) / ct,
        )

    return dict(residual=residual, density=density, reference_xdot=reference_xdot,
                m=m, g=g, Jinv=Jinv)


def build_functions(ac, opts, aircraft_input=False):
    """The four functions; with aircraft_input each gets a last input `ac`
    (the numbers of aircraft_numbers(ac))."""
    acs = ca.SX.sym("ac", len(aircraft_numbers(ac))) if aircraft_input else None
    ia, na = ([acs], ["ac"]) if aircraft_input else ([], [])
    md = model(ac, acs)
    residual, density, m, g, Jinv = (md[k] for k in ("residual", "density", "m", "g", "Jinv"))
    xd = ca.SX.sym("xd", 9)
    x = ca.SX.sym("x", 9)
    u = ca.SX.sym("u", 4)
    h = ca.SX.sym("h")
    rho = density(h)

    # ---- W1: M = dF/dx', K = dF/dx, U = -dF/du at x' = reference x'(x)
    F, _ = residual(xd, x, u, rho)
    Msym = ca.jacobian(F, xd)
    Ksym = ca.jacobian(F, x)
    Usym = -ca.jacobian(F, u)
    [M, K, U] = ca.substitute([Msym, Ksym, Usym], [xd], [md["reference_xdot"](x)])
    AB = ca.solve(M, ca.horzcat(-K, U))  # symbolic (sparsity-exploiting) solve
    A, B = AB[:, 0:9], AB[:, 9:13]
    d = ca.densify
    w1a = ca.Function("w1a", [x, u, h] + ia, [d(M), d(K), d(U), d(A), d(B)],
                      ["x", "u", "h"] + na, ["M", "K", "U", "A", "B"], opts)
    w1b = ca.Function("w1b", [x, u, h] + ia, [d(M), d(K), d(U)],
                      ["x", "u", "h"] + na, ["M", "K", "U"], opts)

    def scaled(Fr):
        # dynamic rows scaled to accelerations: forces / m, J^-1 moments
        return ca.vertcat(Fr[0:3] / m, ca.mtimes(Jinv, Fr[3:6]))

    # ---- W2: level trim, z = (alpha, de, dT), p = (V, h)
    z2 = ca.SX.sym("z", 3)
    p2 = ca.SX.sym("p", 2)
    al, de, dT = z2[0], z2[1], z2[2]
    Va, h2 = p2[0], p2[1]
    x2 = ca.vertcat(Va * ca.cos(al), 0, Va * ca.sin(al), 0, 0, 0, 0, al, 0)
    u2 = ca.vertcat(dT, de, 0, 0)
    F2, _ = residual(ca.SX.zeros(9), x2, u2, density(h2))
    acc2 = scaled(F2)
    r2 = ca.vertcat(acc2[0], acc2[2], acc2[4])  # U', W', q'
    trim2 = ca.Function("trim2", [z2, p2] + ia, [r2, d(ca.jacobian(r2, z2))],
                        ["z", "p"] + na, ["r", "J"], opts)

    # ---- W3: coordinated level turn, z = (alpha, beta, phi, theta, dT, de,
    # da, dr), p = (V, h, psi')
    z3 = ca.SX.sym("z", 8)
    p3 = ca.SX.sym("p", 3)
    al, be, phi, th, dT, de, da, dr = (z3[i] for i in range(8))
    Va, h3, psid = p3[0], p3[1], p3[2]
    sf, cf, st, ct = ca.sin(phi), ca.cos(phi), ca.sin(th), ca.cos(th)
    Ub = Va * ca.cos(al) * ca.cos(be)
    Vb = Va * ca.sin(be)
    Wb = Va * ca.sin(al) * ca.cos(be)
    x3 = ca.vertcat(Ub, Vb, Wb, -psid * st, psid * ct * sf, psid * ct * cf, phi, th, 0)
    u3 = ca.vertcat(dT, de, da, dr)
    xd3 = ca.vertcat(0, 0, 0, 0, 0, 0, 0, 0, psid)  # e' = (0, 0, psi')
    F3, fa3 = residual(xd3, x3, u3, density(h3))
    climb = Ub * st - Vb * sf * ct - Wb * cf * ct
    ny = fa3[1] / (m * g)  # Y / (m g), no side thrust in this model
    r3 = ca.vertcat(scaled(F3), climb, ny)
    trim3 = ca.Function("trim3", [z3, p3] + ia, [r3, d(ca.jacobian(r3, z3))],
                        ["z", "p"] + na, ["r", "J"], opts)
    return [w1a, w1b, trim2, trim3]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--aircraft", default=str(DEFAULT_AIRCRAFT),
                    help="flightlin aircraft file (TOML), default the repo's trainer.toml")
    ap.add_argument("--build", default=None,
                    help="directory for the generated C and the binary (default: a temp dir)")
    ap.add_argument("--quick", action="store_true", help="fast smoke run (short batches)")
    ap.add_argument("--dump", default=None,
                    help="write M, K, U, A, B at the W2 trim to this JSON file")
    ap.add_argument("--no-cse", action="store_true",
                    help="generate without CasADi's common-subexpression elimination")
    ap.add_argument("--aircraft-input", action="store_true",
                    help="the aircraft's numbers as a run-time input vector `ac` of every "
                         "generated function (read by the harness from a file), not "
                         "constants of the generated code")
    args = ap.parse_args()

    ac = load_aircraft(args.aircraft)
    tmp = None
    if args.build is None:
        tmp = tempfile.TemporaryDirectory(prefix="casadi_peer_")
        build = Path(tmp.name)
    else:
        build = Path(args.build).resolve()
        build.mkdir(parents=True, exist_ok=True)

    opts = {} if args.no_cse else {"cse": True}
    t0 = time.perf_counter()
    funs = build_functions(ac, opts, args.aircraft_input)
    cg = ca.CodeGenerator("peer_gen.c", {"with_header": True})
    for f in funs:
        cg.add(f)
    cg.generate(str(build) + "/")
    t_gen = time.perf_counter() - t0

    exe = build / "harness"
    defs = ["-DPEER_AC_INPUT"] if args.aircraft_input else []
    cmd = ["gcc", *CFLAGS, *defs, "-I", str(build), "-o", str(exe),
           str(HERE / "harness.c"), str(build / "peer_gen.c"), "-llapack", "-lm"]
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True)
    t_cc = time.perf_counter() - t0
    print(f"generated in {t_gen:.2f} s, compiled in {t_cc:.2f} s: {' '.join(cmd)}",
          file=sys.stderr)

    run = [str(exe), repr(W_AIRSPEED), repr(W_ALTITUDE), repr(W3_TURN_RATE),
           "quick" if args.quick else "full"]
    if args.aircraft_input:
        # the values of `ac`, one "name value" a line, read by the harness at
        # run time (17 significant digits: the same doubles)
        acfile = build / "aircraft_input.txt"
        acfile.write_text("".join(f"{k} {v!r}\n" for k, v in aircraft_numbers(ac)))
        run.append(str(acfile))
    if args.dump:
        run.append(str(Path(args.dump).resolve()))
    p = subprocess.run(run, stdout=subprocess.PIPE, text=True)
    if p.returncode != 0:
        sys.stderr.write(p.stdout)
        sys.exit(f"harness failed with exit status {p.returncode}")
    out = json.loads(p.stdout)
    res = {"casadi_version": ca.__version__}
    res.update(out)
    res["cflags"] = " ".join(CFLAGS)
    res["cse"] = not args.no_cse
    res["aircraft"] = "input" if args.aircraft_input else "constants"
    res["quick"] = args.quick
    print(json.dumps(res))
    if tmp is not None:
        tmp.cleanup()


if __name__ == "__main__":
    main()
