#!/usr/bin/env python3
"""Load every aircraft of the installed jsbsim package with `flightlin
actions` (one state) and level-trim it at a cruise condition; print a
Markdown table (aircraft, loads, trims, what is not modelled or the error).

    python3 tests/jsbsim/fleet.py [--flightlin BIN] [--min-load N]

Exit status 1 when fewer than N aircraft load (default 51, the count of
docs/jsbsim.md).
"""
import argparse
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--flightlin", default=os.path.join(HERE, "..", "..", "target", "release", "flightlin"))
    ap.add_argument("--min-load", type=int, default=51)
    args = ap.parse_args()
    import jsbsim
    root = os.path.join(jsbsim.get_default_root_dir(), "aircraft")
    pt = json.dumps({"altitude": 1000, "airspeed": 60, "alpha": 0.05, "beta": 0.0}) + "\n"
    rows, loaded, trimmed, total = [], 0, 0, 0
    for name in sorted(os.listdir(root)):
        xml = os.path.join(root, name, name + ".xml")
        if not os.path.isfile(xml):
            continue
        total += 1
        r = subprocess.run([args.flightlin, "actions", xml, "--points", "-"], input=pt,
                           capture_output=True, text=True)
        if r.returncode != 0:
            err = r.stderr.strip().replace(root + "/", "").replace("flightlin: error: ", "")
            rows.append((name, "no", "-", err.replace("|", "/")[:200]))
            continue
        loaded += 1
        notes = json.loads(r.stdout.splitlines()[0]).get("notes", [])
        trim = "no"
        for v, h in ((60, 1000), (120, 3000), (230, 10000), (30, 500)):
            t = subprocess.run([args.flightlin, "trim", xml, "--speed", str(v), "--altitude", str(h)],
                               capture_output=True, text=True)
            if t.returncode == 0:
                trim = f"{v} m/s, {h} m"
                trimmed += 1
                break
        short = "; ".join(n.split(" (")[0] for n in notes)
        rows.append((name, "yes", trim, short.replace("|", "/")[:300]))
    print("| aircraft | loads | level trim | not modelled / error |")
    print("|---|---|---|---|")
    for r in rows:
        print("| " + " | ".join(r) + " |")
    print(f"\n{loaded} of {total} load; {trimmed} trim level at one of 60 m/s 1000 m, 120 m/s 3000 m, 230 m/s 10000 m, 30 m/s 500 m.")
    return 0 if loaded >= args.min_load else 1


if __name__ == "__main__":
    sys.exit(main())
