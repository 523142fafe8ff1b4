#!/usr/bin/python3
"""Runs and plots the beyond-the-paper scenarios (scenarios/beyond/, docs/beyond-the-paper.md).

mind_change_*: a human that agrees with the robot (0.3 m) and changes its mind at t = 3 s
(0.6 m), one run per controller (task.ref_h_schedule). handover_schedule: a scheduled alpha
ramp, CGT vs the switching controller.

    scripts/plot_beyond.py [--phrisim build/phrisim] [--results DIR] [-o OUT_DIR]

Runs the scenarios into DIR (default results/beyond: DIR/<name>/...), writes mind_change and
handover_schedule (PNG and PDF) into OUT_DIR (default DIR/plots) and prints the table of the
report. Exit 2 (nothing written) when the phrisim binary is missing.
"""
import json
import os
import subprocess
import sys

sys.dont_write_bytecode = True  # importing plot_common leaves no __pycache__ in scripts/
from plot_common import add_out, fail, parser, pyplot, read_columns, save

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCEN = os.path.join(ROOT, "scenarios", "beyond")
T_SWITCH, DURATION, NEW_TARGET = 3.0, 8.0, 0.6
CONTROLLERS = [("cgt", "fixed CGT (alpha 0.2)"), ("ncgt", "fixed NCGT (alpha 0.2)"),
               ("arbitrated", "arbitrated CGT (force law)"),
               ("switching", "switching NCGT/CGT (force law)")]


def run(phrisim, scenario, out, sets=()):
    cmd = [phrisim, "run", scenario, "-o", out]
    for s in sets:
        cmd += ["--set", s]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("phrisim failed (%d): %s\n%s" % (r.returncode, " ".join(cmd), r.stderr))
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


read_csv = read_columns


def mind_change(phrisim, results_dir, out):
    results = {}
    for key, label in CONTROLLERS:
        d = os.path.join(results_dir, "mind_change_" + key)
        summ = run(phrisim, os.path.join(SCEN, "mind_change_%s.yaml" % key), d)
        traj = read_csv(os.path.join(d, "trajectory.csv"))
        if "alpha" not in traj:
            traj["alpha"] = [summ["controller"]["alpha"]] * len(traj["t"])
        after = [i for i, t in enumerate(traj["t"]) if t >= T_SWITCH - 1e-9]
        c = summ["costs"]["%g" % DURATION]
        results[key] = dict(label=label, traj=traj, J_h=c["J_h"], J_r=c["J_r"],
                            final=summ["final_state"][0],
                            peak_uh2=max(abs(traj["uh_1"][i]) for i in after),
                            peak_ur=max(abs(v) for v in traj["ur_1"]),
                            final_uh=traj["uh_1"][-1],
                            alpha_final=summ.get("alpha_final", traj["alpha"][-1]),
                            switches=summ.get("switches", []))
    plt = pyplot()
    fig, ax = plt.subplots(4, 1, figsize=(8, 10), sharex=True)
    for key, r in results.items():
        t = r["traj"]["t"]
        ax[0].plot(t, r["traj"]["x_1"], label=r["label"])
        ax[1].plot(t, r["traj"]["uh_1"])
        ax[2].plot(t, r["traj"]["ur_1"])
        ax[3].plot(t, r["traj"]["alpha"])
    first = next(iter(results.values()))["traj"]
    ax[0].plot(first["t"], first["refh_1"], "k:", label="human target")
    ax[0].axhline(0.3, color="grey", ls="--", lw=0.8, label="robot target")
    ax[0].set_ylabel("x (m)")
    ax[0].legend(fontsize=7)
    ax[1].set_ylabel("u_h (N)")
    ax[2].set_ylabel("u_r (N)")
    ax[3].set_ylabel("alpha")
    ax[3].set_xlabel("t (s)")
    for a_ in ax:
        a_.axvline(T_SWITCH, color="k", lw=0.5)
        a_.grid(alpha=0.3)
    fig.suptitle("The human changes its mind at t = 3 s (0.3 m -> 0.6 m)")
    save(fig, out, "mind_change", dpi=120)
    print("| controller | final x (m) | short of 0.6 m | J_h (0-8 s) | J_r (0-8 s) | "
          "peak u_h after 3 s (N) | u_h at 8 s (N) | peak u_r (N) | alpha at 8 s | switches |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for key, r in results.items():
        sw = ", ".join("%s->%s at %.3f s" % (s["from"], s["to"], s["t"])
                       for s in r["switches"]) or "-"
        print("| %s | %.3f | %.3f | %.3f | %.3f | %.2f | %.2f | %.2f | %.3f | %s |" % (
            r["label"], r["final"], NEW_TARGET - r["final"], r["J_h"], r["J_r"], r["peak_uh2"],
            abs(r["final_uh"]), r["peak_ur"], r["alpha_final"], sw))


def handover(phrisim, results_dir, out):
    d = os.path.join(results_dir, "handover_schedule")
    subprocess.run([phrisim, "run", os.path.join(SCEN, "handover_schedule.yaml"), "-o", d],
                   check=True, capture_output=True)
    plt = pyplot()
    fig, ax = plt.subplots(4, 1, figsize=(8, 9), sharex=True)
    for folder in sorted(os.listdir(d)):
        p = os.path.join(d, folder, "trajectory.csv")
        if not os.path.exists(p):
            continue
        c = read_csv(p)
        ax[0].plot(c["t"], c["x_1"], label=folder)
        ax[1].plot(c["t"], c["ur_1"])
        ax[2].plot(c["t"], c.get("alpha", [0] * len(c["t"])))
        ax[3].plot(c["t"], c.get("active", [0] * len(c["t"])))
        with open(os.path.join(d, folder, "summary.json")) as f:
            s = json.load(f)
        print("%s: final x %.4f, J_h %.4g, switches %s" % (
            folder, s["final_state"][0], s["costs"]["8"]["J_h"], s.get("switches", [])))
    ax[0].set_ylabel("x (m)")
    ax[0].legend(fontsize=7)
    ax[1].set_ylabel("u_r (N)")
    ax[2].set_ylabel("alpha")
    ax[3].set_ylabel("active (0 cgt, 2 ncgt)")
    ax[3].set_xlabel("t (s)")
    fig.suptitle("A scheduled alpha ramp: CGT against the switching controller")
    save(fig, out, "handover_schedule", dpi=120)


def main():
    ap = parser(__doc__)
    ap.add_argument("--phrisim", default=os.path.join(ROOT, "build", "phrisim"),
                    help="the phrisim binary (default build/phrisim of this tree)")
    ap.add_argument("--results", default=os.path.join("results", "beyond"), metavar="DIR",
                    help="where the runs go (default results/beyond)")
    add_out(ap, "DIR/plots")
    args = ap.parse_args()
    if not os.access(args.phrisim, os.X_OK):
        fail(f"{args.phrisim}: no phrisim binary (build it, or give --phrisim PATH)")
    out = args.out or os.path.join(args.results, "plots")
    mind_change(args.phrisim, args.results, out)
    handover(args.phrisim, args.results, out)
    print("figures in", out)


if __name__ == "__main__":
    main()
