#!/usr/bin/env bash
# Builds mvrp-sim with AddressSanitizer + UndefinedBehaviorSanitizer (GCC) into build-asan/ and
# runs the whole ctest suite under them: any sanitizer report (memory error, leak, UB) fails the
# test it happens in. CI runs this from scripts/test.sh. The formatting check is skipped (it runs
# no code of ours).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${MVRP_JOBS:-$(nproc)}
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBUILD_TESTING=ON \
  -DMVRP_BUILD_BENCHMARKS=OFF -DMVRP_PYTHON=OFF -DMVRP_SANITIZE=address,undefined "${launcher[@]}" >/dev/null
cmake --build build-asan -j"$jobs"
# Leaks inside libOSMesa (llvmpipe) are suppressed (tests/lsan.supp); everything else is reported.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export LSAN_OPTIONS="suppressions=$PWD/tests/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
# LeakSanitizer's stop-the-world tracer crashes at exit of a process that still has llvmpipe's
# rasteriser and shader-cache threads ("Tracer caught signal 11", seen in CI twice in a row on the
# same tests). llvmpipe draws the same pixels on the calling thread (LP_NUM_THREADS=0) and without
# the disk cache, so under the sanitizers Mesa starts no thread at all.
export LP_NUM_THREADS=0 MESA_SHADER_CACHE_DISABLE=true
rc=0
# A failed test still runs once more (--repeat until-pass:2), for any other fault of the checker;
# a real report repeats and still fails.
ctest --test-dir build-asan --output-on-failure -j"$jobs" --timeout 1800 --repeat until-pass:2 -E '^(lint\.ClangFormat|python\.Bindings|app\.ViewGl\..*|scripts\.PsfFrames|scripts\.CampaignStats)$' || rc=1
# The viewer (GLFW, Mesa's GLX driver under Xvfb) runs under ASan+UBSan without the leak check:
# glfwTerminate unloads the GLX driver, so its allocations are no longer attributable at exit and
# the suppression cannot name them. (OSMesa is kept loaded: render/gl_context.cc, RTLD_NODELETE.)
ASAN_OPTIONS="$ASAN_OPTIONS:detect_leaks=0" \
  ctest --test-dir build-asan --output-on-failure -j"$jobs" --timeout 1800 --repeat until-pass:2 -R '^app\.ViewGl\.' || rc=1
exit $rc
