#!/usr/bin/python3
"""The plots of a phrisim batch's report.md: for each file with a sweep, its costs per point.

    scripts/plot_batch.py BATCH_DIR NAME... [-o OUT_DIR]

Reads BATCH_DIR/NAME/index.csv for each NAME (a file of the batch with a sweep) and writes
OUT_DIR/NAME.png (default OUT_DIR: BATCH_DIR/plots). `phrisim batch` and `phrisim merge` run it
for report.md. When the sweep has a numeric key, every cost column (J_h_T, J_r_T) is drawn
against it with one line per value of the other keys; otherwise as bars per point.
Exit 2 (nothing written) when a folder or index.csv is missing; 3 when matplotlib is missing.
"""
import os
import sys

sys.dont_write_bytecode = True  # importing plot_common leaves no __pycache__ in scripts/
from plot_common import COLOURS, add_out, parser, pyplot, read_index, require_dir, require_file, save


def number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return None


def cost_title(column):
    """J_h_3.5 -> 'J_h over [0, 3.5] s'."""
    player, _, window = column.rpartition("_")
    return f"{player} over [0, {window}] s"


def plot_file(rows, name, out):
    plt = pyplot()
    header = list(rows[0].keys())
    keys = header[1:header.index("status")]
    costs = [c for c in header if c.startswith("J_h_") or c.startswith("J_r_")]
    numeric = [k for k in keys if all(number(r[k]) is not None for r in rows)]
    fig, axes = plt.subplots(1, max(1, len(costs)), figsize=(4.5 * max(1, len(costs)), 3.8),
                             squeeze=False)
    for ax, cost in zip(axes[0], costs):
        if numeric:
            x_key = numeric[0]
            others = [k for k in keys if k != x_key]
            groups = {}
            for r in rows:
                groups.setdefault(tuple(r[k] for k in others), []).append(r)
            for i, (label, members) in enumerate(groups.items()):
                pts = sorted((number(r[x_key]), number(r[cost])) for r in members
                             if number(r[cost]) is not None)
                if pts:
                    ax.plot([p[0] for p in pts], [p[1] for p in pts], marker=".",
                            color=COLOURS[i % len(COLOURS)],
                            label=", ".join(f"{k}={v}" for k, v in zip(others, label)) or None)
            ax.set_xlabel(x_key)
            if others:
                ax.legend(fontsize=7)
        else:
            vals = [number(r[cost]) or 0.0 for r in rows]
            ax.bar(range(len(rows)), vals, color="tab:blue")
            ax.set_xticks(range(len(rows)))
            ax.set_xticklabels([r["folder"] for r in rows], rotation=60, ha="right", fontsize=6)
            ax.set_xlabel("sweep point")
        ax.set_ylabel(cost.rpartition("_")[0] + " (cost)")
        ax.set_title(cost_title(cost), fontsize=9)
        ax.grid(alpha=0.3)
    fig.suptitle(f"{name}: costs per sweep point", fontsize=10)
    save(fig, out, name, exts=("png",), dpi=110)


def main():
    ap = parser(__doc__)
    ap.add_argument("batch_dir", metavar="BATCH_DIR", help="the batch's output folder")
    ap.add_argument("names", metavar="NAME", nargs="+", help="files of the batch with a sweep")
    add_out(ap, "BATCH_DIR/plots")
    ap.add_argument("--wait-for-go", action="store_true",
                    help="import matplotlib, then wait for a line 'plot' on standard input "
                         "(anything else: exit 0 without plotting); `phrisim batch` starts the "
                         "script so while its points run")
    args = ap.parse_args()
    if args.wait_for_go:
        try:
            pyplot()
        except ImportError:
            print("plot_batch.py: error: matplotlib is not available", file=sys.stderr)
            return 3
        if sys.stdin.readline().strip() != "plot":
            return 0
    require_dir(args.batch_dir, "the output folder of `phrisim batch`")
    tables = []
    for name in args.names:
        index = os.path.join(args.batch_dir, name, "index.csv")
        require_file(index, f"the index of the swept file {name}")
        tables.append((name, read_index(os.path.join(args.batch_dir, name))))
    try:
        pyplot()
    except ImportError:
        print("plot_batch.py: error: matplotlib is not available", file=sys.stderr)
        return 3
    out = args.out or os.path.join(args.batch_dir, "plots")
    for name, rows in tables:
        if rows:
            plot_file(rows, name, out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
