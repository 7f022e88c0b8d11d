#!/usr/bin/env python3
"""Monte Carlo sweep: the same scene over many seeds, aggregated.

    /usr/bin/python3 scripts/monte_carlo.py [--scene scenes/noisy_sensor.yaml] [--seeds 10]
        [--detectors harris,susan,fast] [--frames RANGE] [--out results/monte_carlo] [--force]
        [--mvrp build/app/mvrp]

Runs `mvrp sweep --seed S` for S = 1..N as a campaign (scripts/campaign.py: OUT/runs/NNNNN, each a
complete sweep directory, OUT/merged/ with intervals and percentiles; run again, it resumes), then
writes OUT/monte_carlo.csv and OUT/monte_carlo.md: per detector and estimator, the mean and the
standard deviation over seeds of each sweep's mean t_FE, N_miss and |e| of the six components.
The seed drives the sensor noise of every frame and the GPS/INS prior of the first, so use a scene
with sensor noise (the paper scene renders without noise: its seeds only move the prior, and its
sweeps come out the same). Both files say what the seed drives in the scene, and seeds whose
frames.csv repeats an earlier seed's (timing columns aside) are counted once.
"""
import argparse
import os

import campaign
from sweeplib import METRICS, add_common_args, fail, mean_sd, read_summary, run_main

TOOL = "monte_carlo.py"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    add_common_args(ap, "noisy_sensor.yaml", "monte_carlo")
    ap.add_argument("--seeds", type=int, default=10)
    args = ap.parse_args()
    if args.seeds < 2:
        fail(TOOL, "--seeds: expected at least 2")
    spec = {"name": "monte_carlo", "scenes": [os.path.abspath(args.scene)],
            "seeds": list(range(1, args.seeds + 1)), "grid": {}, "set": {},
            "detectors": args.detectors, "frames": args.frames}
    tasks = campaign.run_preset(TOOL, spec, args.out, args.mvrp, args.force, args.jobs)
    conds, order = campaign.load_campaign(os.path.abspath(args.out), tasks)
    c = conds[order[0]]
    distinct = [c["sweeps"][i] for i in sorted(set(c["whole"]))]
    note = campaign.seed_note(c["sources"])
    dup = campaign.duplicate_note(c)
    values = {}  # (detector, estimator) -> metric -> [per distinct seed]
    for t in distinct:
        for key, row in read_summary(os.path.join(args.out, "runs", t["id"])).items():
            d = values.setdefault(key, {m: [] for m in METRICS})
            for m in METRICS:
                d[m].append(row[m])
    stats = {key: {m: mean_sd(v) for m, v in d.items()} for key, d in values.items()}
    sources = ";".join(k for k, _ in c["sources"]) or "none"
    csv_lines = ["detector,estimator,seeds,seeds_distinct,seed_drives," +
                 ",".join(f"{m}_mean,{m}_sd" for m in METRICS)]
    for (det, est), d in stats.items():
        cells = [f"{x:.5f}" for m in METRICS for x in d[m]]
        csv_lines.append(f"{det},{est},{args.seeds},{len(distinct)},{sources}," + ",".join(cells))
    md = [f"# Monte Carlo over {args.seeds} seeds: {os.path.basename(args.scene)}\n",
          f"{note[0].upper()}{note[1:]}." + (f" {dup[0].upper()}{dup[1:]}." if dup else "") +
          f" {len(distinct)} distinct of {args.seeds} seeds.\n",
          "Mean ± standard deviation over the distinct seeds of each sweep's mean (bootstrap "
          "intervals, percentiles and the integrity bounds with their effective sample sizes: "
          "merged/merged.md).\n",
          "| detector | estimator | " + " | ".join(METRICS) + " |",
          "|---|---|" + "---|" * len(METRICS)]
    for (det, est), d in stats.items():
        md.append(f"| {det} | {est} | " + " | ".join(f"{d[m][0]:.3f} ± {d[m][1]:.3f}"
                                                      for m in METRICS) + " |")
    campaign.write_atomic(os.path.join(args.out, "monte_carlo.csv"), "\n".join(csv_lines) + "\n")
    campaign.write_atomic(os.path.join(args.out, "monte_carlo.md"), "\n".join(md) + "\n")
    print("\n".join(md))


if __name__ == "__main__":
    run_main(TOOL, main)
