#!/usr/bin/python3
"""Runs and plots Li et al. 2019's two simulations (scenarios/li2019/, docs/li2019.md).

s1: the robot's observer learns the human's Nash gain while both track a sine. s2: the sharing
rule Q_r = C - Qh_est hands the work to the robot when C rises at t = 20 s. In the style of the
paper's figures: position and reference, efforts, tracking error, and the gains (the human's
true and estimated gain, the robot's gain, with the Nash gains as dashed lines).

    scripts/plot_li2019.py [--phrisim build/phrisim] [--results DIR] [-o OUT_DIR]

Runs the scenarios into DIR (default results/li2019: DIR/s1, DIR/s2), writes li2019_s1 and
li2019_s2 (PNG and PDF) into OUT_DIR (default DIR/plots) and prints the numbers of
docs/li2019.md. Exit 2 (nothing written) when the phrisim binary is missing.
"""
import math
import os
import subprocess
import sys

sys.dont_write_bytecode = True  # importing plot_common leaves no __pycache__ in scripts/
from plot_common import COLOURS, add_out, fail, parser, pyplot, read_columns, save

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCEN = os.path.join(ROOT, "scenarios", "li2019")
# The Nash gains (issue 18; tests/sim/test_li2019.cc checks phrisim's NCGT against them).
NASH = {
    "s1": [(0, 12, [1.4671, 0.2551], [2.6744, 0.4439])],
    "s2": [(0, 20, [9.0056, 11.494], [1.0493, 0.929]),
           (20, 40, [3.9332, 3.5159], [10.7457, 11.8647])],
}


def run(phrisim, name, out):
    cmd = [phrisim, "run", os.path.join(SCEN, name + ".yaml"), "-o", out]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("phrisim failed (%d): %s\n%s" % (r.returncode, " ".join(cmd), r.stderr))
    return read_columns(os.path.join(out, "trajectory.csv"))


def at(c, t):
    i = min(range(len(c["t"])), key=lambda k: abs(c["t"][k] - t))
    return i


def rms(c, key, t0, t1):
    xs = [v for t, v in zip(c["t"], c[key]) if t0 <= t < t1]
    return math.sqrt(sum(x * x for x in xs) / len(xs))


def plot(name, c, out, title):
    plt = pyplot()
    fig, ax = plt.subplots(5, 1, figsize=(8, 11), sharex=True)
    t = c["t"]
    ax[0].plot(t, c["refh_1"], "k:", label="reference")
    ax[0].plot(t, c["x_1"], color=COLOURS[0], label="position")
    ax[0].set_ylabel("x (m)")
    ax[0].legend(fontsize=7)
    ax[1].plot(t, c["uh_1"], color=COLOURS[1], label="human")
    ax[1].plot(t, c["ur_1"], color=COLOURS[2], label="robot")
    ax[1].set_ylabel("effort (N)")
    ax[1].legend(fontsize=7)
    ax[2].plot(t, [x - r for x, r in zip(c["x_1"], c["refh_1"])], color=COLOURS[3])
    ax[2].set_ylabel("error (m)")
    for j, (a, label) in enumerate([(ax[3], "position gain"), (ax[4], "velocity gain")]):
        col = "_1_%d" % (j + 1)
        a.plot(t, c["kh" + col], color=COLOURS[1], label="human (true)")
        a.plot(t, c["kh_est" + col], color=COLOURS[1], ls="--", label="human (estimated)")
        a.plot(t, c["kr" + col], color=COLOURS[2], label="robot")
        for t0, t1, kh, kr in NASH[name]:
            a.hlines([kh[j]], t0, t1, colors=COLOURS[1], linestyles=":", lw=1)
            a.hlines([kr[j]], t0, t1, colors=COLOURS[2], linestyles=":", lw=1,
                     label="Nash" if t0 == 0 else None)
        a.set_ylabel(label)
        a.legend(fontsize=7, ncol=2)
    ax[4].set_xlabel("t (s)")
    for a in ax:
        a.grid(alpha=0.3)
    fig.suptitle(title)
    save(fig, out, "li2019_" + name, dpi=120)


def main():
    ap = parser(__doc__)
    ap.add_argument("--phrisim", default=os.path.join(ROOT, "build", "phrisim"),
                    help="the phrisim binary (default build/phrisim of this tree)")
    ap.add_argument("--results", default=os.path.join("results", "li2019"), metavar="DIR",
                    help="where the runs go (default results/li2019)")
    add_out(ap, "DIR/plots")
    args = ap.parse_args()
    if not os.access(args.phrisim, os.X_OK):
        fail(f"{args.phrisim}: no phrisim binary (build it, or give --phrisim PATH)")
    out = args.out or os.path.join(args.results, "plots")
    s1 = run(args.phrisim, "s1", os.path.join(args.results, "s1"))
    plot("s1", s1, out, "Li et al. 2019, simulation 1: the robot learns the human's gain")
    worst = max(max(abs(s1["kh_est_1_1"][i] / 1.4671 - 1), abs(s1["kh_est_1_2"][i] / 0.2551 - 1))
                for i, t in enumerate(s1["t"]) if t >= 10)
    e = at(s1, 12)
    print("s1: estimated human gain within %.2f %% of Nash over [10, 12] s; robot gain at 12 s "
          "[%.4f, %.4f]" % (100 * worst, s1["kr_1_1"][e], s1["kr_1_2"][e]))
    s2 = run(args.phrisim, "s2", os.path.join(args.results, "s2"))
    plot("s2", s2, out, "Li et al. 2019, simulation 2: the sharing rule, C rises at t = 20 s")
    for t, (_, _, _, kr) in ((19.9, NASH["s2"][0]), (39.9, NASH["s2"][1])):
        i = at(s2, t)
        print("s2: robot gain at %.1f s [%.4f, %.4f] (Nash [%g, %g]: %.2f %%, %.2f %%)" % (
            t, s2["kr_1_1"][i], s2["kr_1_2"][i], kr[0], kr[1],
            100 * abs(s2["kr_1_1"][i] / kr[0] - 1), 100 * abs(s2["kr_1_2"][i] / kr[1] - 1)))
    print("s2: RMS effort human %.4f N (10-20 s) -> %.4f N (30-40 s); robot %.4f N -> %.4f N" % (
        rms(s2, "uh_1", 10, 20), rms(s2, "uh_1", 30, 40), rms(s2, "ur_1", 10, 20),
        rms(s2, "ur_1", 30, 40)))
    print("figures in", out)


if __name__ == "__main__":
    main()
