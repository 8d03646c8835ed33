#!/usr/bin/env python3
"""Shielding of a jacket's legs: each leg's load against that of a single leg in the same ice
(the same ice, cone, pile and drift: cases/bohai/upward.toml for the jacket4 cases), and against
the jacket's own front legs.

    tools/shielding.py JACKET_RUN SINGLE_RUN [--window W] [--csv OUT.csv]

JACKET_RUN and SINGLE_RUN are run folders (or their summary.json). The ice meets the legs at
different times, so each leg is measured over its own window: from its first ice (the first 1 ms
load along x above 1% of the run's largest) for W seconds (default 25, the span every jacket4 case
gives its last leg). Over that window, from loads.h5: F0 (the largest 1 ms load along x) and the
mean along x and z (signed, as the records give them; a summary's means are signed by its load_sign
and load_sign_z). Each is divided by

  - the single leg's over its own first W seconds of ice, when its loads.h5 is there; otherwise by
    the single leg's whole-run statistic from its summary.json (marked "whole run": a mean over a
    run that outlasts the ice is lower than over the window);
  - the mean over the front legs (those that meet the ice within 1 s of the first): the
    shielding inside the jacket, in the same ice and the same run.

The jacket's row is its summed load over the whole run against as many single legs. Without the
jacket's loads.h5 the legs' whole-run statistics from its summary.json are used.

JACKET_RUN may also be a table this tool wrote (OUT.csv): its legs' windows, F0 and means and the
jacket's row are kept as they were measured, and only the factors against the single leg are
worked again, for a jacket whose records were not kept against a single leg's that are.
"""
import csv
import json
import os
import sys

import numpy as np

FRONT_WITHIN_S = 1.0  # legs that meet the ice this soon after the first are the front legs
ICE_FRACTION = 0.01  # a leg has ice once its 1 ms load passes this fraction of the run's largest


def run_files(path):
    """summary.json and loads.h5 (or None) of a run folder or of a summary's folder."""
    folder = path if os.path.isdir(path) else os.path.dirname(path) or "."
    summary = os.path.join(folder, "summary.json") if os.path.isdir(path) else path
    with open(summary) as f:
        data = json.load(f)
    loads = os.path.join(folder, "loads.h5")
    return data, (loads if os.path.exists(loads) else None)


def read_records(path, names):
    import h5py

    with h5py.File(path, "r") as f:
        g = f["loads"]
        t = g["time_s"][()]
        return t, {n: g[n][()] for n in names if n in g}


def windowed(t, fx, fz, window, threshold):
    """First ice, F0 and means over [first ice, first ice + window) of one leg's 1 ms loads."""
    hot = np.nonzero(np.abs(fx) > threshold)[0]
    if len(hot) == 0:
        return None
    t0 = t[hot[0]]
    w = (t >= t0) & (t < t0 + window)
    return {
        "first_ice_s": float(t0),
        "window_s": float(t[w][-1] - t0 + (t[1] - t[0] if len(t) > 1 else 0.0)),
        "F0_N": float(fx[w].max()),
        "mean_N": float(fx[w].mean()),
        "mean_N_z": float(fz[w].mean()) if fz is not None else float("nan"),
    }


def ratio(a, b):
    return a / b if b else float("nan")


def from_summary(stats):
    """F0 and the signed means from a summary's statistics (a summary gives each mean as its
    size along `load_sign` / `load_sign_z`; the records' windows give them signed)."""
    return {"F0_N": stats.get("F0_N", float("nan")),
            "mean_N": stats.get("mean_N", float("nan")) * stats.get("load_sign", 1),
            "mean_N_z": stats.get("mean_N_z", float("nan")) * stats.get("load_sign_z", 1)}


def single_reference(single, single_loads, window):
    """The single leg's F0 and means: over its own first window of ice when its records are there,
    else its whole-run statistics; and which of the two."""
    if single_loads:
        t, r = read_records(single_loads, ["structure_Fx_N", "structure_Fz_N"])
        if "structure_Fx_N" in r:
            fx = r["structure_Fx_N"]
            ref = windowed(t, fx, r.get("structure_Fz_N"), window, ICE_FRACTION * np.abs(fx).max())
            if ref is not None:
                return ref, f"first {window:g} s of ice"
    return from_summary(single), "whole run"


def write_table(out, rows):
    with open(out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)


