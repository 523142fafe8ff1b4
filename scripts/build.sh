#!/usr/bin/env bash
# Configures and builds phrisim. Usage: scripts/build.sh [BUILD_DIR] [--target T]... [cmake args...]
# Without --target everything is built (the binary, tests, benchmarks); scripts/demo.sh builds
# only `--target phrisim`. ccache is used when it is installed. src/'s libraries compile as unity
# builds (PHRISIM_UNITY: 29 % less cold compile CPU, BENCHMARKS.md); -DPHRISIM_UNITY=OFF compiles each file
# alone (scripts/test.sh's sanitizer build does).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
shift || true
targets=()
cmake_args=(-DPHRISIM_UNITY=ON)  # first, so a -DPHRISIM_UNITY=OFF of the caller wins
while [ $# -gt 0 ]; do
  if [ "$1" = "--target" ]; then targets+=(--target "$2"); shift 2; else cmake_args+=("$1"); shift; fi
done
if command -v ccache >/dev/null; then
  cmake_args+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
# A new build folder uses Ninja: it compiles a unit as soon as its own inputs are there, where
# Makefiles wait for every library it links (the cold demo build's cores idled at each
# library). An existing folder keeps the generator it was made with.
if [ ! -f "$build/CMakeCache.txt" ] && command -v ninja >/dev/null; then cmake_args+=(-G Ninja); fi
jobs="$(nproc 2>/dev/null || echo 2)"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release "${cmake_args[@]}" >/dev/null
cmake --build "$build" -j "$jobs" "${targets[@]}"
