#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test (ctest). This is what CI runs.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
export LSAN_OPTIONS="suppressions=$PWD/tests/lsan.supp ${LSAN_OPTIONS:-}"
ctest --test-dir build --output-on-failure -j"${MVRP_JOBS:-$(nproc)}" --timeout 900
