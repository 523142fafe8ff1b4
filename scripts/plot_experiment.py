#!/usr/bin/python3
"""The paper's experiment figures (Figs. 5-7) from a phrisim run of the UR5 experiment.

    scripts/plot_experiment.py RESULTS_DIR [-o OUT_DIR] [--window 3.5]

RESULTS_DIR is the output of `phrisim run scenarios/ur5/experiment_ioc.yaml -o RESULTS_DIR`
(index.csv and one folder per point with trajectory.csv, summary.json and
scenario.resolved.yaml). Writes into OUT_DIR (default RESULTS_DIR/plots), as PNG and PDF:
  fig5_alpha0.5   per controller at alpha 0.5: the position with ref_h, ref_r and the shared
                  reference, the measured and nominal human effort, the robot effort
  fig6_human_cost human cost J_h over the window per controller and alpha
and eu_table.md / eu_table.csv (Fig. 7): E_u (eq. 18) over the window, controller x alpha,
computed from trajectory.csv (efforts are held over each step, so the sum times dt is the exact
integral) next to the run's whole-duration summary value.
Exit 2 (nothing written) when RESULTS_DIR or its index.csv is missing.
"""
import csv
import json
import math
import os
import sys

sys.dont_write_bytecode = True  # importing plot_common leaves no __pycache__ in scripts/
from plot_common import (add_out, fail, parser, pyplot, read_columns, read_references,
                         require_dir, save)

CONTROLLERS = ["cgt", "lqr", "ncgt"]


read_trajectory = read_columns


def read_points(results):
    index = os.path.join(results, "index.csv")
    if not os.path.exists(index):
        fail(f"{index}: not found (expected the output of a swept phrisim run)")
    points = []
    with open(index, newline="") as f:
        for row in csv.DictReader(f):
            if row.get("status") != "ok":
                print(f"warning: point {row['folder']} failed: {row.get('reason', '')}",
                      file=sys.stderr)
                continue
            folder = os.path.join(results, row["folder"])
            with open(os.path.join(folder, "summary.json")) as s:
                summary = json.load(s)
            points.append({"type": row["controller.type"],
                           "alpha": float(row["controller.alpha"]),
                           "folder": folder, "summary": summary})
    return points


def e_u(traj, window):
    """eq. 18 on [0, window]: (1 / max |u_h,n|) int ||u_h - u_h,n|| dt (1 DOF)."""
    t = traj["t"]
    dt = t[1] - t[0]
    n = sum(1 for k in traj if k.startswith("uh_") and not k.startswith("uh_nominal"))
    num, peak = 0.0, 0.0
    for i, ti in enumerate(t):
        if ti >= window - 1e-12:
            break
        d = math.sqrt(sum((traj[f"uh_{j}"][i] - traj[f"uh_nominal_{j}"][i]) ** 2
                          for j in range(1, n + 1)))
        un = math.sqrt(sum(traj[f"uh_nominal_{j}"][i] ** 2 for j in range(1, n + 1)))
        num += d * dt
        peak = max(peak, un)
    return num / peak if peak > 0 else float("nan")


