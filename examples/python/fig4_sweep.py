#!/usr/bin/python3
# %% [markdown]
# # Fig. 4 from Python
# The paper's Fig. 4: the human's and the robot's costs over [0, 10] s against the Pareto
# weight alpha, for CGT, LQR and NCGT (57 runs). Run from the source tree after a build:
#
#     PYTHONPATH=build/python /usr/bin/python3 examples/python/fig4_sweep.py [OUT.png]
#
# Each `# %%` is a cell (VS Code, Jupyter's jupytext, Spyder run them one by one).

# %%
import os
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import phrisim  # noqa: E402

here = os.path.dirname(os.path.abspath(__file__))
scenario = os.path.join(here, "..", "..", "scenarios", "paper", "fig4.yaml")
out = sys.argv[1] if len(sys.argv) > 1 else "fig4_python.png"

# %% [markdown]
# Load the sweep (19 alphas x 3 controllers) and run every point in memory, on two threads.

# %%
sc = phrisim.load(scenario)
start = time.perf_counter()
results = phrisim.run_all(sc, jobs=2)
print(f"{len(results)} runs in {time.perf_counter() - start:.2f} s")

# %% [markdown]
# Each result holds the trajectory as numpy arrays and summary.json as a dict.

# %%
costs = {}  # controller -> (alphas, J_h, J_r)
for r in results:
    ctype, alpha = r.point["controller.type"], float(r.point["controller.alpha"])
    window = r.summary["costs"]["10"]
    costs.setdefault(ctype, []).append((alpha, window["J_h"], window["J_r"]))
for ctype in costs:
    costs[ctype] = np.array(sorted(costs[ctype])).T

# Where CGT's human cost drops below the best of LQR and NCGT (the paper: alpha > 0.6).
a, jh_cgt = costs["cgt"][0], costs["cgt"][1]
better = jh_cgt < np.minimum(costs["lqr"][1], costs["ncgt"][1])
print("CGT's J_h below LQR's and NCGT's for alpha in", a[better])

# %%
fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.2))
style = {"cgt": "-", "lqr": "--", "ncgt": ":"}
for ctype, (alphas, jh, jr) in costs.items():
    left.plot(alphas, jh, style[ctype], color="tab:blue", label=f"J_h {ctype}")
    left.plot(alphas, jr, style[ctype], color="tab:red", label=f"J_r {ctype}")
left.set_yscale("log")
left.set_xlabel("alpha")
left.set_ylabel("cost on [0, 10] s")
left.set_title("Fig. 4: human (blue) and robot (red) costs")
left.grid(alpha=0.3, which="both")
left.legend(fontsize=8, ncol=3)

# The trajectories behind three of the points, straight from the arrays.
for r in results:
    if r.point["controller.type"] == "cgt" and r.point["controller.alpha"] in ("0.2", "0.5", "0.9"):
        right.plot(r.trajectory["t"], r.trajectory["x_1"], label=f"CGT alpha {r.point['controller.alpha']}")
right.axhline(1.0, color="tab:blue", lw=0.8, ls="--", label="human's target")
right.axhline(0.5, color="tab:red", lw=0.8, ls="--", label="robot's target")
right.set_xlabel("t (s)")
right.set_ylabel("x (m)")
right.set_title("positions")
right.grid(alpha=0.3)
right.legend(fontsize=8)
fig.tight_layout()
fig.savefig(out, dpi=110)
print("wrote", out)
