#!/usr/bin/python3
"""Where a sheet lost its bonds: for each snapshot of RUN_DIR/snapshots.h5, the particles that
hold fewer intact bonds than in the first snapshot, with the distribution (0, 10, 50, 90 and 100
percentiles) of their distances from the sheet's edges as it was in the first snapshot, and a top
view of them coloured by snapshot time.

  where_bonds_broke.py RUN_DIR [OUT.png]     (default RUN_DIR/where_bonds_broke.png)
"""
import pathlib
import sys

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def percentiles(a):
    return " ".join(f"{v:8.3f}" for v in np.percentile(a, [0, 10, 50, 90, 100]))


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    run = pathlib.Path(sys.argv[1])
    out = pathlib.Path(sys.argv[2]) if len(sys.argv) == 3 else run / "where_bonds_broke.png"
    with h5py.File(run / "snapshots.h5", "r") as f:
        snaps = f["snapshots"]
        keys = sorted(snaps.keys(), key=int)
        if len(keys) < 2:
            sys.exit(f"where_bonds_broke.py: {run}/snapshots.h5 holds {len(keys)} snapshot(s); two or more are needed")
        first = snaps[keys[0]]
        bonds0 = first["intact_bonds"][:]
        x0 = first["position"][:]
        lo, hi = x0.min(axis=0), x0.max(axis=0)
        fig, ax = plt.subplots(figsize=(8, 8))
        print("distances in m, percentiles 0 10 50 90 100")
        for k in keys[1:]:
            g = snaps[k]
            t = float(np.ravel(g.attrs["time"])[0])
            bonds = g["intact_bonds"][:]
            lost = bonds < bonds0
            print(f"t = {t:.4f} s: {int(lost.sum())} particles have lost bonds ({int((bonds0 - bonds).sum())} bond ends)")
            if not lost.any():
                continue
            p = x0[lost]  # where those particles started
            print(f"  from the y- or y+ edge {percentiles(np.minimum(p[:, 1] - lo[1], hi[1] - p[:, 1]))}")
            print(f"  from the x- edge       {percentiles(p[:, 0] - lo[0])}")
            print(f"  from the x+ edge       {percentiles(hi[0] - p[:, 0])}")
            now = g["position"][:][lost]
            ax.scatter(now[:, 0], now[:, 1], s=2, label=f"t = {t:.3f} s ({int(lost.sum())} particles)")
    ax.set_xlim(lo[0] - 1, hi[0] + 1)
    ax.set_ylim(lo[1] - 1, hi[1] + 1)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("particles that have lost bonds")
    if ax.collections:
        ax.legend(fontsize="small", loc="upper left")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"where_bonds_broke.py: {out}")


if __name__ == "__main__":
    main()
