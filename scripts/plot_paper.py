#!/usr/bin/python3
"""The paper's Figs. 1-4 from phrisim results.

Usage: scripts/plot_paper.py RESULTS_DIR [OUT_DIR]

RESULTS_DIR holds the outputs of `phrisim batch scenarios/paper/*.yaml -o RESULTS_DIR`, i.e.
RESULTS_DIR/sim1, sim2, sim3, fig4, each with index.csv and one folder per sweep point.
Writes fig1..fig4 as PNG and PDF into OUT_DIR (default RESULTS_DIR/plots).
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STYLE = {"cgt": "-", "lqr": "--", "ncgt": ":"}


def read_index(folder):
    with open(os.path.join(folder, "index.csv"), newline="") as f:
        return list(csv.DictReader(f))


def read_traj(folder):
    cols = {}
    with open(os.path.join(folder, "trajectory.csv"), newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        for h in header:
            cols[h] = []
        for row in reader:
            for h, v in zip(header, row):
                cols[h].append(float(v))
    return cols


def save(fig, out, name):
    fig.tight_layout()
    for ext in ("png", "pdf"):
        fig.savefig(os.path.join(out, f"{name}.{ext}"), dpi=130)
    plt.close(fig)
    print(f"wrote {os.path.join(out, name)}.png/.pdf")


def response_figure(res, out, name, key, title, types=("cgt", "lqr", "ncgt")):
    """Position, human effort and robot effort against time, one colour per value of `key`."""
    folder = os.path.join(res, name)
    if not os.path.isdir(folder):
        print(f"skip {name}: no results in {folder}")
        return
    rows = [r for r in read_index(folder) if r["status"] == "ok"]
    values = []
    for r in rows:
        if r[key] not in values:
            values.append(r[key])
    colours = plt.cm.viridis([i / max(1, len(values) - 1) for i in range(len(values))])
    fig, axes = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
    for r in rows:
        ctype = r.get("controller.type", "cgt")
        if ctype not in types:
            continue
        t = read_traj(os.path.join(folder, r["folder"]))
        c = colours[values.index(r[key])]
        label = f"{ctype} {key.split('.')[-1]}={r[key]}"
        axes[0].plot(t["t"], t["x_1"], STYLE[ctype], color=c, label=label)
        axes[1].plot(t["t"], t["uh_1"], STYLE[ctype], color=c)
        axes[2].plot(t["t"], t["ur_1"], STYLE[ctype], color=c)
    axes[0].set_ylabel("position x [m]")
    axes[1].set_ylabel("human effort u_h [N]")
    axes[2].set_ylabel("robot effort u_r [N]")
    axes[2].set_xlabel("t [s]")
    axes[0].legend(fontsize=7, ncol=2)
    axes[0].set_title(title)
    for a in axes:
        a.grid(alpha=0.3)
    save(fig, out, f"{name}_fig")


def cost_figure(res, out, window="10"):
    folder = os.path.join(res, "fig4")
    if not os.path.isdir(folder):
        print(f"skip fig4: no results in {folder}")
        return
    rows = [r for r in read_index(folder) if r["status"] == "ok"]
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for ctype in ("cgt", "lqr", "ncgt"):
        pts = sorted((float(r["controller.alpha"]), float(r[f"J_h_{window}"]),
                      float(r[f"J_r_{window}"])) for r in rows if r["controller.type"] == ctype)
        if not pts:
            continue
        a = [p[0] for p in pts]
        ax.plot(a, [p[1] for p in pts], STYLE[ctype], color="tab:blue", label=f"J_h {ctype}")
        ax.plot(a, [p[2] for p in pts], STYLE[ctype], color="tab:red", label=f"J_r {ctype}")
    ax.set_xlabel("alpha")
    ax.set_ylabel(f"cost on [0, {window}] s")
    ax.set_yscale("log")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8, ncol=3)
    ax.set_title("Fig. 4: human (blue) and robot (red) costs")
    save(fig, out, "fig4")


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    res = sys.argv[1]
    out = sys.argv[2] if len(sys.argv) > 2 else os.path.join(res, "plots")
    os.makedirs(out, exist_ok=True)
    response_figure(res, out, "sim1", "controller.alpha", "Fig. 1: varying alpha")
    response_figure(res, out, "sim2", "controller.alpha",
                    "Fig. 2: Q_rr = diag(0.1, 1e-4), CGT", types=("cgt",))
    response_figure(res, out, "sim3", "weights.Rr", "Fig. 3: varying R_r (alpha 0.5)")
    cost_figure(res, out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
