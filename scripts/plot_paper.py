#!/usr/bin/python3
"""The paper's Figs. 1-4 (Section III-A) from a phrisim batch of scenarios/paper/.

    scripts/plot_paper.py RESULTS_DIR [-o OUT_DIR] [--window T]

RESULTS_DIR is the output of `phrisim batch scenarios/paper/*.yaml -o RESULTS_DIR`: the folders
sim1, sim2, sim3 and fig4, each with index.csv and one folder per sweep point (a missing one is
skipped with a note; none at all is an error). Writes into OUT_DIR (default RESULTS_DIR/plots),
as PNG and PDF:
  fig1  Sim 1: position, human and robot effort, alpha in {0.2, 0.5, 0.9} x 3 controllers
  fig2  Sim 2: the same with Q_rr = diag(0.1, 1e-4), CGT
  fig3  Sim 3: the same for R_r in {5e-5, 1e-4, 1e-3} at alpha 0.5
  fig4  J_h and J_r over [0, T] against alpha, 3 controllers (T = --window, default 10 s)
Exit 2 (nothing written) when RESULTS_DIR is missing or holds none of these folders.
"""
import os
import sys

sys.dont_write_bytecode = True  # importing plot_common leaves no __pycache__ in scripts/
from plot_common import (COLOURS, LINESTYLE, add_out, fail, parser, pyplot, read_columns,
                         read_index, read_references, require_dir, save)

FIGURES = [("sim1", "fig1"), ("sim2", "fig2"), ("sim3", "fig3"), ("fig4", "fig4")]


def response_figure(folder, out, name, key, title, types=("cgt", "lqr", "ncgt")):
    """Position, human effort and robot effort against time, one colour per value of `key`,
    one line style per controller."""
    plt = pyplot()
    rows = [r for r in read_index(folder) if r["status"] == "ok"]
    values = []
    for r in rows:
        if r[key] not in values:
            values.append(r[key])
    short = {"controller.alpha": "alpha", "weights.Rr": "R_r"}.get(key, key)
    fig, axes = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
    for r in rows:
        ctype = r.get("controller.type", "cgt")
        if ctype not in types:
            continue
        t = read_columns(os.path.join(folder, r["folder"], "trajectory.csv"))
        c = COLOURS[values.index(r[key]) % len(COLOURS)]
        label = f"{ctype.upper()}, {short} = {r[key]}"
        axes[0].plot(t["t"], t["x_1"], LINESTYLE[ctype], color=c, label=label)
        axes[1].plot(t["t"], t["uh_1"], LINESTYLE[ctype], color=c)
        axes[2].plot(t["t"], t["ur_1"], LINESTYLE[ctype], color=c)
    refs = read_references(os.path.join(folder, rows[0]["folder"]))
    axes[0].axhline(refs["ref_h"], color="0.35", lw=0.8, ls="-.", label=f"ref_h = {refs['ref_h']:g} m")
    axes[0].axhline(refs["ref_r"], color="0.6", lw=0.8, ls="-.", label=f"ref_r = {refs['ref_r']:g} m")
    axes[0].set_ylabel("position x [m]")
    axes[1].set_ylabel("human effort u_h [N]")
    axes[2].set_ylabel("robot effort u_r [N]")
    axes[2].set_xlabel("t [s]")
    axes[0].legend(fontsize=7, ncol=2)
    axes[0].set_title(title + ("\nsolid CGT, dashed LQR, dotted NCGT" if len(types) > 1 else ""),
                      fontsize=10)
    for a in axes:
        a.grid(alpha=0.3)
    save(fig, out, name)


def cost_figure(folder, out, window):
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter
    plt = pyplot()
    rows = [r for r in read_index(folder) if r["status"] == "ok"]
    if rows and f"J_h_{window}" not in rows[0]:
        fail(f"{folder}/index.csv has no J_h_{window} column (cost window {window} s not computed)")
    fig, ax = plt.subplots(figsize=(7, 4.8))
    for ctype in ("cgt", "lqr", "ncgt"):
        pts = sorted((float(r["controller.alpha"]), float(r[f"J_h_{window}"]),
                      float(r[f"J_r_{window}"])) for r in rows if r["controller.type"] == ctype)
        if not pts:
            continue
        a = [p[0] for p in pts]
        ax.plot(a, [p[1] for p in pts], LINESTYLE[ctype], color="tab:blue",
                label=f"J_h, {ctype.upper()}")
        ax.plot(a, [p[2] for p in pts], LINESTYLE[ctype], color="tab:red",
                label=f"J_r, {ctype.upper()}")
    ax.set_xlabel("alpha (Pareto weight of the game)")
    ax.set_ylabel(f"cost over [0, {window}] s: J_h (blue), J_r (red)")
    ax.set_yscale("log")
    # Ticks at 1, 2, 5 x 10^k written as plain numbers (0.1, 0.2, 0.5, 1, 2): readable at a glance.
    ax.yaxis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
    ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    ax.yaxis.set_minor_formatter(NullFormatter())
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8, ncol=3)
    ax.set_title("Fig. 4: human cost J_h and robot cost J_r against alpha")
    save(fig, out, "fig4")


def main():
    ap = parser(__doc__)
    ap.add_argument("results", metavar="RESULTS_DIR", help="the batch output folder")
    add_out(ap, "RESULTS_DIR/plots")
    ap.add_argument("--window", default="10", metavar="T",
                    help="Fig. 4's cost window, as written in metrics.windows (default 10)")
    args = ap.parse_args()
    require_dir(args.results, "the output of `phrisim batch scenarios/paper/*.yaml -o DIR`")
    present = [(d, f) for d, f in FIGURES if os.path.isfile(os.path.join(args.results, d,
                                                                        "index.csv"))]
    if not present:
        fail(f"{args.results}: none of sim1, sim2, sim3, fig4 with an index.csv "
             "(expected the output of `phrisim batch scenarios/paper/*.yaml -o DIR`)")
    out = args.out or os.path.join(args.results, "plots")
    for d, _ in FIGURES:
        if (d, _) not in present:
            print(f"skip {d}: no {os.path.join(args.results, d, 'index.csv')}")
    for d, name in present:
        folder = os.path.join(args.results, d)
        if d == "sim1":
            response_figure(folder, out, name, "controller.alpha", "Fig. 1 (Sim 1): varying alpha")
        elif d == "sim2":
            response_figure(folder, out, name, "controller.alpha",
                            "Fig. 2 (Sim 2): Q_rr = diag(0.1, 1e-4), CGT", types=("cgt",))
        elif d == "sim3":
            response_figure(folder, out, name, "weights.Rr", "Fig. 3 (Sim 3): varying R_r, alpha 0.5")
        else:
            cost_figure(folder, out, args.window)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
