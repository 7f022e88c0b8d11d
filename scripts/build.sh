#!/usr/bin/env bash
# Configures and builds mvrp-sim into build/ (Release, tests on, benchmarks on). ccache
# (install-deps.sh) makes rebuilds after a checkout cheap; CCACHE_DISABLE=1 turns it off.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${MVRP_JOBS:-$(nproc)}
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=ON -DMVRP_BUILD_BENCHMARKS=ON \
  "${launcher[@]}" >/dev/null
cmake --build build -j"$jobs"
