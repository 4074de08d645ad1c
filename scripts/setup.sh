#!/usr/bin/env bash
# Installs what is missing (Debian 12 packages, as root) and builds shankcal in ./build.
# Usage: scripts/setup.sh [extra CMake arguments]
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(build-essential cmake pkg-config libceres-dev libeigen3-dev libsuitesparse-dev
          libcli11-dev nlohmann-json3-dev libgtest-dev libgmock-dev python3
          clang libclang-rt-dev   # clang and its libFuzzer runtime: scripts/fuzz.sh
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
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build build -j"$jobs"
