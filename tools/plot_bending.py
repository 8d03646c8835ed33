#!/usr/bin/python3
"""Collects a three-point bending sweep (one icedem run folder per point), writes
bending_sweep.csv, fits.json and bending_sweep.png (sigma_f against brine volume in the manner of
Ji et al. 2015, Figs 4-5, with the fit sigma_f = A exp(-B sqrt(v_b)) and Timco & Weeks (2010)).

usage: plot_bending.py SWEEP_DIR [--wall-time SECONDS]
"""
import argparse
import csv
import json
import math
import pathlib
import sys

PACKING_NAME = {"cubic": "regular", "random": "irregular"}


def timco_weeks(vb):
    """Timco & Weeks (2010) sea-ice flexural strength [Pa]: 1.76 exp(-5.88 sqrt(v_b)) MPa."""
    return 1.76e6 * math.exp(-5.88 * math.sqrt(vb))


def fit(points):
    """Least squares of ln sigma = ln A - B sqrt(v_b); returns (A [Pa], B)."""
    xs = [math.sqrt(vb) for vb, _ in points]
    ys = [math.log(s) for _, s in points]
    n = len(xs)
    if n < 2:
        return None
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    if sxx == 0:
        return None
    slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx
    return math.exp(my - slope * mx), -slope


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sweep_dir")
    ap.add_argument("--wall-time", type=float, default=None, help="wall time of the sweep's runs [s]")
    args = ap.parse_args()
    root = pathlib.Path(args.sweep_dir)
    rows = []
    for summary in sorted(root.glob("*/summary.json")):
        s = json.loads(summary.read_text())
        if "flexural_strength_Pa" not in s or "brine_volume" not in s:
            continue
        if not s.get("beam_failed", False):
            print(f"warning: {summary.parent.name}: the beam did not fail", file=sys.stderr)
        rows.append({
            "diameter_m": s["diameter_m"],
            "packing": PACKING_NAME.get(s["packing"], s["packing"]),
            "salinity_ppt": s["salinity_ppt"],
            "temperature_C": s["temperature_C"],
            "brine_volume": s["brine_volume"],
            "flexural_strength_Pa": s["flexural_strength_Pa"],
            "wall_time_s": s["wall_time_s"],
        })
    if not rows:
        sys.exit(f"no bending runs under {root}")
    rows.sort(key=lambda r: (r["packing"], r["diameter_m"], r["brine_volume"]))
    columns = ["diameter_m", "packing", "salinity_ppt", "temperature_C", "brine_volume", "flexural_strength_Pa"]
    with open(root / "bending_sweep.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        for r in rows:
            w.writerow([f"{r[c]:.6g}" if isinstance(r[c], float) else r[c] for c in columns])

    report = {"runs": len(rows), "wall_time_s": args.wall_time, "fits": [], "size_spread": [], "timco_weeks": []}
    groups = {}
    for r in rows:
        groups.setdefault((r["packing"], r["diameter_m"]), []).append((r["brine_volume"], r["flexural_strength_Pa"]))
    for (packing, d), pts in sorted(groups.items()):
        ab = fit(pts)
        if ab:
            report["fits"].append({"packing": packing, "diameter_m": d, "A_MPa": ab[0] / 1e6, "B": ab[1]})
    for packing in sorted({r["packing"] for r in rows}):
        pts = [(r["brine_volume"], r["flexural_strength_Pa"]) for r in rows if r["packing"] == packing]
        ab = fit(pts)
        if ab:
            report["fits"].append({"packing": packing, "diameter_m": "all", "A_MPa": ab[0] / 1e6, "B": ab[1]})
        # Particle-size independence: at each brine volume, deviation of each D from the mean.
        by_vb = {}
        for r in rows:
            if r["packing"] == packing:
                by_vb.setdefault(round(r["brine_volume"], 6), []).append(r["flexural_strength_Pa"])
        for vb, values in sorted(by_vb.items()):
            if len(values) > 1:
                mean = sum(values) / len(values)
                report["size_spread"].append({"packing": packing, "brine_volume": vb,
                                              "max_deviation_from_mean": max(abs(v / mean - 1) for v in values)})
        # Against Timco & Weeks over v_b 0.005-0.1.
        for r in rows:
            if r["packing"] == packing and 0.005 <= r["brine_volume"] <= 0.1:
                report["timco_weeks"].append({"packing": packing, "diameter_m": r["diameter_m"],
                                              "brine_volume": r["brine_volume"],
                                              "ratio": r["flexural_strength_Pa"] / timco_weeks(r["brine_volume"])})
    (root / "fits.json").write_text(json.dumps(report, indent=2) + "\n")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    packings = sorted({r["packing"] for r in rows}, key=lambda p: 0 if p == "regular" else 1)
    fig, axes = plt.subplots(1, len(packings), figsize=(6.4 * len(packings), 4.8), squeeze=False)
    vb_curve = [0.0005 + i * (0.16 - 0.0005) / 200 for i in range(201)]
    markers = {0.01: "o", 0.015: "s", 0.02: "^"}
    for ax, packing in zip(axes[0], packings):
        for (p, d), pts in sorted(groups.items()):
            if p != packing:
                continue
            pts.sort()
            ax.plot([v for v, _ in pts], [s / 1e6 for _, s in pts], markers.get(round(d, 3), "x"), label=f"DEM, D = {d * 1000:.0f} mm")
            ab = fit(pts)
            if ab:
                ax.plot(vb_curve, [ab[0] * math.exp(-ab[1] * math.sqrt(v)) / 1e6 for v in vb_curve], "-", lw=0.8,
                        label=f"fit D = {d * 1000:.0f} mm: {ab[0] / 1e6:.2f} exp(-{ab[1]:.2f} sqrt(v_b))")
        ax.plot(vb_curve, [timco_weeks(v) / 1e6 for v in vb_curve], "k--", label="Timco & Weeks: 1.76 exp(-5.88 sqrt(v_b))")
        ax.set_xlabel("brine volume v_b")
        ax.set_ylabel("flexural strength sigma_f [MPa]")
        ax.set_title(f"{packing} packing")
        ax.set_xlim(0, 0.16)
        ax.set_ylim(bottom=0)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(root / "bending_sweep.png", dpi=130)
    print(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
