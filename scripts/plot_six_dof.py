#!/usr/bin/python3
"""The 6-DOF UR5 runs (scenarios/ur5/six_dof.yaml) against the exact 6-DOF linear model.

    scripts/plot_six_dof.py MUJOCO_DIR LINEAR_DIR [-o OUT_DIR]

MUJOCO_DIR is `phrisim run scenarios/ur5/six_dof.yaml -o MUJOCO_DIR`, LINEAR_DIR the same with
`--set sim.engine=linear`. Writes six_dof.png/.pdf to OUT_DIR (default MUJOCO_DIR/figures): per
controller, the handle's position (x, y, z) and rotation vector (rx, ry, rz) over time, MuJoCo
solid and the linear model dashed, and prints the largest differences.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from plot_experiment import read_trajectory  # noqa: E402  (same folder)

CONTROLLERS = ["cgt", "lqr", "ncgt"]
NAMES = ["x", "y", "z", "rx", "ry", "rz"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("mujoco_dir")
    ap.add_argument("linear_dir")
    ap.add_argument("-o", "--out", default=None)
    args = ap.parse_args()
    out = args.out or os.path.join(args.mujoco_dir, "figures")
    os.makedirs(out, exist_ok=True)

    fig, axes = plt.subplots(2, 3, figsize=(13, 6.5), sharex=True)
    colours = ["tab:red", "tab:green", "tab:blue", "tab:orange", "tab:purple", "tab:brown"]
    for c, ctrl in enumerate(CONTROLLERS):
        folder = "controller.type=" + ctrl
        try:
            mj = read_trajectory(os.path.join(args.mujoco_dir, folder, "trajectory.csv"))
            lin = read_trajectory(os.path.join(args.linear_dir, folder, "trajectory.csv"))
        except OSError as e:
            sys.exit("plot_six_dof: " + str(e))
        t = mj["t"]
        for i, name in enumerate(NAMES):
            key = "x_%d" % (i + 1)
            ax = axes[0 if i < 3 else 1][c]
            ax.plot(t, mj[key], color=colours[i], label=name)
            ax.plot(lin["t"], lin[key], color=colours[i], linestyle="--", linewidth=0.8)
        err_p = max(abs(a - b) for i in range(3) for a, b in zip(mj["x_%d" % (i + 1)], lin["x_%d" % (i + 1)]))
        err_r = max(abs(a - b) for i in range(3, 6) for a, b in zip(mj["x_%d" % (i + 1)], lin["x_%d" % (i + 1)]))
        print("%-5s largest difference MuJoCo - linear: %.3f mm, %.3f mrad" % (ctrl, 1e3 * err_p, 1e3 * err_r))
        axes[0][c].set_title("%s (max |diff| %.2f mm, %.2f mrad)" % (ctrl.upper(), 1e3 * err_p, 1e3 * err_r))
        axes[1][c].set_xlabel("t (s)")
    axes[0][0].set_ylabel("position (m)")
    axes[1][0].set_ylabel("rotation vector (rad)")
    for row in axes:
        row[0].legend(loc="best", fontsize=8)
    fig.suptitle("UR5 in MuJoCo, 6-DOF admittance (solid) vs the exact linear model (dashed)")
    fig.tight_layout()
    for ext in ("png", "pdf"):
        fig.savefig(os.path.join(out, "six_dof." + ext), dpi=110)
    print("plot_six_dof: wrote " + os.path.join(out, "six_dof.png"))


if __name__ == "__main__":
    main()
