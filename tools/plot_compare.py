#!/usr/bin/python3
"""Load and bond histories of several icedem runs on one time axis (matplotlib).

  plot_compare.py OUT.png [--until T] [--mean S] LABEL=RUN_DIR [LABEL=RUN_DIR ...]

Three panels: the horizontal load Fx on the structure, the vertical load Fz, and the bonds broken
since the start, each as recorded in RUN_DIR/loads.csv (or loads.csv.gz). --until T keeps the
first T seconds; --mean S averages the loads over consecutive windows of S seconds (runs
recorded at different intervals then compare like with like: each record is already the mean
over its interval).
"""
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from plot_run import read_loads  # noqa: E402 (tools/ is the script's folder)


def window_means(t, f, width):
    """Means of f over windows [k S, (k+1) S), placed at the window ends."""
    k = np.floor((t - 1e-12) / width).astype(int)
    k[t <= 0.0] = -1  # the record at t = 0 holds no interval
    keep = k >= 0
    ids, inverse = np.unique(k[keep], return_inverse=True)
    sums = np.bincount(inverse, weights=f[keep])
    counts = np.bincount(inverse)
    return (ids + 1) * width, sums / counts


def option(args, name):
    if name not in args:
        return None
    i = args.index(name)
    value = float(args[i + 1])
    del args[i : i + 2]
    return value


def main():
    args = sys.argv[1:]
    until = option(args, "--until")
    mean = option(args, "--mean")
    if len(args) < 2 or any("=" not in a for a in args[1:]):
        sys.exit(__doc__)
    out = pathlib.Path(args[0])
    fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    for spec in args[1:]:
        label, run = spec.split("=", 1)
        loads = read_loads(pathlib.Path(run))
        t = loads["time_s"]
        keep = t <= until if until is not None else np.ones_like(t, dtype=bool)
        for ax, key in [(axes[0], "structure_Fx_N"), (axes[1], "structure_Fz_N")]:
            if key in loads:
                tk, fk = t[keep], loads[key][keep]
                if mean:
                    tk, fk = window_means(tk, fk, mean)
                ax.plot(tk, fk / 1e3, lw=0.6, label=label)
        broken = loads["bonds_intact"][0] - loads["bonds_intact"]
        axes[2].plot(t[keep], broken[keep], lw=1.0, label=label)
    means = f", {mean * 1e3:g} ms means" if mean else ""
    axes[0].set_ylabel(f"Fx [kN{means}]")
    axes[1].set_ylabel(f"Fz [kN{means}]")
    axes[2].set_ylabel("bonds broken")
    axes[2].set_yscale("symlog", linthresh=10)
    axes[2].set_xlabel("time [s]")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print(f"plot_compare.py: {out}")


if __name__ == "__main__":
    main()
