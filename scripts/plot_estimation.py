#!/usr/bin/python3
"""Runs and plots the online estimation of the human (scenarios/estimation/, docs/estimation.md).

The mind-change task (the human's target 0.3 m, then 0.6 m from t = 3 s; CGT alpha 0.2) with a
robot that is not told, once per estimator (rls, observer, force), next to the complete-
information run (scenarios/beyond/mind_change_base.yaml): the robot's estimated target against
the human's true one, the position, and the estimated position gain against the human's true
gain (from `phrisim gains`).

    scripts/plot_estimation.py [--phrisim build/phrisim] [--results DIR] [-o OUT_DIR]

Runs the scenarios into DIR (default results/estimation), writes estimation_mind_change (PNG
and PDF) into OUT_DIR (default DIR/plots) and prints, per estimator, t_converged, the final
errors, the number of re-solves and J_h, J_r against the complete-information run. Exit 2
(nothing written) when the phrisim binary is missing.
"""
import json
import os
import subprocess
import sys

sys.dont_write_bytecode = True  # importing plot_common leaves no __pycache__ in scripts/
from plot_common import COLOURS, add_out, fail, parser, pyplot, read_columns, save

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCEN = os.path.join(ROOT, "scenarios")
ESTIMATORS = ["rls", "observer", "force"]


def run(phrisim, scenario, out):
    cmd = [phrisim, "run", os.path.join(SCEN, scenario), "-o", out]
    r = subprocess.run(cmd, capture_output=True, text=True)
    # A run that fails still leaves its files: the figure shows how far it got.
    if not os.path.isfile(os.path.join(out, "trajectory.csv")):
        sys.exit("phrisim failed (%d): %s\n%s" % (r.returncode, " ".join(cmd), r.stderr))
    with open(os.path.join(out, "summary.json")) as f:
        return read_columns(os.path.join(out, "trajectory.csv")), json.load(f)


def true_gain(phrisim):
    cmd = [phrisim, "gains", os.path.join(SCEN, "beyond", "mind_change_base.yaml"), "--json"]
    r = subprocess.run(cmd, capture_output=True, text=True, check=True)
    return json.loads(r.stdout)["K_h"][0]


def last_window(summary):
    return summary["costs"][max(summary["costs"], key=float)]


def main():
    ap = parser(__doc__)
    ap.add_argument("--phrisim", default=os.path.join(ROOT, "build", "phrisim"),
                    help="the phrisim binary (default build/phrisim of this tree)")
    ap.add_argument("--results", default=os.path.join("results", "estimation"), metavar="DIR",
                    help="where the runs go (default results/estimation)")
    add_out(ap, "DIR/plots")
    args = ap.parse_args()
    if not os.access(args.phrisim, os.X_OK):
        fail(f"{args.phrisim}: no phrisim binary (build it, or give --phrisim PATH)")
    out = args.out or os.path.join(args.results, "plots")
    known, known_sum = run(args.phrisim, os.path.join("beyond", "mind_change_base.yaml"),
                           os.path.join(args.results, "known"))
    runs = {k: run(args.phrisim, os.path.join("estimation", f"mind_change_{k}.yaml"),
                   os.path.join(args.results, k)) for k in ESTIMATORS}
    K_true = true_gain(args.phrisim)

    plt = pyplot()
    fig, ax = plt.subplots(3, 1, figsize=(8, 8.5), sharex=True)
    t_ref = runs["rls"][0]
    ax[0].plot(t_ref["t"], t_ref["refh_1"], "k:", lw=2, label="human's true target")
    ax[1].plot(known["t"], known["x_1"], "k:", lw=2, label="complete information")
    ax[2].axhline(K_true[0], color="black", ls=":", lw=2, label="human's true gain")
    for i, k in enumerate(ESTIMATORS):
        c, _ = runs[k]
        ax[0].plot(c["t"], c["refh_est_1"], color=COLOURS[i], label=k)
        ax[1].plot(c["t"], c["x_1"], color=COLOURS[i], label=k)
        ax[2].plot(c["t"], c["kh_est_1_1"], color=COLOURS[i], label=k)
    # The rls estimate jumps far off for a few samples before the data identify the law (the
    # robot plays its prior until then): the axis shows the targets, the caption says so.
    lo, hi = min(t_ref["refh_1"]), max(t_ref["refh_1"])
    ax[0].set_ylim(lo - 0.4, hi + 0.4)
    ax[0].set_title("estimates before the law is identifiable may leave the axis", fontsize=8)
    ax[0].set_ylabel("estimated target (m)")
    ax[1].set_ylabel("x (m)")
    ax[2].set_ylabel("estimated K_h (position, N/m)")
    ax[2].set_xlabel("t (s)")
    for a in ax:
        a.grid(alpha=0.3)
        a.legend(fontsize=7)
    fig.suptitle("The robot estimates a human who changes its mind at t = 3 s")
    save(fig, out, "estimation_mind_change", dpi=120)

    kj = last_window(known_sum)
    print("complete information: J_h %.4f, J_r %.4f" % (kj["J_h"], kj["J_r"]))
    for k in ESTIMATORS:
        _, s = runs[k]
        e = s["estimation"]
        j = last_window(s)
        print("%-8s t_converged %s, final |ref_h error| %.2e m, K_h rel. error %.2e, re-solves %d "
              "(failed %d), J_h %+.1f %%, J_r %+.1f %%, status %s" % (
                  k, e["t_converged"], abs(e["ref_h_error"][0]), e["gain_rel_error"],
                  e["updates"], e.get("failed_updates", 0), 100 * (j["J_h"] / kj["J_h"] - 1),
                  100 * (j["J_r"] / kj["J_r"] - 1), s["status"]))
    print("figures in", out)


if __name__ == "__main__":
    main()