def from_table(table, single_path, window, out):
    """The factors against the single leg worked again on a table this tool wrote."""
    with open(table) as f:
        rows = list(csv.DictReader(f))
    if not rows or rows[-1].get("leg") != "jacket" or "F0_N_single" not in rows[0]:
        print(f"shielding.py: {table} is not a table of shielding.py", file=sys.stderr)
        return 2
    single, single_loads = run_files(single_path)
    if "legs" in single:
        print(f"shielding.py: {single_path} is a jacket's run; give a single leg's", file=sys.stderr)
        return 2
    ref, ref_kind = single_reference(single, single_loads, window)
    legs = rows[:-1]
    for r in rows:
        for k, v in r.items():
            if k not in ("leg", "offset_m"):
                r[k] = float(v) if v not in ("", None) else float("nan")
    for r in legs:
        for s in ("F0_N", "mean_N", "mean_N_z"):
            r[s + "_single"] = ratio(r[s], ref.get(s, float("nan")))
    for s in ("F0_N", "mean_N", "mean_N_z"):
        rows[-1][s + "_single"] = ratio(rows[-1][s], len(legs) * ref.get(s, float("nan")))
    print(f"jacket: {table} (as measured); single leg: {single.get('case')} ({ref_kind}: F0 "
          f"{ref['F0_N']:.4g} N, mean {ref['mean_N']:.4g} N)")
    print(f"{'leg':8s} {'ice at':>7s} {'F0 [N]':>10s} {'/single':>8s} {'mean [N]':>10s} {'/single':>8s}")
    for r in rows:
        print(f"{r['leg']:8s} {r['first_ice_s']:7.2f} {r['F0_N']:10.4g} {r['F0_N_single']:8.3f} "
              f"{r['mean_N']:10.4g} {r['mean_N_single']:8.3f}")
    if out:
        write_table(out, rows)
    return 0


def main(argv):
    args = list(argv[1:])
    window, out = 25.0, None
    if "--window" in args:
        k = args.index("--window")
        window = float(args[k + 1])
        del args[k : k + 2]
    if "--csv" in args:
        k = args.index("--csv")
        out = args[k + 1]
        del args[k : k + 2]
    if len(args) != 2 or window <= 0:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    if args[0].endswith(".csv"):
        return from_table(args[0], args[1], window, out)
    (jacket, jacket_loads), (single, single_loads) = run_files(args[0]), run_files(args[1])
    if "legs" not in jacket:
        print(f"shielding.py: {args[0]} is not a jacket's run (no 'legs' in its summary)", file=sys.stderr)
        return 2
    if "legs" in single:
        print(f"shielding.py: {args[1]} is a jacket's run; give a single leg's", file=sys.stderr)
        return 2
    names = list(jacket["legs"].keys())

    ref, ref_kind = single_reference(single, single_loads, window)

    rows = []
    if jacket_loads:
        cols = [f"{n}_F{c}_N" for n in names for c in "xz"]
        t, r = read_records(jacket_loads, cols)
        top = max(np.abs(r[f"{n}_Fx_N"]).max() for n in names)
        for n in names:
            w = windowed(t, r[f"{n}_Fx_N"], r.get(f"{n}_Fz_N"), window, ICE_FRACTION * top)
            rows.append({"leg": n, **(w or {"first_ice_s": float("nan"), "window_s": 0.0, "F0_N": 0.0,
                                             "mean_N": 0.0, "mean_N_z": 0.0})})
        leg_kind = f"each leg's first {window:g} s of ice"
    else:
        for n in names:
            leg = jacket["legs"][n]
            rows.append({"leg": n, "first_ice_s": float("nan"), "window_s": float("nan"), **from_summary(leg)})
        leg_kind = "whole run"
    t_first = min((r["first_ice_s"] for r in rows if np.isfinite(r["first_ice_s"])), default=float("nan"))
    front = [r for r in rows if np.isfinite(r["first_ice_s"]) and r["first_ice_s"] <= t_first + FRONT_WITHIN_S]
    for r in rows:
        r["offset_m"] = " ".join(str(v) for v in jacket["legs"][r["leg"]].get("offset_m", []))
        for s in ("F0_N", "mean_N", "mean_N_z"):
            r[s + "_single"] = ratio(r[s], ref.get(s, float("nan")))
            r[s + "_front"] = ratio(r[s], np.mean([f[s] for f in front])) if front else float("nan")
    n = len(rows)
    total = {"leg": "jacket", "offset_m": "", "first_ice_s": t_first, "window_s": jacket.get("simulated_time_s", 0.0)}
    for s, v in from_summary(jacket).items():
        total[s] = v
        total[s + "_single"] = ratio(total[s], n * ref.get(s, float("nan")))  # against n single legs
        total[s + "_front"] = float("nan")
    rows.append(total)

    print(f"jacket: {jacket.get('case')} ({jacket.get('simulated_time_s', 0):.1f} s, legs over {leg_kind}); "
          f"single leg: {single.get('case')} ({ref_kind})")
    print(f"{'leg':8s} {'ice at':>7s} {'F0 [N]':>10s} {'/single':>8s} {'/front':>7s} "
          f"{'mean [N]':>10s} {'/single':>8s} {'/front':>7s}")
    for r in rows:
        print(f"{r['leg']:8s} {r['first_ice_s']:7.2f} {r['F0_N']:10.4g} {r['F0_N_single']:8.3f} {r['F0_N_front']:7.3f} "
              f"{r['mean_N']:10.4g} {r['mean_N_single']:8.3f} {r['mean_N_front']:7.3f}")
    print(f"(front legs: {', '.join(f['leg'] for f in front) or 'none'}; "
          f"the jacket's row: its summed load over the whole run against {n} single legs)")
    if out:
        write_table(out, rows)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
