#!/usr/bin/env python3
"""Shielding of a jacket's legs: each leg's load statistics against those of a single leg in the
same ice (the same ice, cone, pile and drift: cases/bohai/upward.toml for the jacket4 cases).

    tools/shielding.py JACKET_RUN SINGLE_RUN [--csv OUT.csv]

JACKET_RUN and SINGLE_RUN are run folders (or their summary.json). The shielding factor of a leg
is its statistic over the single leg's: F0 (largest 1 ms load), mean and Fb, along x (the drift)
and z. The jacket's row is its whole load against four single legs.
"""
import csv
import json
import os
import sys

STATS = ["F0_N", "mean_N", "Fb_N", "F0_N_z", "mean_N_z"]


def load(path):
    if os.path.isdir(path):
        path = os.path.join(path, "summary.json")
    with open(path) as f:
        return json.load(f)


def ratio(a, b):
    return a / b if b else float("nan")


def main(argv):
    if len(argv) < 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    jacket, single = load(argv[1]), load(argv[2])
    if "legs" not in jacket:
        print(f"shielding.py: {argv[1]} is not a jacket's run (no 'legs' in its summary)", file=sys.stderr)
        return 2
    if "legs" in single:
        print(f"shielding.py: {argv[2]} is a jacket's run; give a single leg's", file=sys.stderr)
        return 2
    rows = []
    for name, leg in jacket["legs"].items():
        row = {"leg": name, "offset_m": " ".join(str(v) for v in leg.get("offset_m", []))}
        for s in STATS:
            row[s] = leg.get(s, float("nan"))
            row[s + "_factor"] = ratio(row[s], single.get(s, 0.0))
        rows.append(row)
    n = len(rows)
    total = {"leg": "jacket", "offset_m": ""}
    for s in STATS:
        total[s] = jacket.get(s, float("nan"))
        total[s + "_factor"] = ratio(total[s], n * single.get(s, 0.0))  # against n single legs
    rows.append(total)
    print(f"jacket: {jacket.get('case')} ({jacket.get('simulated_time_s', 0):.1f} s); "
          f"single leg: {single.get('case')} ({single.get('simulated_time_s', 0):.1f} s)")
    print(f"{'leg':8s} {'F0 [N]':>10s} {'factor':>7s} {'mean [N]':>10s} {'factor':>7s} {'Fb [N]':>10s} {'factor':>7s}")
    for r in rows:
        print(f"{r['leg']:8s} {r['F0_N']:10.4g} {r['F0_N_factor']:7.3f} {r['mean_N']:10.4g} "
              f"{r['mean_N_factor']:7.3f} {r['Fb_N']:10.4g} {r['Fb_N_factor']:7.3f}")
    print("(the jacket's factors are against", n, "single legs)")
    if "--csv" in argv:
        out = argv[argv.index("--csv") + 1]
        with open(out, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
            w.writeheader()
            w.writerows(rows)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
