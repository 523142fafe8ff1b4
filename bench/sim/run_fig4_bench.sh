#!/usr/bin/env bash
# Wall time of the whole Fig. 4 sweep (57 runs, 10 s, 1 ms grid, files written) with phrisim
# (-j 1 and -j 2) and with the SciPy baseline, measured in the same run; best of 3 each.
# Usage: bench/sim/run_fig4_bench.sh [BUILD_DIR]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
bin="${1:-$root/build}/phrisim"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
best() {  # best wall time of 3 runs of "$@"
  local b=1e9
  for _ in 1 2 3; do
    rm -rf "$tmp/out"
    local s e
    s=$(date +%s.%N); "$@" >/dev/null 2>&1; e=$(date +%s.%N)
    b=$(echo "$b $s $e" | awk '{d=$3-$2; print (d<$1)?d:$1}')
  done
  echo "$b"
}
j1=$(best "$bin" run "$root/scenarios/paper/fig4.yaml" -o "$tmp/out")
j2=$(best "$bin" batch "$root/scenarios/paper/fig4.yaml" -j 2 -o "$tmp/out")
sp=$(best /usr/bin/python3 "$root/bench/sim/fig4_scipy.py" "$tmp/out")
echo "fig4 sweep wall time: phrisim run (serial) ${j1}s, phrisim batch -j 2 ${j2}s, scipy ${sp}s"
awk -v a="$j1" -v b="$j2" -v s="$sp" 'BEGIN{printf "speed-up vs scipy: serial %.1fx, -j 2 %.1fx\n", s/a, s/b}'
