#!/usr/bin/env bash
# Installs what is missing, builds Release into build/, runs the default experiment (the paper's
# UR5 experiment in MuJoCo) and the paper's simulations, plots them, renders one video, and
# prints where everything is. Usage: scripts/demo.sh [RESULTS_DIR]   (default: results/)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
results="$(realpath -m "${1:-$root/results}")"
"$root/scripts/deps.sh"
echo "== building phrisim (Release) into $root/build: the binary only, not the tests or benchmarks"
"$root/scripts/build.sh" "$root/build" --target phrisim
phrisim="$root/build/phrisim"
py=/usr/bin/python3

echo "== the paper's UR5 experiment (MuJoCo): 3 controllers x alpha {0.2, 0.5, 0.9}"
"$phrisim" run "$root/scenarios/ur5/experiment.yaml" -o "$results/ur5_experiment"

echo "== the same with the IOC-fitted synthetic human (+1 N noise)"
"$phrisim" run "$root/scenarios/ur5/experiment_ioc.yaml" -o "$results/ur5_experiment_ioc"

echo "== the paper's simulations (Sim 1-3, Fig. 4 sweep) on the exact linear plant"
"$phrisim" batch "$root"/scenarios/paper/sim1.yaml "$root"/scenarios/paper/sim2.yaml \
  "$root"/scenarios/paper/sim3.yaml "$root"/scenarios/paper/fig4.yaml -o "$results/paper"

echo "== the Cartesian game in 6 DOF on the UR5 (position and orientation, coupled M, D, K), and the linear model"
"$phrisim" run "$root/scenarios/ur5/six_dof_coupled.yaml" -o "$results/ur5_six_dof"
"$phrisim" run "$root/scenarios/ur5/six_dof_coupled.yaml" --set sim.engine=linear -o "$results/ur5_six_dof_linear"

# The plots (one Python process at a time) and the video (simulation and rendering, encoding on a
# second thread) run side by side so both cores work; the plots' output is shown when they end.
echo "== plots (in the background) and the video of the UR5 run (CGT, alpha 0.5)"
plot_log="$(mktemp)"
trap 'rm -f "$plot_log"' EXIT
(
  "$py" "$root/scripts/plot_paper.py" "$results/paper" -o "$results/plots"
  "$py" "$root/scripts/plot_experiment.py" "$results/ur5_experiment_ioc" -o "$results/plots"
  "$py" "$root/scripts/plot_six_dof.py" "$results/ur5_six_dof" "$results/ur5_six_dof_linear" -o "$results/plots"
) >"$plot_log" 2>&1 &
plots=$!
video_status=0
"$phrisim" render "$root/scenarios/ur5/experiment.yaml" --set 'sweep={}' \
  --set sim.duration=5 --set 'metrics.windows=[3.5]' -o "$results/ur5_cgt_alpha0.5.mp4" --snapshot 1.5 ||
  video_status=$?
plot_status=0
wait "$plots" || plot_status=$?
echo "== plots"
cat "$plot_log"
if [ "$plot_status" -ne 0 ]; then echo "demo.sh: error: the plots failed (exit $plot_status)" >&2; exit "$plot_status"; fi
if [ "$video_status" -ne 0 ]; then echo "demo.sh: error: the video failed (exit $video_status)" >&2; exit "$video_status"; fi

cat <<MSG

phrisim demo done.
  UR5 experiment results : $results/ur5_experiment/   (index.csv, one folder per point)
  ... with the IOC human : $results/ur5_experiment_ioc/
  paper simulations      : $results/paper/            (sim1, sim2, sim3, fig4)
  UR5 in 6 DOF           : $results/ur5_six_dof/      (and the linear model: ur5_six_dof_linear/)
  plots (PNG and PDF)    : $results/plots/   (fig1-fig4, fig5_alpha0.5, fig6_human_cost, eu_table.md, six_dof)
  video                  : $results/ur5_cgt_alpha0.5.mp4   (still: $results/ur5_cgt_alpha0.5.png)
MSG
