#!/bin/sh
# clang-format (the root .clang-format) on the C and C++ sources git tracks -- and only those:
# clang-format mangles CMake files (it once turned ${dir}/file.cc into `${dir} / file.cc`).
# Usage: scripts/format.sh [--check]
set -eu
cd "$(dirname "$0")/.."
files=$(git ls-files '*.cc' '*.h' '*.c' '*.cpp' '*.hpp')
if [ "${1:-}" = "--check" ]; then
  exec clang-format --dry-run -Werror $files
fi
exec clang-format -i $files
