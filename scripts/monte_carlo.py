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
import csv
import math
import os
import shutil
import subprocess
import sys

METRICS = ["t_fe_ms", "n_miss", "e_x", "e_y", "e_z", "e_psi", "e_theta", "e_phi", "share_ok"]


def mean_sd(v):
    mean = sum(v) / len(v)
    return mean, math.sqrt(sum((x - mean) ** 2 for x in v) / (len(v) - 1))


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("--scene", default=os.path.join(root, "scenes", "noisy_sensor.yaml"))
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--detectors", default="harris,susan,fast")
    ap.add_argument("--frames", default="")
    ap.add_argument("--out", default=os.path.join(root, "results", "monte_carlo"))
    ap.add_argument("--mvrp", default=os.path.join(root, "build", "sim", "mvrp"))
    ap.add_argument("--force", action="store_true", help="replace an existing non-empty --out")
    args = ap.parse_args()
    out_abs = os.path.realpath(args.out)
    if os.getcwd() == out_abs or os.getcwd().startswith(out_abs.rstrip("/") + "/") or out_abs == "/":
        sys.exit(f"monte_carlo.py: --out {args.out}: refusing to write over the working directory or a parent")
    if os.path.isdir(args.out) and os.listdir(args.out) and not args.force:
        sys.exit(f"monte_carlo.py: --out {args.out}: exists and is not empty (use --force to replace it)")
    if args.seeds < 2:
        sys.exit("monte_carlo.py: --seeds: expected at least 2")
    if not os.access(args.mvrp, os.X_OK):
        sys.exit(f"monte_carlo.py: {args.mvrp}: not built (run scripts/build.sh)")
    staging = args.out.rstrip("/") + ".partial"
    shutil.rmtree(staging, ignore_errors=True)
    os.makedirs(staging)
    values = {}  # (detector, estimator) -> metric -> [per seed]
    for seed in range(1, args.seeds + 1):
        out = os.path.join(staging, f"seed_{seed}")
        cmd = [args.mvrp, "sweep", args.scene, "--out", out, "--seed", str(seed), "--quiet",
               "--no-plots", "--detectors", args.detectors]
        if args.frames:
            cmd += ["--frames", args.frames]
        print(f"monte_carlo: seed {seed} of {args.seeds}", file=sys.stderr, flush=True)
        if subprocess.run(cmd).returncode != 0:
            sys.exit(f"monte_carlo.py: the sweep for seed {seed} failed")
        with open(os.path.join(out, "summary.csv"), newline="") as f:
            for row in csv.DictReader(f):
                if row["estimator"] == "paper":
                    continue
                d = values.setdefault((row["detector"], row["estimator"]), {m: [] for m in METRICS})
                for m in METRICS:
                    d[m].append(float(row[m]))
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
    shutil.rmtree(args.out, ignore_errors=True)
    os.rename(staging, args.out)
    print(open(os.path.join(args.out, "monte_carlo.md")).read())


if __name__ == "__main__":
    main()
