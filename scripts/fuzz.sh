#!/usr/bin/env bash
# Runs every libFuzzer target of tests/fuzz for SECONDS each (default 20) with ASan + UBSan.
# Usage: scripts/fuzz.sh [SECONDS] [TARGET...]
# Builds with clang-14 in build-fuzz/ (PHRISIM_FUZZ=ON: the libraries are instrumented too),
# seeds each target from tests/fuzz/corpus/<name>, the shipped scenarios and the test data,
# and keeps the grown corpus in build-fuzz/corpus/<target>. Exits non-zero on any crash, leak,
# timeout (an input running > 10 s counts as a hang) or out-of-memory (> 2 GB); the offending
# input is written to build-fuzz/artifacts/<target>/ -- copy it to tests/fuzz/regressions/<name>/
# once fixed, where every ctest run replays it.
# Needs clang-14 and libclang-rt-14-dev (Debian).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-20}"
shift || true
build="${PHRISIM_FUZZ_BUILD:-$root/build-fuzz}"
jobs="${PHRISIM_JOBS:-2}"

"$root/scripts/deps.sh" --fuzz
for tool in clang-14 clang++-14; do
  command -v "$tool" >/dev/null || { echo "fuzz: $tool missing (apt-get install clang-14 libclang-rt-14-dev)" >&2; exit 2; }
done

# OSS-Fuzz's flags: -O1 and line tables only (reports keep file:line; a quarter less compile
# CPU than -O2 -g on the Eigen-heavy units). NDEBUG as before, so Eigen's asserts stay off.
CC=clang-14 CXX=clang++-14 cmake -S "$root" -B "$build" -DPHRISIM_FUZZ=ON \
  -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="-O1 -gline-tables-only -DNDEBUG" \
  -DCMAKE_C_FLAGS="-O1 -gline-tables-only -DNDEBUG" -DPHRISIM_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j "$jobs" --target fuzz_all

# Longest input each target tries: a scenario file is a few kB, a URDF ~6.5 kB, a CSV many rows.
max_len_of() {
  case "$1" in
    fuzz_set) echo 1024 ;;
    fuzz_ioc_fit) echo 4096 ;;
    fuzz_ioc_csv | fuzz_urdf) echo 16384 ;;
    *) echo 8192 ;;
  esac
}

export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:allocator_may_return_null=1"
export LSAN_OPTIONS="suppressions=$root/tests/fuzz/lsan_fuzz.supp"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"

failed=()
while read -r target seeds; do
  [ -n "$target" ] || continue
  if [ $# -gt 0 ] && [[ " $* " != *" $target "* ]]; then continue; fi
  corpus="$build/corpus/$target"
  artifacts="$build/artifacts/$target"
  mkdir -p "$corpus" "$artifacts"
  # libFuzzer takes directories: seed files (e.g. the UR5 URDF) are copied into the corpus.
  seed_dirs=()
  for s in $seeds; do
    if [ -d "$s" ]; then seed_dirs+=("$s"); else cp -f "$s" "$corpus/"; fi
  done
  echo "== $target: ${seconds}s"
  # shellcheck disable=SC2086
  if ! "$build/tests/fuzz/$target" "$corpus" "${seed_dirs[@]}" \
      -max_total_time="$seconds" -max_len="$(max_len_of "$target")" -timeout=10 \
      -rss_limit_mb=2048 -malloc_limit_mb=2048 -artifact_prefix="$artifacts/" \
      -print_final_stats=1 >"$build/$target.log" 2>&1; then
    failed+=("$target")
    echo "fuzz: $target FAILED (log: $build/$target.log, input under $artifacts/)" >&2
    tail -n 40 "$build/$target.log" >&2
  else
    grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb" "$build/$target.log" | tr '\n' ' '
    echo
  fi
done <"$build/fuzz_targets.txt"

if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: ${#failed[@]} target(s) failed: ${failed[*]}" >&2
  exit 1
fi
echo "fuzz: all targets clean"
