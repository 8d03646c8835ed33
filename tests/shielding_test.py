#!/usr/bin/env python3
"""tools/shielding.py on a synthetic jacket whose factors are known by construction.

A single leg meets the ice at 1 s and then carries 1000 N, with one 5000 N peak; after 21 s it has
no ice. A jacket of three legs: leg1 meets the ice at 0.5 s and carries the single leg's series;
leg2 meets it at 0.875 s (a front leg too: within 1 s) and carries 0.8 of it; leg3, downstream,
meets it at 10.5 s and carries 0.25 of it. Over a 10 s window every factor is exact: leg3's mean
over the single leg's is 0.25 and over the front legs' mean (0.9 of the single) 0.25 / 0.9.
Without the single leg's records, the factor takes its whole-run mean (diluted by the run's end).
Every leg is pressed down by half its horizontal load (Fz = -Fx / 2), and the summaries give the
means' sizes with their signs apart, as icedem's do: the vertical factors are the horizontal ones.

    shielding_test.py TOOLS_DIR
"""
import csv
import json
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

DT = 1.0 / 1024.0  # s: a binary fraction, so every window holds the same number of samples exactly


def series(t, start, scale, end=None):
    f = np.where(t >= start, 1000.0, 0.0)
    f[int(round((start + 3.0) / DT))] = 5000.0  # one peak, 3 s into the ice
    if end is not None:
        f[t >= end] = 0.0
    return scale * f


def write_run(folder, summary, columns):
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "summary.json"), "w") as f:
        json.dump(summary, f)
    with h5py.File(os.path.join(folder, "loads.h5"), "w") as f:
        g = f.create_group("loads")
        for name, values in columns.items():
            g.create_dataset(name, data=values)


def run(tool, *args):
    p = subprocess.run([sys.executable, tool, *args], capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"shielding.py failed ({p.returncode}): {p.stderr}")
    return p.stdout


def rows_of(path):
    with open(path) as f:
        return {r["leg"]: r for r in csv.DictReader(f)}


def close(a, b, what):
    if not abs(float(a) - b) <= 1e-9 * max(1.0, abs(b)):
        sys.exit(f"{what}: {a} != {b}")


def main():
    tool = os.path.join(sys.argv[1], "shielding.py")
    tmp = tempfile.mkdtemp(prefix="icedem_shielding_")
    t = np.arange(int(30.0 / DT)) * DT
    single = series(t, 1.0, 1.0, end=21.0)
    write_run(os.path.join(tmp, "single"),
              {"case": "single", "simulated_time_s": 30.0, "F0_N": 5000.0, "mean_N": float(single.mean()),
               "mean_N_z": float(0.5 * single.mean()), "load_sign": 1, "load_sign_z": -1},
              {"time_s": t, "structure_Fx_N": single, "structure_Fz_N": -0.5 * single})
    legs = {"leg1": (0.5, 1.0), "leg2": (0.875, 0.8), "leg3": (10.5, 0.25)}
    cols = {"time_s": t}
    for name, (start, scale) in legs.items():
        cols[name + "_Fx_N"] = series(t, start, scale)
        cols[name + "_Fz_N"] = -0.5 * cols[name + "_Fx_N"]
    total = sum(cols[n + "_Fx_N"] for n in legs)
    write_run(os.path.join(tmp, "jacket"),
              {"case": "jacket", "simulated_time_s": 30.0, "F0_N": float(total.max()), "mean_N": float(total.mean()),
               "mean_N_z": float(0.5 * total.mean()), "load_sign": 1, "load_sign_z": -1,
               "legs": {n: {"offset_m": [0.0, 0.0]} for n in legs}},
              cols)

    out = os.path.join(tmp, "windowed.csv")
    run(tool, os.path.join(tmp, "jacket"), os.path.join(tmp, "single"), "--window", "10", "--csv", out)
    r = rows_of(out)
    close(r["leg1"]["first_ice_s"], 0.5, "leg1 first ice")
    close(r["leg3"]["first_ice_s"], 10.5, "leg3 first ice")
    close(r["leg1"]["F0_N_single"], 1.0, "leg1 F0 / single")
    close(r["leg2"]["mean_N_single"], 0.8, "leg2 mean / single")
    close(r["leg3"]["F0_N_single"], 0.25, "leg3 F0 / single")
    close(r["leg3"]["mean_N_single"], 0.25, "leg3 mean / single")
    close(r["leg3"]["mean_N_front"], 0.25 / 0.9, "leg3 mean / front legs")
    window_mean = 1000.0 + 4000.0 / (10.0 / DT)  # the single leg's over its window: one peak in 10 s
    close(r["jacket"]["mean_N_single"], total.mean() / (3 * window_mean), "jacket mean / 3 singles")
    close(r["leg3"]["mean_N_z_single"], 0.25, "leg3 vertical mean / single")
    close(r["leg3"]["mean_N_z_front"], 0.25 / 0.9, "leg3 vertical mean / front legs")
    close(r["jacket"]["mean_N_z_single"], total.mean() / (3 * window_mean), "jacket vertical mean / 3 singles")

    # A table of a whole-run reference worked again against the windowed single leg: the same
    # factors as from the records.
    out_whole = os.path.join(tmp, "whole_first.csv")
    loads = os.path.join(tmp, "single", "loads.h5")
    os.rename(loads, loads + ".away")
    run(tool, os.path.join(tmp, "jacket"), os.path.join(tmp, "single"), "--window", "10", "--csv", out_whole)
    os.rename(loads + ".away", loads)
    if abs(float(rows_of(out_whole)["leg3"]["mean_N_single"]) - 0.25) < 1e-6:
        sys.exit("the whole-run reference gave the windowed factor")
    out_again = os.path.join(tmp, "again.csv")
    run(tool, out_whole, os.path.join(tmp, "single"), "--window", "10", "--csv", out_again)
    again = rows_of(out_again)
    for leg in ("leg1", "leg2", "leg3", "jacket"):
        for s in ("F0_N_single", "mean_N_single", "mean_N_z_single"):
            close(again[leg][s], float(r[leg][s]), f"{leg} {s} from the table")
        close(again[leg]["F0_N"], float(r[leg]["F0_N"]), f"{leg} F0 kept")

    # Without the single leg's records: its whole-run mean, which the empty end of its run dilutes.
    os.remove(os.path.join(tmp, "single", "loads.h5"))
    out2 = os.path.join(tmp, "whole.csv")
    text = run(tool, os.path.join(tmp, "jacket"), os.path.join(tmp, "single"), "--window", "10", "--csv", out2)
    if "whole run" not in text:
        sys.exit("the whole-run reference is not named as such:\n" + text)
    whole = rows_of(out2)
    close(whole["leg3"]["mean_N_single"], 0.25 * window_mean / single.mean(), "leg3 mean / whole-run single")
    close(whole["leg3"]["mean_N_z_single"], 0.25 * window_mean / single.mean(),
          "leg3 vertical mean / whole-run single")
    close(whole["jacket"]["mean_N_z_single"], total.mean() / (3 * single.mean()),
          "jacket vertical mean / 3 whole-run singles")
    print("shielding: windowed factors exact on the synthetic jacket")


if __name__ == "__main__":
    main()
