#!/usr/bin/env python3
"""What the Python package's calls cost, as a user of `pip install ./python`
gets them: load, trim, linearize, modes and sweep (per point) on the
trainer (aircraft/trainer.toml, the W2 condition: level at 60 m/s, 1000 m),
the linearization of the built-in Navion, and the 737 of the jsbsim package
when it is installed (230 m/s, 10,000 m). A benchmark that prints figures,
not a timed test: the median per call over `--repeat` rounds of `--n`
calls each, in microseconds, one JSON object.

    python3 python/bench.py [--n 200] [--repeat 7]

Run it from the repository's root (it reads aircraft/trainer.toml) with the
package installed (`pip install ./python`).
"""
import argparse
import json
import os
import platform
import statistics
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
# the installed package, not python/flightlin's source beside this script
sys.path = [p for p in sys.path if os.path.abspath(p or ".") != HERE]

import flightlin  # noqa: E402


def per_call_us(f, n, repeat):
    """The median over `repeat` rounds of the mean time of `n` calls (us)."""
    rounds = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(n):
            f()
        rounds.append((time.perf_counter() - t0) / n * 1e6)
    return statistics.median(rounds)


def machine():
    """The CPU model and the number of cores, for the figures' context."""
    model = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return {"cpu": model, "cores": os.cpu_count(), "python": platform.python_version()}


def workloads(n):
    """(name, callable, calls per round) of every workload available."""
    trainer_path = os.path.join(ROOT, "aircraft", "trainer.toml")
    trainer = flightlin.load(trainer_path)
    level = dict(speed=60.0, altitude=1000.0)
    trim = trainer.trim(**level)
    navion = flightlin.default_aircraft()
    grid = ((35.0, 90.0, 12), (0.0, 4000.0, 10))
    points = grid[0][2] * grid[1][2]
    out = [
        ("trainer_load_us", lambda: flightlin.load(trainer_path), n),
        ("trainer_trim_us", lambda: trainer.trim(**level), n),
        ("trainer_trim_linearize_us", lambda: trim.linearize(), n),
        ("trainer_linearize_us", lambda: trainer.linearize(**level), n),
        ("trainer_modes_us", lambda: trainer.modes(**level), n),
        ("navion_linearize_us", lambda: navion.linearize(), n),
        ("trainer_sweep_per_point_us", lambda: trainer.sweep(*grid), max(1, n // 20), points),
    ]
    try:
        import jsbsim  # noqa: PLC0415

        xml = os.path.join(jsbsim.get_default_root_dir(), "aircraft", "737", "737.xml")
        j737 = flightlin.load(xml)
        cruise = dict(speed=230.0, altitude=10000.0)
        out += [
            ("j737_load_us", lambda: flightlin.load(xml), max(1, n // 10)),
            ("j737_trim_us", lambda: j737.trim(**cruise), n),
            ("j737_linearize_us", lambda: j737.linearize(**cruise), n),
        ]
    except ImportError:
        print("the jsbsim package is not installed: the j737 workloads were not run", file=sys.stderr)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, default=200, help="calls per round")
    ap.add_argument("--repeat", type=int, default=7, help="rounds (the median is printed)")
    args = ap.parse_args()
    figures = {}
    for w in workloads(args.n):
        name, f, n = w[:3]
        per = w[3] if len(w) > 3 else 1
        f()  # warm up (caches, first allocation)
        figures[name] = per_call_us(f, n, args.repeat) / per
    print(json.dumps({"machine": machine(), "flightlin": getattr(flightlin, "__version__", None),
                      "n": args.n, "repeat": args.repeat, "figures_us": figures}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
