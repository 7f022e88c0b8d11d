#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test.
#   scripts/test.sh           everything, what CI runs (.ci/run): the ctest suite, the same suite
#                             under ASan+UBSan (sanitize.sh) and the fuzz targets (fuzz.sh)
#   scripts/test.sh --quick   the inner loop: the build and every test not labelled slow
#                             (ctest -LE slow: unit, gl, cli and python tests; docs/testing.md)
set -euo pipefail
cd "$(dirname "$0")/.."
quick=0
case "${1:-}" in
  --quick) quick=1 ;;
  "") ;;
  *) echo "usage: scripts/test.sh [--quick]" >&2; exit 2 ;;
esac
scripts/install-deps.sh
scripts/build.sh
export LSAN_OPTIONS="suppressions=$PWD/tests/lsan.supp ${LSAN_OPTIONS:-}"
jobs=${MVRP_JOBS:-$(nproc)}
if ((quick)); then
  exec ctest --test-dir build --output-on-failure -j"$jobs" --timeout 300 -LE slow
fi
ctest --test-dir build --output-on-failure -j"$jobs" --timeout 900
# Then the same suite under ASan+UBSan, and each fuzz target for MVRP_FUZZ_SECONDS (default 30).
scripts/sanitize.sh
scripts/fuzz.sh
