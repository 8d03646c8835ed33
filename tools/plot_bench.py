#!/usr/bin/env python3
"""Throughput against particle count from `icedem bench` CSV files: one line per backend, thread
count and batch size (particle-steps/s, log-log), and the kernel shares of the largest run.
    /usr/bin/python3 tools/plot_bench.py bench.csv [more.csv ...] [-o bench.png]"""
import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main(argv):
    files, out = [], None
    i = 0
    while i < len(argv):
        if argv[i] == "-o":
            out = argv[i + 1]
            i += 2
        else:
            files.append(argv[i])
            i += 1
    if not files:
        print(__doc__)
        return 2
    out = out or files[0].rsplit(".", 1)[0] + ".png"
    lines = defaultdict(list)
    for f in files:
        for r in csv.DictReader(open(f)):
            ranks = int(r.get("ranks") or 1)
            key = (r["label"], r["backend"], int(r["threads"]) if r["backend"] != "Cuda" else 0, int(r["batch"]), ranks)
            lines[key].append((float(r["particles"]), float(r["particle_steps_per_s"])))
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for (label, backend, threads, batch, ranks), pts in sorted(lines.items()):
        pts.sort()
        name = (f"{backend}" + (f", {ranks} ranks" if ranks > 1 else "") + (f", {threads} threads" if threads else "")
                + (f", batch {batch}" if batch > 1 else ""))
        if label:
            name += f" ({label})"
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-" if batch == 1 else "s--", label=name)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("particles")
    ax.set_ylabel("particle-steps / s")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title("icedem bench: bonded HSVA sheet broken by the cone")
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
