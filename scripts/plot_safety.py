#!/usr/bin/python3
"""Runs and plots the stability maps of scenarios/safety/ (docs/safety.md).

For each controller (CGT, LQR, NCGT): the simulated points of map_<c>.yaml (human.gain_scale
x human.delay, 20 s each; ok or diverged) with the analytic boundary max_gain_scale of
`phrisim stability` drawn over them on a dense delay grid; and the stiffening human without
and with the energy tank, and the robot's alpha switching pumping it (pumping.yaml) without
and with the tank.

    scripts/plot_safety.py [--phrisim build/phrisim] [--results DIR] [-o OUT_DIR]

Runs into DIR (default results/safety), writes stability_map and stiffening (PNG and PDF)
into OUT_DIR (default DIR/plots) and prints the numbers of the doc's tables. Exit 2 (nothing
written) when the phrisim binary is missing.
"""
import csv
import json
import os
import subprocess
import sys

sys.dont_write_bytecode = True  # importing plot_common leaves no __pycache__ in scripts/
from plot_common import COLOURS, add_out, fail, parser, pyplot, read_columns, save

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCEN = os.path.join(ROOT, "scenarios", "safety")
CONTROLLERS = ["cgt", "lqr", "ncgt"]


def phrisim_run(phrisim, scenario, out):
    # A diverged point exits 1: that is a result here, not a failure of the script.
    r = subprocess.run([phrisim, "run", scenario, "-o", out], capture_output=True, text=True)
    if r.returncode not in (0, 1):
        sys.exit("phrisim failed (%d) on %s:\n%s" % (r.returncode, scenario, r.stderr))


def boundary(phrisim, c, delay):
    r = subprocess.run([phrisim, "stability", os.path.join(SCEN, f"map_{c}.yaml"), "--json",
                        "--set", "sweep={}", "--set", f"controller.type={c}",
                        "--set", f"human.delay={delay}"], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("phrisim stability failed: " + r.stderr)
    return json.loads(r.stdout)["max_gain_scale"]


def main():
    ap = parser(__doc__)
    ap.add_argument("--phrisim", default=os.path.join(ROOT, "build", "phrisim"))
    ap.add_argument("--results", default=os.path.join("results", "safety"))
    add_out(ap, "RESULTS/plots")
    a = ap.parse_args()
    if not os.access(a.phrisim, os.X_OK):
        fail(f"{a.phrisim}: no phrisim binary (build it, or pass --phrisim)")
    out = a.out or os.path.join(a.results, "plots")
    plt = pyplot()

    fig, axes = plt.subplots(1, 3, figsize=(13, 4), sharey=True)
    delays = [i * 0.0025 for i in range(1, 33)]
    for ax, c in zip(axes, CONTROLLERS):
        folder = os.path.join(a.results, f"map_{c}")
        phrisim_run(a.phrisim, os.path.join(SCEN, f"map_{c}.yaml"), folder)
        with open(os.path.join(folder, "index.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        print(f"== {c}: delay, gain_scale, status, spectral_radius, max_gain_scale, t_diverged")
        for r in rows:
            with open(os.path.join(folder, r["folder"], "summary.json")) as f:
                s = json.load(f)
            d, g = float(r["human.delay"]), float(r["human.gain_scale"])
            ok = r["status"] == "ok"
            ax.plot(d * 1e3, g, "o" if ok else "x", color=COLOURS[2] if ok else COLOURS[3],
                    ms=7, mew=2)
            print(f"{d:g} {g:g} {r['status']} {s['stability']['spectral_radius']:.6f} "
                  f"{s['stability']['max_gain_scale']:.4g} {s.get('t_diverged', '')}")
        b = [boundary(a.phrisim, c, d) for d in delays]
        ax.plot([d * 1e3 for d in delays], b, "-", color=COLOURS[0],
                label="analytic boundary (spectral radius 1)")
        ax.set_title(c.upper())
        ax.set_xlabel("human delay (ms)")
        ax.set_ylim(0, 100)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("human.gain_scale")
    axes[0].plot([], [], "o", color=COLOURS[2], label="simulated: bounded 20 s")
    axes[0].plot([], [], "x", color=COLOURS[3], label="simulated: diverged")
    axes[0].legend(loc="upper right", fontsize=8)
    save(fig, out, "stability_map")

    # Top: the stiffening human (fixed robot gains); bottom: the robot's gains pumping it.
    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5))
    rows = [(["stiffening", "stiffening_tank"], "x_1", "|x| (m)"),
            (["pumping", "pumping_tank"], "v_1", "|v| (m/s)")]
    for ax, (names, col, label) in zip(axes, rows):
        for i, name in enumerate(names):
            folder = os.path.join(a.results, name)
            phrisim_run(a.phrisim, os.path.join(SCEN, f"{name}.yaml"), folder)
            tr = read_columns(os.path.join(folder, "trajectory.csv"))
            with open(os.path.join(folder, "summary.json")) as f:
                s = json.load(f)
            print(f"== {name}: {s['status']} t_diverged {s.get('t_diverged')} "
                  f"energy {s['energy']}")
            ax[0].semilogy(tr["t"], [abs(x) + 1e-12 for x in tr[col]], color=COLOURS[i],
                           label=name.replace("_", " + "))
            if "E_tank" in tr:
                ax[1].plot(tr["t"], tr["E_tank"], color=COLOURS[i],
                           label=f"E_tank (J), {name.split('_')[0]}")
        ax[0].set_xlabel("t (s)")
        ax[0].set_ylabel(label)
        ax[0].legend()
        ax[1].set_xlabel("t (s)")
        ax[1].set_ylabel("tank energy (J)")
        ax[1].legend()
    save(fig, out, "stiffening")


if __name__ == "__main__":
    main()
