#!/usr/bin/python3
"""Pictures of icedem runs (matplotlib).

  plot_run.py RUN_DIR          load history (Fig. 8), its spectrum, and top views of the sheet at
                               three snapshot times coloured by broken bonds (Fig. 7), and a
                               histogram of the ice-breaking lengths and of the broken pieces' sizes, and
                               top and side views of the broken pieces at the last snapshot
  plot_run.py SWEEP_DIR        over a folder of runs (e.g. runs/hsva): mean and maximum load and
                               load frequency against the structure's speed (Fig. 11)

PNGs are written into the folder given.
"""
import csv
import gzip
import json
import math
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def has_loads(run):
    return any((run / n).exists() for n in ("loads.csv", "loads.csv.gz", "loads.h5"))


def read_loads(run):
    """The columns of run/loads.csv (or loads.csv.gz, as a run packed off a GPU node has it, or
    loads.h5, the same columns as datasets of its group 'loads')."""
    path, opener = run / "loads.csv", open
    if not path.exists() and (run / "loads.csv.gz").exists():
        path, opener = run / "loads.csv.gz", gzip.open
    if not path.exists() and (run / "loads.h5").exists():
        import h5py

        with h5py.File(run / "loads.h5", "r") as f:
            return {k: f["loads"][k][()] for k in f["loads"]}
    with opener(path, "rt") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{path} holds no records")
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def plot_history(run):
    loads = read_loads(run)
    t = loads["time_s"]
    fig, axes = plt.subplots(3, 1, figsize=(8, 8))
    summary = read_summary(run)
    tau = summary.get("analysis_smoothing_s", 0.0)
    for ax, key, label in [(axes[0], "structure_Fx_N", "Fx [N]"), (axes[1], "structure_Fz_N", "Fz [N]")]:
        if key in loads:
            ax.plot(t, loads[key], lw=0.6, label="recorded" if "legs" not in summary else "jacket (all legs)")
            # A jacket: each leg's own load beside the whole's.
            for leg in summary.get("legs", {}):
                leg_key = leg + key[len("structure"):]
                if leg_key in loads:
                    ax.plot(t, loads[leg_key], lw=0.5, alpha=0.8, label=leg)
            w = int(round(tau / (t[1] - t[0]))) if len(t) > 1 and tau > 0 else 0
            if w > 1:
                ax.plot(t, np.convolve(loads[key], np.ones(w) / w, mode="same"), lw=1.2,
                        label=f"averaged over {tau:.3g} s (breaking cycles)")
            # The ISO 19906 actions on the same ice and cone (summary.json), beside the DEM load.
            comp = "FH" if key.endswith("Fx_N") else "FV"
            for method, style in (("croasdale", "--"), ("ralston", ":")):
                value = summary.get(f"iso_{method}_{comp}_N")
                if value is not None:
                    sign = -1.0 if summary.get("load_sign" + ("" if comp == "FH" else "_z"), 1) < 0 else 1.0
                    # A jacket's summary holds one leg's actions (each leg is the structure's shape).
                    per = ", one leg" if "legs" in summary else ""
                    ax.axhline(sign * value, color="k", ls=style, lw=0.9,
                               label=f"ISO 19906 {method.capitalize()}{per}")
            ax.legend(loc="upper right", fontsize=8)
            ax.set_ylabel(label)
            ax.grid(alpha=0.3)
    axes[1].set_xlabel("time [s]")
    if "structure_Fx_N" in loads and len(t) > 8:
        f = loads["structure_Fx_N"]
        start = np.argmax(np.abs(f) > 0.01 * np.max(np.abs(f)))
        x = f[start:] - f[start:].mean()
        dt = (t[-1] - t[start]) / max(1, len(x) - 1)
        spec = np.abs(np.fft.rfft(x)) / len(x)
        freq = np.fft.rfftfreq(len(x), dt)
        axes[2].plot(freq[1:], spec[1:], lw=0.7)
        axes[2].set_xlim(0, min(60, freq[-1]))
        axes[2].set_xlabel("frequency [Hz]")
        axes[2].set_ylabel("|Fx| spectrum [N]")
        axes[2].grid(alpha=0.3)
    title = json.loads((run / "summary.json").read_text()).get("title", run.name) if (run / "summary.json").exists() else run.name
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(run / "loads.png", dpi=120)
    plt.close(fig)


def read_summary(run):
    path = run / "summary.json"
    return json.loads(path.read_text()) if path.exists() else {}


