#!/usr/bin/env bash
# Builds mvrp-sim with AddressSanitizer + UndefinedBehaviorSanitizer (GCC) into build-asan/ and
# runs the whole ctest suite under them: any sanitizer report (memory error, leak, UB) fails the
# test it happens in. CI runs this from scripts/test.sh. The formatting check is skipped (it runs
# no code of ours).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${MVRP_JOBS:-$(nproc)}
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBUILD_TESTING=ON \
  -DMVRP_BUILD_BENCHMARKS=OFF -DMVRP_SANITIZE=address,undefined >/dev/null
cmake --build build-asan -j"$jobs"
# Leaks inside libOSMesa (llvmpipe) are suppressed (tests/lsan.supp); everything else is reported.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export LSAN_OPTIONS="suppressions=$PWD/tests/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
ctest --test-dir build-asan --output-on-failure -j"$jobs" --timeout 1800 -E '^ClangFormat$'
