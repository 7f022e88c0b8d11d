#!/usr/bin/env python3
"""Monte Carlo sweep: the same scene over many seeds, aggregated.

    /usr/bin/python3 scripts/monte_carlo.py [--scene scenes/noisy_sensor.yaml] [--seeds 10]
        [--detectors harris,susan,fast] [--frames RANGE] [--out results/monte_carlo] [--force]
        [--mvrp build/sim/mvrp]

Runs `mvrp sweep --seed S` for S = 1..N into OUT/seed_S (each a complete sweep directory), then
writes OUT/monte_carlo.csv and OUT/monte_carlo.md: per detector and estimator, the mean and the
standard deviation over seeds of each sweep's mean t_FE, N_miss and |e| of the six components.
The seed drives the sensor noise of every frame and the GPS/INS prior of the first, so use a scene
with sensor noise (the paper scene renders without noise: its seeds only move the prior).
"""
import argparse
import os
import sys

from sweeplib import METRICS, add_common_args, check_mvrp, fail, mean_sd, read_summary, \
    run_main, run_sweep, staged

TOOL = "monte_carlo.py"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    add_common_args(ap, "noisy_sensor.yaml", "monte_carlo")
    ap.add_argument("--seeds", type=int, default=10)
    args = ap.parse_args()
    if args.seeds < 2:
        fail(TOOL, "--seeds: expected at least 2")
    check_mvrp(TOOL, args.mvrp)
    with staged(TOOL, args.out, args.force) as staging:
        values = {}  # (detector, estimator) -> metric -> [per seed]
        for seed in range(1, args.seeds + 1):
            print(f"monte_carlo: seed {seed} of {args.seeds}", file=sys.stderr, flush=True)
            out = os.path.join(staging, f"seed_{seed}")
            extra = ["--seed", str(seed), "--detectors", args.detectors]
            if args.frames:
                extra += ["--frames", args.frames]
            run_sweep(TOOL, args.mvrp, args.scene, out, extra)
            for key, row in read_summary(out).items():
                d = values.setdefault(key, {m: [] for m in METRICS})
                for m in METRICS:
                    d[m].append(row[m])
        stats = {key: {m: mean_sd(v) for m, v in d.items()} for key, d in values.items()}
        with open(os.path.join(staging, "monte_carlo.csv"), "w") as f:
            f.write("detector,estimator,seeds," + ",".join(f"{m}_mean,{m}_sd" for m in METRICS) + "\n")
            for (det, est), d in stats.items():
                cells = [f"{x:.5f}" for m in METRICS for x in d[m]]
                f.write(f"{det},{est},{args.seeds}," + ",".join(cells) + "\n")
        with open(os.path.join(staging, "monte_carlo.md"), "w") as f:
            f.write(f"# Monte Carlo over {args.seeds} seeds: {os.path.basename(args.scene)}\n\n")
            f.write("Mean ± standard deviation over seeds of each sweep's mean.\n\n")
            f.write("| detector | estimator | " + " | ".join(METRICS) + " |\n")
            f.write("|---|---|" + "---|" * len(METRICS) + "\n")
            for (det, est), d in stats.items():
                cells = [f"{d[m][0]:.3f} ± {d[m][1]:.3f}" for m in METRICS]
                f.write(f"| {det} | {est} | " + " | ".join(cells) + " |\n")
    print(open(os.path.join(args.out, "monte_carlo.md")).read())


if __name__ == "__main__":
    run_main(TOOL, main)
