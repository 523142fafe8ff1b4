#!/usr/bin/python3
"""phrisim from Python against its C++ baselines, measured in the same run (BENCHMARKS.md).

    PYTHONPATH=build/python /usr/bin/python3 bench/python/bench_python.py [--repeat 5]

1. Env.step on the UR5 (scenarios/ur5/experiment.yaml, CGT) against a C++ loop calling the
   very same step (EnvCore::step, phrisim._phrisim._time_core_steps): the Python-side cost of
   a step (argument, observation, info dict, tuple). Goal: within 1.3x.
2. phrisim.run_all on the Fig. 4 sweep (57 runs, serial, arrays in memory) against
   `phrisim run scenarios/paper/fig4.yaml -o DIR` (the CLI, files written). Goal: within 5 %.
Interleaved repeats, medians of wall and CPU times (CPU is the steadier on a loaded machine).
"""
import argparse
import os
import resource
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


def timed_child(cmd):
    """Wall time and the child's CPU time (user + system) of a command."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    w = time.perf_counter()
    subprocess.run(cmd, check=True, capture_output=True)
    w = time.perf_counter() - w
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return w, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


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
        cpp.append(_phrisim._time_core_steps(ur5, args.steps)[:2])
    for i, what in enumerate(("wall", "CPU")):
        per_py = statistics.median(t[i] for t in py) / args.steps * 1e6
        per_cpp = statistics.median(t[i] for t in cpp) / args.steps * 1e6
        print(f"UR5 step, {what}: Env.step {per_py:.2f} us, C++ loop {per_cpp:.2f} us, "
              f"ratio {per_py / per_cpp:.3f} (goal <= 1.3)")

    fig4 = os.path.join(SOURCE, "scenarios", "paper", "fig4.yaml")
    cli_t, py_t = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(args.repeat):
            out = os.path.join(tmp, f"cli{i}")
            cli_t.append(timed_child([BIN, "run", fig4, "-o", out]))
            py_t.append(timed(lambda: phrisim.run_all(phrisim.load(fig4))))
    for i, what in enumerate(("wall", "CPU")):
        cli_s = statistics.median(t[i] for t in cli_t)
        py_s = statistics.median(t[i] for t in py_t)
        print(f"Fig. 4 sweep, {what}: run_all {py_s:.3f} s, CLI {cli_s:.3f} s, "
              f"ratio {py_s / cli_s:.3f} (goal <= 1.05)")


if __name__ == "__main__":
    main()
