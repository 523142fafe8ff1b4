#!/usr/bin/env bash
# Regenerates the figures committed under docs/figures/ from a fresh run of the scenarios they
# show. Usage: scripts/make_figures.sh [BUILD_DIR] [WORK_DIR]   (default build/, a temporary dir)
# Needs the phrisim binary (scripts/build.sh); the runs go to WORK_DIR, only the PNGs to docs/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
phrisim="$(realpath "${1:-$root/build}")/phrisim"
work="${2:-$(mktemp -d)}"
[ -x "$phrisim" ] || { echo "make_figures.sh: error: no $phrisim (run scripts/build.sh)" >&2; exit 2; }
py=/usr/bin/python3
fig="$root/docs/figures"

echo "== paper (Figs. 1-4)"
"$phrisim" batch "$root"/scenarios/paper/{sim1,sim2,sim3,fig4}.yaml -o "$work/paper" --no-plots
"$py" "$root/scripts/plot_paper.py" "$work/paper" -o "$work/plots"

echo "== UR5 experiment with the IOC human (Figs. 5-6)"
"$phrisim" run "$root/scenarios/ur5/experiment_ioc.yaml" -o "$work/ur5_experiment_ioc"
"$py" "$root/scripts/plot_experiment.py" "$work/ur5_experiment_ioc" -o "$work/plots"

echo "== UR5 in 6 DOF against the linear model"
"$phrisim" run "$root/scenarios/ur5/six_dof_coupled.yaml" -o "$work/six_dof"
"$phrisim" run "$root/scenarios/ur5/six_dof_coupled.yaml" --set sim.engine=linear -o "$work/six_dof_linear"
"$py" "$root/scripts/plot_six_dof.py" "$work/six_dof" "$work/six_dof_linear" -o "$work/plots"

echo "== beyond the paper (a human that changes its mind)"
"$py" "$root/scripts/plot_beyond.py" --phrisim "$phrisim" --results "$work/beyond" -o "$work/plots" >/dev/null

echo "== online estimation of the human"
"$py" "$root/scripts/plot_estimation.py" --phrisim "$phrisim" --results "$work/estimation" -o "$work/plots" >/dev/null

echo "== interaction safety (stability maps, the stiffening human)"
"$py" "$root/scripts/plot_safety.py" --phrisim "$phrisim" --results "$work/safety" -o "$work/plots" >/dev/null

for f in fig1 fig2 fig3 fig4 fig5_alpha0.5 fig6_human_cost six_dof mind_change estimation_mind_change; do
  cp "$work/plots/$f.png" "$fig/$f.png"
done
for f in stability_map stiffening; do
  cp "$work/plots/$f.png" "$fig/safety_$f.png"
done
echo "docs/figures updated from $work"
