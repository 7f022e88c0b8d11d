#!/usr/bin/env python3
"""Settings sweep: the same scene under every combination of scene values, compared.

    /usr/bin/python3 scripts/param_sweep.py --vary estimator.t1_px=3,5,8 [--vary KEY=V1,V2 ...]
        [--scene scenes/paper.yaml] [--detectors harris,susan,fast] [--frames RANGE] [--seed N]
        [--out results/param_sweep] [--force] [--mvrp build/app/mvrp]

Each --vary names a scene key (as `mvrp sweep --set` takes it: estimator.t1_px,
detectors.fast.threshold, render.sensor.noise_sigma, ...) and its values, comma-separated; every
combination of the values runs one `mvrp sweep --set KEY=VALUE ...`: a preset of
scripts/campaign.py (OUT is a campaign directory: OUT/runs/NNNNN, OUT/merged/; running it again
resumes it). The table
OUT/param_sweep.{csv,md} has one row per combination, detector and estimator with the settings,
mean t_FE, N_miss, |e| of the six components and the share of `ok` frames, so "which detector and
estimator settings give the most accurate pose" is one sort away.
"""
import argparse
import csv
import io
import itertools
import json
import os
import subprocess

import campaign
from sweeplib import METRICS, add_common_args, check_mvrp, fail, read_summary, run_main, \
    split_values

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
    import yaml
    check_mvrp(TOOL, args.mvrp)
    seed = args.seed or str(json.loads(subprocess.run(
        [args.mvrp, "scene", args.scene], capture_output=True, text=True).stdout or "{}").get("seed", 1))
    if not seed.isdigit():
        fail(TOOL, f"--seed {seed}: expected a non-negative integer")
    combos = list(itertools.product(*choices))
    grid = {}
    for k, values in zip(keys, choices):
        try:
            grid[k] = [yaml.safe_load(v) for v in values]
        except yaml.YAMLError:
            fail(TOOL, f"--vary {k}: a value is not YAML")
    spec = {"name": "param_sweep", "scenes": [os.path.abspath(args.scene)], "seeds": [int(seed)],
            "grid": grid, "set": {}, "detectors": args.detectors, "frames": args.frames}
    tasks = campaign.run_preset(TOOL, spec, args.out, args.mvrp, args.force, args.jobs)
    rows = []
    for t, combo in zip(tasks, combos):  # one scene and one seed: task i is combination i
        for (det, est), m in read_summary(os.path.join(args.out, "runs", t["id"])).items():
            rows.append((t["id"], combo, det, est, m))
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["run"] + keys + ["detector", "estimator"] + METRICS)
    for run, combo, det, est, m in rows:
        w.writerow([run, *combo, det, est] + [f"{m[k]:.5f}" for k in METRICS])
    md = [f"# Settings sweep of {os.path.basename(args.scene)} (estimator mvrp)\n",
          "| " + " | ".join(keys) + " | detector | " + " | ".join(METRICS) + " |",
          "|" + "---|" * (len(keys) + 1 + len(METRICS))]
    for run, combo, det, est, m in rows:
        if est == "mvrp":
            md.append("| " + " | ".join(combo) + f" | {det} | " +
                      " | ".join(f"{m[k]:.3f}" for k in METRICS) + " |")
    campaign.write_atomic(os.path.join(args.out, "param_sweep.csv"), buf.getvalue())
    campaign.write_atomic(os.path.join(args.out, "param_sweep.md"), "\n".join(md) + "\n")
    print("\n".join(md))


if __name__ == "__main__":
    run_main(TOOL, main)
