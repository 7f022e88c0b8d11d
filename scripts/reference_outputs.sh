#!/usr/bin/env bash
# Writes every output a refactor must keep byte-identical, for scripts/compare_outputs.py:
# each shipped scene's sweep (--detectors all, no plots), its frames with depth and labels, its
# `mvrp scene` JSON and `mvrp truth` CSV, and `mvrp estimate` / `mvrp run` on the paper and
# wide-angle frames (with truth and without).
#   scripts/reference_outputs.sh MVRP_EXE OUT_DIR
# Run it with the old and the new binary into two directories, then compare_outputs.py OLD NEW.
set -uo pipefail
cd "$(dirname "$0")/.."
mvrp=$(realpath "$1")
out=$2
mkdir -p "$out"
export GLIBC_TUNABLES=glibc.malloc.mmap_threshold=33554432:glibc.malloc.trim_threshold=268435456
fail=0
run() { "$@" || { echo "reference_outputs: failed: $*" >&2; fail=1; }; }
for s in scenes/*.yaml; do
  n=$(basename "$s" .yaml)
  run "$mvrp" sweep "$s" --detectors all --no-plots --quiet --out "$out/sweep_$n" --force
  run "$mvrp" render "$s" --all --labels --depth --out "$out/render_$n" --force
  "$mvrp" scene "$s" >"$out/scene_$n.json" || fail=1
  "$mvrp" truth "$s" >"$out/truth_$n.csv" || fail=1
done
# mvrp run and estimate read frames without depth images (one image per frame).
for n in paper wide_angle_lens; do
  run "$mvrp" render "scenes/$n.yaml" --all --labels --out "$out/frames_$n" --force
done
/usr/bin/python3 scripts/blob_detector.py "$out/frames_paper" --out "$out/blob.csv" >/dev/null || fail=1
run "$mvrp" estimate scenes/paper.yaml --points "$out/blob.csv" --detector blob \
  --visibility "$out/frames_paper/truth.csv" --out "$out/est_paper" --no-plots --quiet --force
run "$mvrp" estimate scenes/paper.yaml --points "$out/blob.csv" --detector blob --frames 3:40:2 \
  --min-score 0.5 --out "$out/est_paper2" --no-plots --quiet --force
for n in paper wide_angle_lens; do
  run "$mvrp" run "scenes/$n.yaml" --images "$out/frames_$n" \
    --calibration "$out/frames_$n/camera.yaml" --truth "$out/sweep_$n/trajectory_truth.tum" \
    --visibility "$out/frames_$n/truth.csv" --detectors all --out "$out/run_$n" --no-plots \
    --quiet --force
  run "$mvrp" run "scenes/$n.yaml" --images "$out/frames_$n" \
    --calibration "$out/frames_$n/camera.yaml" --prior 0,80,60,0,0,0 --detectors harris,fast+fit \
    --out "$out/runnt_$n" --no-plots --quiet --force
done
exit $fail
