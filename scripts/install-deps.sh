#!/usr/bin/env bash
# Installs every Debian package mvrp-sim builds, tests or plots with. Idempotent: returns at once
# when all are already present. Needs root (or sudo) only when something is missing.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libopencv-dev libtinygltf-dev libglfw3-dev libosmesa6-dev libgl-dev libglm-dev
  libceres-dev libcli11-dev libgtest-dev libgmock-dev libbenchmark-dev libyaml-cpp-dev
  python3 python3-matplotlib python3-numpy python3-scipy python3-yaml python3-opencv python3-pytest
  pybind11-dev xvfb xauth clang-format ccache
  parallel slurmctld slurmd slurm-client
  clang-14 libclang-rt-14-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if ((${#missing[@]} == 0)); then
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2
sudo=""
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "install-deps: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  sudo="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q
$sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
