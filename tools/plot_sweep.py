#!/usr/bin/env python3
"""The design chart of an `icedem sweep`: F0, Fb, the mean load and the breaking frequency against
each varied value (one row of panels per varied key, a line for each combination of the other
keys' values), with ISO 19906's horizontal actions (Croasdale, Ralston) beside the DEM's F0.

    plot_sweep.py SWEEP_DIR/sweep.csv [-o sweep.png]

An array value (a velocity) is plotted as its length; a string value as a category.
"""
import argparse
import csv
import math
import sys

FIRST_RESULT = "status"  # sweep.csv: variant, folder, the varied keys, then the results from here


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


def axis_value(text):
    """A varied value as a number: itself, the length of an array, or None for a string."""
    t = text.strip()
    if t.startswith("[") and t.endswith("]"):
        parts = [number(p) for p in t[1:-1].split(",") if p.strip()]
        return math.sqrt(sum(p * p for p in parts)) if parts else math.nan
    v = number(t)
    return None if math.isnan(v) else v


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
        if not rows:
            sys.exit(f"plot_sweep.py: {path} has no variants")
        header = list(rows[0].keys())
    keys = header[2 : header.index(FIRST_RESULT)]
    return keys, rows


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("table")
    ap.add_argument("-o", "--output", default=None)
    args = ap.parse_args()
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    keys, rows = read(args.table)
    out = args.output or args.table.rsplit(".", 1)[0] + ".png"
    panels = [("F0_N", "F0 [N]"), ("Fb_N", "Fb [N]"), ("mean_N", "mean [N]"), ("frequency_Hz", "breaking frequency [Hz]")]
    fig, axes = plt.subplots(len(keys), len(panels), figsize=(4.2 * len(panels), 3.4 * len(keys)), squeeze=False)
    for r, key in enumerate(keys):
        others = [k for k in keys if k != key]
        lines = {}
        for row in rows:
            label = ", ".join(f"{k.split('.')[-1]}={row[k]}" for k in others)
            lines.setdefault(label, []).append(row)
        categories = []
        for row in rows:
            if axis_value(row[key]) is None and row[key] not in categories:
                categories.append(row[key])

        def x_of(row):
            v = axis_value(row[key])
            return float(categories.index(row[key])) if v is None else v

        for c, (col, title) in enumerate(panels):
            ax = axes[r][c]
            for label, members in lines.items():
                members = sorted(members, key=x_of)
                xs = [x_of(m) for m in members]
                ys = [number(m.get(col)) for m in members]
                ax.plot(xs, ys, "o-", label=("DEM " + label).strip() if label else "DEM")
                if col == "F0_N":
                    for iso, style, name in (("iso_croasdale_FH_N", "s--", "Croasdale"), ("iso_ralston_FH_N", "^:", "Ralston")):
                        ys = [number(m.get(iso)) for m in members]
                        if any(not math.isnan(y) for y in ys):
                            ax.plot(xs, ys, style, label=f"ISO 19906 {name}" + (f" ({label})" if label else ""))
            if categories:
                ax.set_xticks(range(len(categories)))
                ax.set_xticklabels(categories, rotation=20)
            else:  # the varied values themselves as the ticks, as given
                ticks = {}
                for row in rows:
                    ticks.setdefault(x_of(row), row[key])
                if len(ticks) <= 8:
                    ax.set_xticks(sorted(ticks))
                    ax.set_xticklabels([ticks[t] for t in sorted(ticks)], rotation=20 if len(ticks) > 4 else 0)
            arrays = any(row[key].strip().startswith("[") for row in rows)
            ax.set_xlabel(f"|{key}|" if arrays else key)
            ax.set_ylabel(title)
            ax.grid(alpha=0.3)
            if c == 0:
                ax.legend(fontsize=7)
    status = {row["status"] for row in rows}
    fig.suptitle(f"icedem sweep: {args.table} ({len(rows)} variants; status {', '.join(sorted(s or 'not run' for s in status))})",
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    main()
