#!/usr/bin/env python3
"""One CSV row per case of a run folder (a single run, or a batch with a folder per case), from
its summary.json: the load statistics of the contact force, of the support (dynamometer) force
and the single-step maxima, bonds broken and breaking lengths.

    tools/experiments_table.py RUN_DIR EXPERIMENT     rows
    tools/experiments_table.py --header               the header line
"""
import json
import os
import sys

COLUMNS = ["experiment", "case", "title", "status", "simulated_time_s", "particles", "bonds_broken",
           "F0_N", "Fb_N", "Fc_N", "mean_N", "std_N", "frequency_Hz", "frequency_peaks_Hz", "breaking_peaks",
           "breaking_length_mean_m", "breaking_length_median_m", "F0_N_z", "mean_N_z", "F0_N_support",
           "Fb_N_support", "Fx_step_max_N", "Fz_step_max_N", "wall_time_s", "backend"]


def summaries(run_dir):
    top = os.path.join(run_dir, "summary.json")
    if os.path.exists(top):
        yield os.path.basename(os.path.normpath(run_dir)), top
        return
    for name in sorted(os.listdir(run_dir)):
        path = os.path.join(run_dir, name, "summary.json")
        if os.path.exists(path):
            yield name, path


def main(argv):
    if argv == ["--header"]:
        print(",".join(COLUMNS))
        return
    if len(argv) != 2:
        sys.exit(__doc__)
    run_dir, experiment = argv
    for name, path in summaries(run_dir):
        with open(path) as f:
            s = json.load(f)
        s["experiment"], s["case"] = experiment, name
        s["bonds_broken"] = s.get("bonds_initial", 0) - s.get("bonds_intact", 0)
        row = []
        for c in COLUMNS:
            v = s.get(c, "")
            if isinstance(v, float):
                v = f"{v:.6g}"
            v = str(v)
            row.append('"' + v.replace('"', "'") + '"' if ("," in v or '"' in v) else v)
        print(",".join(row))


if __name__ == "__main__":
    main(sys.argv[1:])
