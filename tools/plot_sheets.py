#!/usr/bin/python3
"""Top views of several runs side by side at their last snapshot, each particle coloured by the
bonds it has lost: the crack patterns of experiments that differ in one rule (lattice, width,
strength). Titles are the runs' folder names with their F0 and Fb from summary.json.

  plot_sheets.py OUT.png RUN_DIR [RUN_DIR ...]
"""
import json
import pathlib
import sys

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    out, runs = pathlib.Path(sys.argv[1]), [pathlib.Path(p) for p in sys.argv[2:]]
    cols = min(len(runs), 3)
    rows = (len(runs) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(5.2 * cols, 4.6 * rows), squeeze=False)
    for ax in axes.flat[len(runs):]:
        ax.axis("off")
    for ax, run in zip(axes.flat, runs):
        with h5py.File(run / "snapshots.h5", "r") as f:
            keys = sorted(f["snapshots"].keys(), key=int)
            first, last = f["snapshots"][keys[0]], f["snapshots"][keys[-1]]
            x = last["position"][:]
            broken = first["intact_bonds"][:] - last["intact_bonds"][:]
            time = last.attrs["time"]
            full = max(1, int(np.max(first["intact_bonds"][:])))
        title = f"{run.name}, t = {time:.2f} s"
        summary = run / "summary.json"
        if summary.exists():
            s = json.loads(summary.read_text())
            title += f"\nF0 {s.get('F0_N', 0):.0f} N, Fb {s.get('Fb_N', 0):.0f} N, {s['particles']} particles"
        sc = ax.scatter(x[:, 0], x[:, 1], c=broken, s=1.5, cmap="inferno_r", vmin=0, vmax=full)
        ax.set_aspect("equal")
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
    fig.colorbar(sc, ax=axes.ravel().tolist(), label="bonds lost by the particle", shrink=0.8)
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
