#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test (ctest), then the suite under ASan+UBSan
# (sanitize.sh) and the fuzz targets (fuzz.sh). This is what CI runs.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
export LSAN_OPTIONS="suppressions=$PWD/tests/lsan.supp ${LSAN_OPTIONS:-}"
ctest --test-dir build --output-on-failure -j"${MVRP_JOBS:-$(nproc)}" --timeout 900
# Then the same suite under ASan+UBSan, and each fuzz target for MVRP_FUZZ_SECONDS (default 30).
scripts/sanitize.sh
scripts/fuzz.sh
