#!/usr/bin/env python3
"""Settings sweep: the same scene under every combination of scene values, compared.

    /usr/bin/python3 scripts/param_sweep.py --vary estimator.t1_px=3,5,8 [--vary KEY=V1,V2 ...]
        [--scene scenes/paper.yaml] [--detectors harris,susan,fast] [--frames RANGE] [--seed N]
        [--out results/param_sweep] [--force] [--mvrp build/sim/mvrp]

Each --vary names a scene key (as `mvrp sweep --set` takes it: estimator.t1_px,
detectors.fast.threshold, render.sensor.noise_sigma, ...) and its values, comma-separated; every
combination of the values runs one `mvrp sweep --set KEY=VALUE ...` into OUT/run_NNN. The table
OUT/param_sweep.{csv,md} has one row per combination, detector and estimator with the settings,
mean t_FE, N_miss, |e| of the six components and the share of `ok` frames, so "which detector and
estimator settings give the most accurate pose" is one sort away.
"""
import argparse
import csv
import itertools
import os
import sys

from sweeplib import METRICS, add_common_args, check_mvrp, check_settings, fail, read_summary, \
    run_main, run_sweep, split_values, staged

TOOL = "param_sweep.py"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("--vary", action="append", default=[], metavar="KEY=V1,V2,...")
    add_common_args(ap, "paper.yaml", "param_sweep")
    ap.add_argument("--seed", default="")
    args = ap.parse_args()
    if not args.vary:
        fail(TOOL, "--vary: expected at least one KEY=V1,V2,... (e.g. estimator.t1_px=3,5,8)")
    keys, choices = [], []
    for v in args.vary:
        key, eq, values = v.partition("=")
        if not eq or not key or not values or "" in split_values(values):
            fail(TOOL, f"--vary {v}: expected KEY=V1,V2,... (e.g. estimator.t1_px=3,5,8)")
        if key in keys:
            fail(TOOL, f"--vary {v}: {key} is varied twice")
        keys.append(key)
        choices.append(split_values(values))
    check_mvrp(TOOL, args.mvrp)
    combos = list(itertools.product(*choices))
    for combo in combos:  # every combination is checked before the first sweep runs
        check_settings(TOOL, args.mvrp, args.scene, [f"{k}={v}" for k, v in zip(keys, combo)])
    with staged(TOOL, args.out, args.force) as staging:
        rows = []
        for i, combo in enumerate(combos):
            print(f"param_sweep: run {i + 1} of {len(combos)}: " +
                  " ".join(f"{k}={v}" for k, v in zip(keys, combo)), file=sys.stderr, flush=True)
            out = os.path.join(staging, f"run_{i:03d}")
            extra = ["--detectors", args.detectors]
            for k, v in zip(keys, combo):
                extra += ["--set", f"{k}={v}"]
            if args.frames:
                extra += ["--frames", args.frames]
            if args.seed:
                extra += ["--seed", args.seed]
            run_sweep(TOOL, args.mvrp, args.scene, out, extra)
            for (det, est), m in read_summary(out).items():
                rows.append((f"run_{i:03d}", combo, det, est, m))
        with open(os.path.join(staging, "param_sweep.csv"), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["run"] + keys + ["detector", "estimator"] + METRICS)
            for run, combo, det, est, m in rows:
                w.writerow([run, *combo, det, est] + [f"{m[k]:.5f}" for k in METRICS])
        with open(os.path.join(staging, "param_sweep.md"), "w") as f:
            f.write(f"# Settings sweep of {os.path.basename(args.scene)} (estimator mvrp)\n\n")
            f.write("| " + " | ".join(keys) + " | detector | " + " | ".join(METRICS) + " |\n")
            f.write("|" + "---|" * (len(keys) + 1 + len(METRICS)) + "\n")
            for run, combo, det, est, m in rows:
                if est == "mvrp":
                    f.write("| " + " | ".join(combo) + f" | {det} | " +
                            " | ".join(f"{m[k]:.3f}" for k in METRICS) + " |\n")
    print(open(os.path.join(args.out, "param_sweep.md")).read())


if __name__ == "__main__":
    run_main(TOOL, main)
