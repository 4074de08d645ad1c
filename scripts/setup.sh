#!/usr/bin/env bash
# Installs what is missing (Debian 12 packages, as root), builds shankcal in ./build and,
# as root, installs its Python package into Debian's python3, so that
# `python3 -c "import shankcal"` works from any folder.
# Usage: scripts/setup.sh [extra CMake arguments]
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(build-essential cmake pkg-config libceres-dev libeigen3-dev libsuitesparse-dev
          libcli11-dev nlohmann-json3-dev libgtest-dev libgmock-dev python3
          clang libclang-rt-dev   # clang and its libFuzzer runtime: scripts/fuzz.sh
          ninja-build             # scripts/sanitize.sh and fuzz.sh build with it
          python3-dev python3-pybind11 pybind11-dev python3-numpy python3-pandas
          python3-pytest          # the Python module and its tests (README, "Python")
          snakemake)              # the cohort workflow, workflow/Snakefile
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then
    echo "setup: run as root (or install these packages first): ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

jobs=$(nproc 2>/dev/null || echo 2)
# A unity build (each target's files compiled in batches as one translation unit, as
# scripts/sanitize.sh does) with Ninja: a clean build on 2 cores in 129 s instead of
# make's 283 (CPU 215 s instead of 459), the headers (Eigen, Ceres, GoogleTest) being
# compiled once per batch. The binaries' outputs are the same (the 14 h day's OFF.csv,
# GRID.csv and OUT.json, the synthetic days' and the real-gait benchmark's, compared).
# Ninja only where the build directory is new: CMake cannot switch an existing one's
# generator. -DCMAKE_UNITY_BUILD=OFF among the arguments builds file by file.
generator=()
if [ ! -f build/CMakeCache.txt ] && command -v ninja >/dev/null; then
  generator=(-G Ninja)
fi
cmake -S . -B build "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DSHANKCAL_BUILD_PYTHON=ON \
  -DCMAKE_UNITY_BUILD=ON "$@" >/dev/null
cmake --build build -j"$jobs"
if [ "$(id -u)" -eq 0 ]; then
  cmake --install build --component python >/dev/null
else
  echo "setup: not root, so the Python package is not installed; use PYTHONPATH=$PWD/build/python"
fi
