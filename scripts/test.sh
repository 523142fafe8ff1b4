#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite (ctest): once in Release and
# once with AddressSanitizer + UndefinedBehaviorSanitizer.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="$(nproc 2>/dev/null || echo 2)"
"$root/scripts/deps.sh" --test

echo "== Release build and tests"
"$root/scripts/build.sh" "$root/build"
(cd "$root/build" && ctest --output-on-failure -j "$jobs")

if [ "${PHRISIM_SKIP_SANITIZERS:-0}" != "1" ]; then
  echo "== ASan + UBSan build and tests"
  # -O1 without debug info: sanitizer reports stay readable, and the build stays short on 2 cores.
  # Not a unity build: every file of src/ still compiles alone (its own includes, no clashes).
  "$root/scripts/build.sh" "$root/build-asan" -DPHRISIM_SANITIZE=ON -DPHRISIM_UNITY=OFF -DPHRISIM_BUILD_BENCH=OFF \
    -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS=-O1 -DCMAKE_C_FLAGS=-O1
  export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
  export LSAN_OPTIONS="suppressions=$root/tests/lsan.supp"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  (cd "$root/build-asan" && ctest --output-on-failure -j "$jobs" -LE slow)
fi
