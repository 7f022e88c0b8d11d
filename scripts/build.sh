#!/usr/bin/env bash
# Configures and builds mvrp-sim into build/ (Release, tests on, benchmarks on).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${MVRP_JOBS:-$(nproc)}
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=ON -DMVRP_BUILD_BENCHMARKS=ON >/dev/null
cmake --build build -j"$jobs"
