#!/usr/bin/env python3
"""JSBSim's own trim and linearization of the bench's JSBSim workloads
(benches/README.md: J737, JC172P), timed on this machine, beside
`examples/bench.rs`'s figures of flightlin on the same aircraft files.

    python3 benches/jsbsim/peer.py [--quick] [--root DIR]

For each aircraft (the 737 at 230 m/s, 10,000 m; the c172p at 50 m/s,
1000 m; true airspeed, level, wings level, no sideslip): one FGFDMExec
with the model loaded once, then

* `trim_ns`: the initial condition written (`ic/h-sl-ft`, `ic/vt-fps`,
  `ic/gamma-deg`, `ic/alpha-rad` 0, `ic/beta-rad`, `ic/phi-rad`, the rates
  0), every model reset (`reset_to_initial_conditions(2)`: the commands,
  trim commands and engines, so that each trim starts cold), the engines
  started (`propulsion/set-running` -1), `run_ic()` and `do_trim(1)`
  (JSBSim's full trim), per call;
* `trim_longitudinal_ns`: the same with `do_trim(0)` (longitudinal);
* `linearize_ns`: `jsbsim.FGLinearization(fdm)` at the full trim (its
  12-state model by finite differences of the whole FDM), per call;

medians over batches, in ns. JSBSim's own messages go to stderr; one JSON
object goes to stdout, with the trims' alpha and commands for the record.
"""
import argparse
import json
import os
import sys
import time

FT = 0.3048

CASES = {
    "J737": ("737", 230.0, 10000.0),
    "JC172P": ("c172p", 50.0, 1000.0),
}


def median(xs):
    xs = sorted(xs)
    return xs[len(xs) // 2]


def timed(f, n, batches):
    """Median time per call (ns) over `batches` batches of `n` calls."""
    out = []
    for _ in range(batches):
        t0 = time.perf_counter_ns()
        for _ in range(n):
            f()
        out.append((time.perf_counter_ns() - t0) / n)
    return median(out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="a few calls (a smoke run)")
    ap.add_argument("--root", help="the JSBSim root (default: the jsbsim package's)")
    args = ap.parse_args()
    # JSBSim writes its banner and notes to stdout: send fd 1 to stderr
    real_stdout = os.fdopen(os.dup(1), "w")
    os.dup2(2, 1)
    import jsbsim

    root = args.root or jsbsim.get_default_root_dir()
    res = {"jsbsim": jsbsim.__version__, "root": root}
    for key, (name, speed, altitude) in CASES.items():
        fdm = jsbsim.FGFDMExec(root)
        fdm.set_debug_level(0)
        fdm.load_model(name)
        fdm.disable_output()

        def set_ic():
            fdm["ic/h-sl-ft"] = altitude / FT
            fdm["ic/vt-fps"] = speed / FT
            fdm["ic/gamma-deg"] = 0.0
            fdm["ic/alpha-rad"] = 0.0
            fdm["ic/beta-rad"] = 0.0
            fdm["ic/phi-rad"] = 0.0
            fdm["ic/psi-true-rad"] = 0.0
            for r in ("p", "q", "r"):
                fdm[f"ic/{r}-rad_sec"] = 0.0
            # every model reset (the FCS commands and trim commands to 0,
            # the engines stopped): each trim starts cold, not from the
            # previous call's solution
            fdm.reset_to_initial_conditions(2)
            fdm["propulsion/set-running"] = -1
            fdm.run_ic()

        def trim(mode):
            def f():
                set_ic()
                fdm.do_trim(mode)
            return f

        n, batches = (3, 3) if args.quick else (50, 11)
        out = {}
        try:
            out["trim_longitudinal_ns"] = timed(trim(0), n, batches)
            out["trim_ns"] = timed(trim(1), n, batches)
        except Exception as e:  # a trim JSBSim cannot find
            out["error"] = f"{type(e).__name__}: {e}"
            res[key] = out
            continue
        out["trim"] = {
            "alpha": fdm["aero/alpha-rad"],
            "beta": fdm["aero/beta-rad"],
            "phi": fdm["attitude/phi-rad"],
            "elevator-cmd-norm": fdm["fcs/elevator-cmd-norm"],
            "pitch-trim-cmd-norm": fdm["fcs/pitch-trim-cmd-norm"],
            "aileron-cmd-norm": fdm["fcs/aileron-cmd-norm"],
            "rudder-cmd-norm": fdm["fcs/rudder-cmd-norm"],
            "throttle-cmd-norm": fdm["fcs/throttle-cmd-norm"],
        }
        ln, lb = (1, 3) if args.quick else (2, 5)
        lin = jsbsim.FGLinearization(fdm)
        out["linearize_states"] = list(lin.x_names)
        out["linearize_ns"] = timed(lambda: jsbsim.FGLinearization(fdm), ln, lb)
        res[key] = out
    print(json.dumps(res), file=real_stdout)
    real_stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main())