def main():
    ap = parser(__doc__)
    ap.add_argument("results", metavar="RESULTS_DIR")
    add_out(ap, "RESULTS_DIR/plots")
    ap.add_argument("--window", type=float, default=3.5, metavar="T",
                    help="the cost window of Fig. 6 and the E_u table (default 3.5 s)")
    args = ap.parse_args()
    require_dir(args.results, "the output of `phrisim run scenarios/ur5/experiment_ioc.yaml`")
    points = read_points(args.results)
    if not points:
        fail(f"{args.results}: no successful point in index.csv")
    out = args.out or os.path.join(args.results, "plots")
    os.makedirs(out, exist_ok=True)
    plt = pyplot()
    alphas = sorted({p["alpha"] for p in points})
    key = fmt = lambda x: f"{x:g}"  # noqa: E731
    W = fmt(args.window)

    # Fig. 5: alpha 0.5
    fig, ax = plt.subplots(3, 3, figsize=(13, 8), sharex=True)
    for c, ctrl in enumerate(CONTROLLERS):
        p = next((p for p in points if p["type"] == ctrl and abs(p["alpha"] - 0.5) < 1e-9), None)
        if p is None:
            continue
        tr = read_trajectory(os.path.join(p["folder"], "trajectory.csv"))
        refs = read_references(p["folder"])
        ax[0, c].plot(tr["t"], tr["x_1"], "k", lw=1.2, label="x")
        ax[0, c].axhline(refs["ref_h"], color="tab:blue", ls="--", lw=0.9, label="ref_h (human)")
        ax[0, c].axhline(refs["ref_r"], color="tab:red", ls="--", lw=0.9, label="ref_r (robot)")
        zr = p["summary"]["controller"].get("z_ref")
        if zr:
            ax[0, c].axhline(zr[0], color="tab:green", ls="-.", lw=1.0,
                             label="shared reference z_ref (CGT)")
        ax[0, c].set_title(f"{ctrl.upper()}, alpha = 0.5")
        ax[1, c].plot(tr["t"], tr["uh_1"], color="tab:blue", lw=0.6, label="u_h measured")
        ax[1, c].plot(tr["t"], tr["uh_nominal_1"], color="tab:orange", lw=1.2,
                      label="u_h nominal")
        ax[2, c].plot(tr["t"], tr["ur_1"], color="tab:red", lw=1.0, label="u_r")
        for r in range(3):
            ax[r, c].grid(alpha=0.3)
            ax[r, c].axvline(args.window, color="0.4", lw=0.8, ls=":")
        ax[0, c].annotate(f"cost window ends, t = {args.window:g} s", (args.window, 0.75),
                          xycoords=("data", "axes fraction"), xytext=(3, 0),
                          textcoords="offset points", fontsize=7, color="0.3")
        ax[2, c].set_xlabel("t [s]")
    ax[0, 0].set_ylabel("position x [m]")
    ax[1, 0].set_ylabel("human effort [N]")
    ax[2, 0].set_ylabel("robot effort [N]")
    for r in range(3):
        ax[r, 0].legend(fontsize=7, loc="best")
    fig.suptitle("Fig. 5: the UR5 experiment at alpha = 0.5 (IOC-fitted synthetic human)")
    save(fig, out, "fig5_alpha0.5", dpi=150)

    # Fig. 6: human cost over the window
    fig, axh = plt.subplots(figsize=(6, 4))
    width = 0.25
    for c, ctrl in enumerate(CONTROLLERS):
        ys = []
        for a in alphas:
            p = next((p for p in points if p["type"] == ctrl and p["alpha"] == a), None)
            ys.append(p["summary"]["costs"][W]["J_h"] if p else float("nan"))
        axh.bar([i + (c - 1) * width for i in range(len(alphas))], ys, width, label=ctrl.upper())
    axh.set_xticks(range(len(alphas)), [f"alpha = {key(a)}" for a in alphas])
    axh.set_ylabel(f"human cost J_h over [0, {W}] s")
    axh.legend()
    axh.grid(axis="y", alpha=0.3)
    axh.set_title(f"Fig. 6: human cost over [0, {W}] s")
    save(fig, out, "fig6_human_cost", dpi=150)

    # E_u table
    rows = []
    for ctrl in CONTROLLERS:
        for a in alphas:
            p = next((p for p in points if p["type"] == ctrl and p["alpha"] == a), None)
            if p is None:
                continue
            tr = read_trajectory(os.path.join(p["folder"], "trajectory.csv"))
            rows.append((ctrl, a, e_u(tr, args.window), p["summary"].get("E_u", float("nan")),
                         p["summary"]["costs"][W]["J_h"], p["summary"]["costs"][W]["J_r"]))
    with open(os.path.join(out, "eu_table.csv"), "w") as f:
        f.write(f"controller,alpha,E_u_{W},E_u_run,J_h_{W},J_r_{W}\n")
        for r in rows:
            f.write(",".join([r[0]] + [repr(x) for x in r[1:]]) + "\n")
    md = [f"| E_u over [0, {W}] s | " + " | ".join(f"alpha {key(a)}" for a in alphas) + " |",
          "|---|" + "---|" * len(alphas)]
    for ctrl in CONTROLLERS:
        vals = [next((f"{r[2]:.3f}" for r in rows if r[0] == ctrl and r[1] == a), "-")
                for a in alphas]
        md.append(f"| {ctrl.upper()} | " + " | ".join(vals) + " |")
    md += ["", f"| J_h over [0, {W}] s | " + " | ".join(f"alpha {key(a)}" for a in alphas) + " |",
           "|---|" + "---|" * len(alphas)]
    for ctrl in CONTROLLERS:
        vals = [next((f"{r[4]:.4g}" for r in rows if r[0] == ctrl and r[1] == a), "-")
                for a in alphas]
        md.append(f"| {ctrl.upper()} | " + " | ".join(vals) + " |")
    with open(os.path.join(out, "eu_table.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    print("\n".join(md))
    print(f"plots and tables in {out}")


if __name__ == "__main__":
    main()
