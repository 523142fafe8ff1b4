#!/usr/bin/python3
"""The 6-DOF UR5 runs against the exact 6-DOF linear model, and their difference.

    scripts/plot_six_dof.py MUJOCO_DIR LINEAR_DIR [-o OUT_DIR]

MUJOCO_DIR is `phrisim run scenarios/ur5/six_dof_coupled.yaml -o MUJOCO_DIR`, LINEAR_DIR the
same with `--set sim.engine=linear`; each holds controller.type=cgt|lqr|ncgt. Writes
six_dof.png/.pdf into OUT_DIR (default MUJOCO_DIR/plots): per controller (columns) the handle's
position x, y, z and rotation vector rx, ry, rz against time (MuJoCo), and below them the
difference MuJoCo minus linear model (mm, mrad); prints the largest differences.
Exit 2 (nothing written) when a folder or trajectory is missing.
"""
import os
import sys

sys.dont_write_bytecode = True  # importing plot_common leaves no __pycache__ in scripts/
from plot_common import COLOURS, add_out, parser, pyplot, read_columns, require_dir, require_file, save

CONTROLLERS = ["cgt", "lqr", "ncgt"]
NAMES = ["x", "y", "z", "rx", "ry", "rz"]


def main():
    ap = parser(__doc__)
    ap.add_argument("mujoco_dir", metavar="MUJOCO_DIR")
    ap.add_argument("linear_dir", metavar="LINEAR_DIR")
    add_out(ap, "MUJOCO_DIR/plots")
    args = ap.parse_args()
    runs = []
    for d, what in ((args.mujoco_dir, "the MuJoCo run"), (args.linear_dir, "the linear run")):
        require_dir(d, f"{what} of scenarios/ur5/six_dof_coupled.yaml")
    for ctrl in CONTROLLERS:
        pair = []
        for d in (args.mujoco_dir, args.linear_dir):
            p = os.path.join(d, "controller.type=" + ctrl, "trajectory.csv")
            require_file(p, "a point of the controller.type sweep")
            pair.append(read_columns(p))
        runs.append(pair)

    plt = pyplot()
    fig, axes = plt.subplots(4, 3, figsize=(13, 10), sharex=True)
    for c, (ctrl, (mj, lin)) in enumerate(zip(CONTROLLERS, runs)):
        t = mj["t"]
        if len(lin["t"]) != len(t):
            raise SystemExit(f"plot_six_dof.py: error: {ctrl}: the runs have different lengths")
        worst = [0.0, 0.0]
        for i, name in enumerate(NAMES):
            key = "x_%d" % (i + 1)
            row = 0 if i < 3 else 1
            axes[row][c].plot(t, mj[key], color=COLOURS[i % 3], label=name)
            diff = [1e3 * (a - b) for a, b in zip(mj[key], lin[key])]
            axes[row + 2][c].plot(t, diff, color=COLOURS[i % 3], label=name)
            worst[row] = max(worst[row], max(abs(v) for v in diff))
        print("%-5s largest difference MuJoCo - linear: %.3f mm, %.3f mrad" % (ctrl, *worst))
        axes[0][c].set_title("%s (max |MuJoCo - linear| %.2f mm, %.2f mrad)"
                             % (ctrl.upper(), *worst), fontsize=10)
        axes[3][c].set_xlabel("t [s]")
    axes[0][0].set_ylabel("position [m]")
    axes[1][0].set_ylabel("rotation vector [rad]")
    axes[2][0].set_ylabel("MuJoCo - linear:\nposition [mm]")
    axes[3][0].set_ylabel("MuJoCo - linear:\nrotation [mrad]")
    for row in axes:
        for a in row:
            a.grid(alpha=0.3)
        row[0].legend(loc="best", fontsize=8)
    fig.suptitle("UR5 in MuJoCo, 6-DOF admittance: handle pose (top) and its difference from "
                 "the exact linear model (bottom)")
    save(fig, args.out or os.path.join(args.mujoco_dir, "plots"), "six_dof", dpi=110)


if __name__ == "__main__":
    main()
