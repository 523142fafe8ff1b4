#!/usr/bin/python3
# %% [markdown]
# # Driving phrisim.Env with a hand-written policy
# The robot's effort comes from Python, step by step, against the synthetic human (here a
# noisy, delayed, lagged one on the UR5 in MuJoCo). Three robots side by side: the scenario's
# own CGT controller (info["u_r_controller"]), a passive robot (u_r = 0) and a hand-written
# policy that shares the load with the human: it estimates the human's push from the measured
# force and adds a fraction of it, plus damping. The synthetic human plays its half of the
# scenario's CGT game, so it aims at the game's shared reference (between its 0.6 m and the
# robot's 0.3 m), whatever the robot does.
#
#     PYTHONPATH=build/python /usr/bin/python3 examples/python/env_policy.py [OUT.png]

# %%
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import phrisim  # noqa: E402

here = os.path.dirname(os.path.abspath(__file__))
scenario = os.path.join(here, "..", "..", "scenarios", "ur5", "experiment.yaml")
out = sys.argv[1] if len(sys.argv) > 1 else "env_policy.png"

sc = phrisim.load(scenario, set={
    "sweep": {}, "controller.type": "cgt", "controller.alpha": 0.5, "sim.duration": 4,
    "metrics.windows": [4],
    "human.noise": {"std": 2.0, "kind": "ou", "tau": 0.1}, "human.delay": 0.05,
    "human.lag": 0.05})
env = phrisim.Env(sc)
print("observation", env.observation_space, "action", env.action_space)

# %% [markdown]
# The policies: each maps (observation, info) to u_r. The observation is what the robot
# measures, [dx, v, f_meas]; info["u_r_controller"] is only used by the first one.

# %%
policies = {
    "scenario's CGT": lambda obs, info: info["u_r_controller"],
    "passive (u_r = 0)": lambda obs, info: np.zeros(1),
    "load sharing (0.8 f_meas - 20 v)": lambda obs, info: np.array([0.8 * obs[2] - 20.0 * obs[1]]),
}


def rollout(policy, seed=0):
    obs, info = env.reset(seed=seed)
    t, x, u_h, u_r, ret = [info["t"]], [obs[0]], [], [], 0.0
    while True:
        action = policy(obs, info)
        u_h.append(info["u_h"][0])
        u_r.append(action[0])
        obs, reward, terminated, truncated, info = env.step(action)
        ret += reward
        t.append(info["t"])
        x.append(obs[0])
        if terminated or truncated:
            return np.array(t), np.array(x), np.array(u_h), np.array(u_r), ret, info


# %%
fig, (ax_x, ax_u) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
for name, policy in policies.items():
    t, x, u_h, u_r, ret, info = rollout(policy)
    print(f"{name:34s} return {ret:9.4f}  final x {x[-1]:.3f} m"
          f"  human's mean |u_h| {np.mean(np.abs(u_h)):.2f} N")
    line, = ax_x.plot(t, x, label=f"{name} (return {ret:.3f})")
    ax_u.plot(t[:-1], u_h, color=line.get_color(), lw=0.8)
    ax_u.plot(t[:-1], u_r, color=line.get_color(), lw=0.8, ls="--")
ax_x.axhline(0.6, color="k", lw=0.6, ls=":", label="human's target")
ax_x.axhline(0.3, color="grey", lw=0.6, ls=":", label="robot's target")
ax_x.set_ylabel("x (m)")
ax_x.legend(fontsize=8)
ax_x.grid(alpha=0.3)
ax_x.set_title("UR5 (MuJoCo), noisy delayed human: three robot policies")
ax_u.set_ylabel("u_h (solid), u_r (dashed) (N)")
ax_u.set_xlabel("t (s)")
ax_u.grid(alpha=0.3)
fig.tight_layout()
fig.savefig(out, dpi=110)
print("wrote", out)