def plot_breaking_lengths(run):
    """Histogram of the ice-breaking lengths (ice advance between failures) of summary.json."""
    lengths = read_summary(run).get("breaking_lengths_m", [])
    if len(lengths) < 3:
        return
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.hist(lengths, bins=max(5, len(lengths) // 3), edgecolor="black")
    ax.axvline(np.mean(lengths), color="C3", label=f"mean {np.mean(lengths):.3g} m")
    ax.set_xlabel("ice-breaking length [m]")
    ax.set_ylabel("breaking cycles")
    ax.set_title(f"{len(lengths)} breaking cycles")
    ax.legend()
    fig.tight_layout()
    fig.savefig(run / "breaking_lengths.png", dpi=120)
    plt.close(fig)


def last_snapshot(run):
    """The last snapshot of snapshots.h5 (position, radius, time) with each particle's fragment as
    an index into fragment_size (particles per fragment); None without one."""
    path = run / "snapshots.h5"
    if not path.exists():
        return None
    import h5py

    with h5py.File(path, "r") as f:
        keys = sorted(f["snapshots"].keys(), key=int)
        if not keys:
            return None
        g = f["snapshots"][keys[-1]]
        snap = {"position": g["position"][:], "radius": g["radius"][:], "time": g.attrs["time"]}
        fragment = g["fragment"][:]
    _, snap["fragment_index"], snap["fragment_size"] = np.unique(fragment, return_inverse=True, return_counts=True)
    return snap


def cell_area(run, radius):
    """The sheet's area per particle: its lattice cell (square 4 r^2, hexagonal 2 sqrt(3) r^2), or
    for the random plate pi r^2 over its area fraction, from the run's case.resolved.toml."""
    packing = "cubic"
    resolved = run / "case.resolved.toml"
    if resolved.exists():
        import tomllib

        packing = tomllib.loads(resolved.read_text()).get("plate", {}).get("packing", "cubic")
    if packing == "hex":
        return 2.0 * np.sqrt(3.0) * radius**2
    if packing == "random":
        return np.pi * radius**2 / 0.80
    return 4.0 * radius**2


def plot_broken_pieces(run):
    """Sizes of the broken pieces at the last snapshot (the paper's "size of broken blocks"): every
    fragment but the largest (the sheet) with two particles or more; a piece's area is its
    particles' lattice cells (cell_area), its size the side of the square of that area.
    Writes broken_pieces.png and broken_pieces.csv."""
    snap = last_snapshot(run)
    if snap is None:
        return
    radius, time = snap["radius"], snap["time"]
    inverse, counts = snap["fragment_index"], snap["fragment_size"]
    area = np.bincount(inverse, weights=cell_area(run, radius))
    order = np.argsort(counts)[::-1]
    pieces = [k for k in order[1:] if counts[k] >= 2]
    with open(run / "broken_pieces.csv", "w") as out:
        out.write("particles,area_m2,size_m\n")
        for k in pieces:
            out.write(f"{counts[k]},{area[k]:.6g},{np.sqrt(area[k]):.6g}\n")
    if len(pieces) < 3:
        return
    sizes = np.sqrt(area[pieces])
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.hist(sizes, bins=np.logspace(np.log10(sizes.min()), np.log10(sizes.max()), 12), edgecolor="black")
    ax.set_xscale("log")
    ax.set_xlabel("broken piece size sqrt(area) [m]")
    ax.set_ylabel("pieces")
    ax.set_title(f"t = {time:.2f} s: {len(pieces)} pieces of 2 particles or more, "
                 f"{int(np.sum(counts == 1))} single particles")
    fig.tight_layout()
    fig.savefig(run / "broken_pieces.png", dpi=120)
    plt.close(fig)


def plot_fragments(run):
    """Top and side views of the last snapshot coloured by fragment (the intact sheet and the five
    largest broken pieces; the rest grey): where the broken floes went, over, under or aside the
    sheet. Writes fragments.png."""
    snap = last_snapshot(run)
    if snap is None:
        return
    x, time = snap["position"], snap["time"]
    inverse, counts = snap["fragment_index"], snap["fragment_size"]
    largest = np.argsort(counts)[::-1][:6]
    colour = np.full(len(x), 6)
    for rank, k in enumerate(largest):
        colour[inverse == k] = rank
    cmap = matplotlib.colors.ListedColormap(["#4c72b0", "#dd8452", "#55a868", "#c44e52", "#8172b3", "#937860", "#cccccc"])
    fig, axes = plt.subplots(2, 1, figsize=(8, 9), gridspec_kw={"height_ratios": [3, 1]})
    axes[0].scatter(x[:, 0], x[:, 1], c=colour, s=2, cmap=cmap, vmin=-0.5, vmax=6.5)
    axes[0].set_aspect("equal")
    axes[0].set_ylabel("y [m]")
    axes[0].set_title(f"t = {time:.2f} s: the sheet (blue) and the five largest broken pieces "
                      f"({', '.join(str(counts[k]) for k in largest[1:])} particles)", fontsize=9)
    axes[1].scatter(x[:, 0], x[:, 2], c=colour, s=2, cmap=cmap, vmin=-0.5, vmax=6.5)
    axes[1].set_xlabel("x [m]")
    axes[1].set_ylabel("z [m]")
    axes[1].set_xlim(axes[0].get_xlim())
    fig.tight_layout()
    fig.savefig(run / "fragments.png", dpi=120)
    plt.close(fig)


def plot_snapshots(run):
    path = run / "snapshots.h5"
    if not path.exists():
        return
    import h5py

    with h5py.File(path, "r") as f:
        keys = sorted(f["snapshots"].keys(), key=int)
        if not keys:
            return
        picks = [keys[len(keys) // 4], keys[len(keys) // 2], keys[-1]] if len(keys) >= 3 else keys
        initial = f["snapshots"][keys[0]]["intact_bonds"][:]
        full = float(np.max(initial))
        fig, axes = plt.subplots(1, len(picks), figsize=(5 * len(picks), 4.5), squeeze=False)
        for ax, k in zip(axes[0], picks):
            g = f["snapshots"][k]
            x = g["position"][:]
            broken = initial - g["intact_bonds"][:]
            sc = ax.scatter(x[:, 0], x[:, 1], c=broken, s=2, cmap="inferno_r", vmin=0, vmax=full)
            ax.set_aspect("equal")
            ax.set_title(f"t = {g.attrs['time']:.2f} s")
            ax.set_xlabel("x [m]")
            ax.set_ylabel("y [m]")
        fig.colorbar(sc, ax=axes[0].tolist(), label="broken bonds of the particle")
        fig.savefig(run / "snapshots.png", dpi=120)
        plt.close(fig)


def plot_sweep(root):
    rows = []
    for summary in sorted(root.glob("*/summary.json")):
        s = json.loads(summary.read_text())
        case = (summary.parent / "case.resolved.toml").read_text()
        speed = None
        for line in case.splitlines():
            if line.startswith("velocity = [") and "towing" in line:
                speed = abs(float(line.split("[")[1].split(",")[0]))
        if speed is None or "F0_N" not in s:
            continue
        rows.append((speed, s["F0_N"], s["mean_N"], s["frequency_Hz"], s.get("frequency_peaks_Hz", math.nan)))
    if not rows:
        return
    rows.sort()
    v = [r[0] for r in rows]
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    axes[0].plot(v, [r[1] for r in rows], "o-", label="maximum F0")
    axes[0].plot(v, [r[2] for r in rows], "s-", label="mean")
    axes[0].set_xlabel("velocity [m/s]")
    axes[0].set_ylabel("ice load Fx [N]")
    axes[0].legend()
    axes[0].grid(alpha=0.3)
    axes[1].plot(v, [r[3] for r in rows], "o-", label="spectrum peak")
    axes[1].plot(v, [r[4] for r in rows], "s-", label="breaking peaks per second")
    axes[1].set_xlabel("velocity [m/s]")
    axes[1].set_ylabel("load frequency [Hz]")
    axes[1].legend()
    axes[1].grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(root / "velocity_sweep.png", dpi=120)
    plt.close(fig)
    with open(root / "velocity_sweep.csv", "w") as f:
        f.write("velocity_m_per_s,F0_N,mean_N,frequency_Hz,frequency_peaks_Hz\n")
        for r in rows:
            f.write(",".join(f"{x:.6g}" for x in r) + "\n")


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    root = pathlib.Path(sys.argv[1])
    if has_loads(root):
        plot_history(root)
        plot_snapshots(root)
        plot_breaking_lengths(root)
        plot_broken_pieces(root)
        plot_fragments(root)
    else:
        for run in sorted(p for p in root.glob("*") if p.is_dir() and has_loads(p)):
            plot_history(run)
            plot_snapshots(run)
            plot_breaking_lengths(run)
            plot_broken_pieces(run)
            plot_fragments(run)
        plot_sweep(root)


if __name__ == "__main__":
    main()
