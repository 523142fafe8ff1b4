#!/usr/bin/env bash
# Installs the Debian packages phrisim needs, only those missing. Idempotent; needs root (or
# sudo) only when something is missing. `--test` adds what the test suite needs beyond the
# build: a single-node Slurm with munge (the sharded-batch test); `--fuzz` adds clang-14.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libmujoco-dev libqhull-dev liburdfdom-dev
  libslicot-dev liblapack-dev liblapacke-dev gfortran
  libosmesa6-dev libavcodec-dev libavformat-dev libswscale-dev libavutil-dev
  python3 python3-numpy python3-matplotlib python3-scipy
  python3-dev pybind11-dev python3-pybind11 python3-pytest  # the phrisim Python module, its tests
  clang-format
)

if [ "${1:-}" = "--test" ]; then
  PACKAGES+=(slurm-wlm munge)
elif [ "${1:-}" = "--fuzz" ]; then  # scripts/fuzz.sh: clang's libFuzzer
  PACKAGES+=(clang-14 libclang-rt-14-dev)
fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "deps: installing ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
