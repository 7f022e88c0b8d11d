#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job: the paper's sweep with every detector
# (scenes/paper.yaml -> results/paper, replacing an earlier one), then prints its summary.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
export GLIBC_TUNABLES=glibc.malloc.mmap_threshold=33554432:glibc.malloc.trim_threshold=268435456
mkdir -p results
./build/app/mvrp sweep scenes/paper.yaml --out results/paper --detectors all --force "$@"
cat results/paper/summary.md
echo
echo "Plots: results/paper/errors.png and results/paper/errors_{x,y,z,psi,theta,phi}.png"
echo "Per-frame results: results/paper/frames.csv; trajectories: results/paper/trajectory_*.tum"
