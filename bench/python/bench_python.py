#!/usr/bin/python3
"""phrisim from Python against its C++ baselines, measured in the same run (BENCHMARKS.md).

    PYTHONPATH=build/python /usr/bin/python3 bench/python/bench_python.py [--repeat 5]

1. Env.step on the UR5 (scenarios/ur5/experiment.yaml, CGT) against a C++ loop calling the
   very same step (EnvCore::step, phrisim._phrisim._time_core_steps): the Python-side cost of
   a step (argument, observation, info dict, tuple). Goal: within 1.3x.
2. phrisim.run_all on the Fig. 4 sweep (57 runs, serial, arrays in memory) against
   `phrisim run scenarios/paper/fig4.yaml -o DIR` (the CLI, files written). Goal: within 5 %.
Wall times, interleaved repeats, medians; CPU times alongside (the machine may be loaded).
"""
import argparse
import os
import statistics
import subprocess
import tempfile
import time

import phrisim
from phrisim import _phrisim

SOURCE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
BIN = os.environ.get("PHRISIM_BIN", os.path.join(SOURCE, "build", "phrisim"))


def timed(f):
    w, c = time.perf_counter(), time.process_time()
    f()
    return time.perf_counter() - w, time.process_time() - c


def env_steps(env, steps):
    obs, info = env.reset()
    for _ in range(steps):
        obs, reward, terminated, truncated, info = env.step(info["u_r_controller"])
        if terminated or truncated:
            obs, info = env.reset()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--steps", type=int, default=20000)
    args = ap.parse_args()

    ur5 = phrisim.load(os.path.join(SOURCE, "scenarios", "ur5", "experiment.yaml"),
                       set={"sweep": {}, "controller.type": "cgt", "sim.duration": 10})
    env = phrisim.Env(ur5)
    env_steps(env, 1000)  # warm-up (scene loaded, caches)
    py, cpp = [], []
    for _ in range(args.repeat):
        py.append(timed(lambda: env_steps(env, args.steps)))
        cpp.append(_phrisim._time_core_steps(ur5, args.steps + 1))
    per_py = statistics.median(w for w, _ in py) / args.steps * 1e6
    per_cpp = statistics.median(w for w, _ in cpp) / (args.steps + 1) * 1e6
    print(f"UR5 step: Env.step {per_py:.2f} us, C++ loop {per_cpp:.2f} us, "
          f"ratio {per_py / per_cpp:.3f} (goal <= 1.3)")

    fig4 = os.path.join(SOURCE, "scenarios", "paper", "fig4.yaml")
    cli_t, py_t = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(args.repeat):
            out = os.path.join(tmp, f"cli{i}")
            cli_t.append(timed(lambda: subprocess.run([BIN, "run", fig4, "-o", out], check=True,
                                                      capture_output=True)))
            py_t.append(timed(lambda: phrisim.run_all(phrisim.load(fig4))))
    # The CLI's CPU time is the child's: process_time() does not see it.
    cli_w = statistics.median(w for w, _ in cli_t)
    py_w = statistics.median(w for w, _ in py_t)
    print(f"Fig. 4 sweep: run_all {py_w:.3f} s, CLI {cli_w:.3f} s, ratio {py_w / cli_w:.3f} "
          f"(goal <= 1.05); run_all CPU {statistics.median(c for _, c in py_t):.3f} s")


if __name__ == "__main__":
    main()
