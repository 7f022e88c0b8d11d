#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job on the paper scene.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
export GLIBC_TUNABLES=glibc.malloc.mmap_threshold=33554432:glibc.malloc.trim_threshold=268435456
./build/sim/mvrp scene scenes/paper.yaml
./build/sim/mvrp truth scenes/paper.yaml
