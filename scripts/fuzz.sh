#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz, Clang 14, ASan+UBSan) into build-fuzz/ and runs each
# for MVRP_FUZZ_SECONDS (default 30) on a copy of its seed corpus. Fails on any crash, sanitizer
# report, leak, hang (an input running > 10 s), allocation > 512 MB or RSS > 2 GB; the input that
# did it is kept in build-fuzz/artifacts/ and its start printed. Prints one summary line per target
# with executions per second and total executions. A target with a tests/fuzz/TARGET.py is a Python
# fuzzer instead (fuzz_campaign: the campaign files of scripts/campaign.py), run for the same time
# with no build; it fails on a traceback, a refusal that is not one line with exit status 2, an
# input running > 5 s or RSS > 1 GB. Usage: scripts/fuzz.sh [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${MVRP_JOBS:-$(nproc)}
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
seconds=${MVRP_FUZZ_SECONDS:-30}
targets=("$@")
((${#targets[@]})) || targets=(fuzz_scene fuzz_trajectory_csv fuzz_gltf fuzz_calibration fuzz_points_csv fuzz_campaign)
native=()
for t in "${targets[@]}"; do
  [[ -f tests/fuzz/$t.py ]] || native+=("$t")
done

if ((${#native[@]})); then
  cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 \
    -DBUILD_TESTING=OFF -DMVRP_FUZZ=ON "${launcher[@]}" >/dev/null
  cmake --build build-fuzz -j"$jobs" --target "${native[@]}"
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
artifacts=$PWD/build-fuzz/artifacts
mkdir -p "$artifacts"
export ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=0${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export LSAN_OPTIONS="suppressions=$PWD/tests/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"

# Prints each reproducer the last run of target $1 kept (its size and first 1 KiB).
print_reproducers() {
  local a
  for a in "$artifacts/$1-"*; do
    [[ -f $a ]] || continue
    echo "fuzz: reproducer $a ($(stat -c %s "$a") bytes):" >&2
    od -An -c -N 1024 "$a" >&2 || true
  done
}

failed=()
summary=()
for t in "${targets[@]}"; do
  if [[ -f tests/fuzz/$t.py ]]; then
    # The Python fuzzer keeps its corpus in memory and prints its own summary line.
    rm -f "$artifacts/$t-"*
    log=$work/$t.log
    echo "fuzz: $t for ${seconds} s" >&2
    rc=0
    timeout --kill-after=10 $((seconds + 120)) /usr/bin/python3 tests/fuzz/"$t".py "$seconds" \
      --artifact-prefix "$artifacts/$t-" >"$log" 2>&1 || rc=$?
    line=$(grep "^fuzz: $t: [0-9]* execs" "$log" | tail -1 || true)
    if ((rc != 0)); then
      failed+=("$t")
      echo "fuzz: $t FAILED (exit $rc):" >&2
      tail -20 "$log" >&2
      print_reproducers "$t"
      line="${line%, *}, FAILED (exit $rc)"
    fi
    summary+=("${line:-fuzz: $t: ? execs, FAILED (exit $rc)}")
    continue
  fi
  corpus=$work/corpus_$t
  mkdir -p "$corpus" "$work/tmp_$t"
  cp tests/fuzz/corpus/"$t"/* "$corpus"/  # the committed seeds are never written to
  dict=()
  [[ -f tests/fuzz/$t.dict ]] && dict=(-dict="tests/fuzz/$t.dict")
  rm -f "$artifacts/$t-"*  # only this run's reproducers
  log=$work/$t.log
  echo "fuzz: $t for ${seconds} s" >&2
  rc=0
  # The outer timeout bounds the run even when the sanitizer's own reporting hangs (LeakSanitizer
  # scanning a 2 GB heap after an out-of-memory): a run that needs it has failed.
  TMPDIR=$work/tmp_$t timeout --kill-after=10 $((seconds + 120)) \
    build-fuzz/tests/fuzz/"$t" "${dict[@]}" -max_total_time="$seconds" \
    -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=512 -detect_leaks=1 -print_final_stats=1 \
    -artifact_prefix="$artifacts/$t-" "$corpus" >"$log" 2>&1 || rc=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *\([0-9]*\).*/\1/p' "$log" | tail -1)
  secs=$(sed -n 's/^Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *\([0-9]*\).*/\1/p' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 || true)
  corpus_n=$(find "$corpus" -type f | wc -l)
  if ((rc != 0)); then
    failed+=("$t")
    echo "fuzz: $t FAILED (exit $rc):" >&2
    grep -E 'ERROR:|SUMMARY:|==ERROR|runtime error|out-of-memory|malloc\(|timeout|leak' "$log" | head -20 >&2 || true
    tail -60 "$log" >&2
    print_reproducers "$t"
  fi
  status=ok
  ((rc == 0)) || status="FAILED (exit $rc)"
  summary+=("fuzz: $t: ${runs:-?} execs in ${secs:-?} s = ${rate:-?} execs/s, ${cov:-cov: ?}, corpus $corpus_n files, $status")
done
printf '%s\n' "${summary[@]}"
if ((${#failed[@]})); then
  echo "fuzz: failed: ${failed[*]} (reproducers in build-fuzz/artifacts/; rerun one with build-fuzz/tests/fuzz/TARGET FILE, or /usr/bin/python3 tests/fuzz/TARGET.py --input FILE)" >&2
  exit 1
fi
