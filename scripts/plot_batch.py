#!/usr/bin/python3
"""Plots of a phrisim batch for report.md: for each file with a sweep, the costs per point.

Usage: plot_batch.py BATCH_DIR NAME...   (reads BATCH_DIR/NAME/index.csv,
writes BATCH_DIR/plots/NAME.png). Exit 3 when matplotlib is not available.
When the sweep has a numeric key, the costs are drawn against it with one line per value of
the other keys; otherwise as bars per point.
"""
import csv
import os
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit(3)


def number(text):
    try:
        return float(text)
    except ValueError:
        return None


def plot_file(root, name):
    with open(os.path.join(root, name, "index.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return
    header = list(rows[0].keys())
    keys = header[1:header.index("status")]
    costs = [c for c in header if c.startswith("J_h_") or c.startswith("J_r_")]
    numeric = [k for k in keys if all(number(r[k]) is not None for r in rows)]
    fig, axes = plt.subplots(1, max(1, len(costs)), figsize=(4.5 * max(1, len(costs)), 3.6),
                             squeeze=False)
    for ax, cost in zip(axes[0], costs):
        if numeric:
            x_key = numeric[0]
            others = [k for k in keys if k != x_key]
            groups = {}
            for r in rows:
                groups.setdefault(tuple(r[k] for k in others), []).append(r)
            for label, members in groups.items():
                pts = sorted((number(r[x_key]), number(r[cost])) for r in members
                             if number(r[cost]) is not None)
                if pts:
                    ax.plot([p[0] for p in pts], [p[1] for p in pts], marker=".",
                            label=",".join(label) or None)
            ax.set_xlabel(x_key)
            if any(others):
                ax.legend(fontsize=7)
        else:
            vals = [number(r[cost]) or 0.0 for r in rows]
            ax.bar(range(len(rows)), vals)
            ax.set_xticks(range(len(rows)))
            ax.set_xticklabels([r["folder"] for r in rows], rotation=60, ha="right", fontsize=6)
        ax.set_title(cost.replace("_", " ", 1).replace("_", " [0, ", 1) + "]", fontsize=9)
        ax.grid(alpha=0.3)
    fig.suptitle(name)
    fig.tight_layout()
    out_dir = os.path.join(root, "plots")
    os.makedirs(out_dir, exist_ok=True)
    part = os.path.join(out_dir, name + ".part.png")
    fig.savefig(part, dpi=110, metadata={"Software": None})
    plt.close(fig)
    os.replace(part, os.path.join(out_dir, name + ".png"))


def main():
    if len(sys.argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    for name in sys.argv[2:]:
        plot_file(sys.argv[1], name)
    return 0


if __name__ == "__main__":
    sys.exit(main())
