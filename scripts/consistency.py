#!/usr/bin/env python3
"""The consistency table of a campaign: per detector and estimator over all its sweeps.

    /usr/bin/python3 scripts/consistency.py CAMPAIGN_DIR [--estimator mvrp] [--by-condition]

CAMPAIGN_DIR is a merged campaign (scripts/campaign.py run/merge). Per detector: `ok` frames, HMI
with the one-sided 95 % Clopper-Pearson bound per `ok` frame and per independent trial (n_eff from
merged/merged.csv, summed over the conditions: docs/campaigns.md), the mean NEES of the `ok`
frames against its expected 6 with the 95 % band of a mean of n_eff independent chi2(6) values, the
residual test's alarms (summary.csv's alarms of tests) against the design rate, availability
(`ok` of all frames) and the median PL / true position error of the `ok` frames. With
--by-condition, one table per condition too. Markdown on stdout.
"""
import argparse
import csv
import os
import sys

import numpy as np
from scipy.stats import beta, chi2

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sweeplib import run_main  # noqa: E402

TOOL = "consistency.py"


def fail(message):
    print(f"{TOOL}: {message}", file=sys.stderr)
    sys.exit(2)


def cp_upper(k, n, conf=0.95):
    if n <= 0:
        return 1.0
    return 1.0 if k >= n else float(beta.ppf(conf, k + 1, n - k))


class Acc:
    def __init__(self):
        self.frames = self.ok = self.hmi = self.alarms = self.tests = 0
        self.nees, self.ratio = [], []
        self.n_eff = 0.0
        self.false_alarm = None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("dir")
    ap.add_argument("--estimator", default="mvrp", choices=["mvrp", "solvepnp"])
    ap.add_argument("--by-condition", action="store_true")
    args = ap.parse_args()
    tasks_csv = os.path.join(args.dir, "tasks.csv")
    merged_csv = os.path.join(args.dir, "merged", "merged.csv")
    if not os.path.isfile(tasks_csv) or not os.path.isfile(merged_csv):
        fail(f"{args.dir}: expected a merged campaign directory (tasks.csv, merged/merged.csv)")
    with open(tasks_csv, newline="") as f:
        tasks = list(csv.DictReader(f))
    total, by_cond = {}, {}
    for t in tasks:
        run = os.path.join(args.dir, "runs", t["id"])
        if not os.path.isfile(os.path.join(run, "summary.csv")):
            continue
        with open(os.path.join(run, "summary.csv"), newline="") as f:
            for r in csv.DictReader(f):
                if r["estimator"] != args.estimator:
                    continue
                for acc in (total.setdefault(r["detector"], Acc()),
                            by_cond.setdefault(t["condition"], {}).setdefault(r["detector"],
                                                                              Acc())):
                    acc.alarms += int(r["alarms"])
                    acc.tests += int(r["tests"])
                    acc.false_alarm = float(r["false_alarm"])
        with open(os.path.join(run, "frames.csv"), newline="") as f:
            for r in csv.DictReader(f):
                if r["estimator"] != args.estimator:
                    continue
                for acc in (total[r["detector"]], by_cond[t["condition"]][r["detector"]]):
                    acc.frames += 1
                    if r["status"] != "ok":
                        continue
                    acc.ok += 1
                    acc.hmi += r["hmi"] == "1"
                    if r["nees"]:
                        acc.nees.append(float(r["nees"]))
                    if r["pl_pos_m"] and float(r["pos_error_m"]) > 0:
                        acc.ratio.append(float(r["pl_pos_m"]) / float(r["pos_error_m"]))
    with open(merged_csv, newline="") as f:
        for r in csv.DictReader(f):
            if r["estimator"] == args.estimator and r.get("n_eff"):
                total[r["detector"]].n_eff += float(r["n_eff"])
                if r["condition"] in by_cond and r["detector"] in by_cond[r["condition"]]:
                    by_cond[r["condition"]][r["detector"]].n_eff += float(r["n_eff"])
    print(table(f"{os.path.basename(os.path.normpath(args.dir))}, every condition "
                f"({args.estimator})", total))
    if args.by_condition:
        for cond, accs in by_cond.items():
            print(table(f"{cond} ({args.estimator})", accs))


def table(title, accs):
    lines = [f"### {title}\n",
             "| detector | `ok` frames | HMI per `ok` frame (ub95) | HMI per independent trial "
             "(ub95) | mean NEES (95 % band) | NEES / 6 | alarms (rate; design) | availability | "
             "median PL/error |", "|---|---|---|---|---|---|---|---|---|"]
    for name, a in accs.items():
        n_eff = int(a.n_eff)
        k_eff = min(n_eff, int(np.ceil(a.hmi * n_eff / a.ok))) if a.ok else 0
        if a.nees:
            # The band of a mean of n_eff independent chi2(6) values: consecutive frames are
            # correlated, so the frames themselves would give a band far too narrow.
            m = float(np.mean(a.nees))
            n = max(1, min(len(a.nees), n_eff))
            lo, hi = chi2.ppf(0.025, 6 * n) / n, chi2.ppf(0.975, 6 * n) / n
            nees = f"{m:.2f} ({lo:.2f}–{hi:.2f})"
            ratio = f"{m / 6:.2f}"
        else:
            nees, ratio = "–", "–"
        rate = a.alarms / a.tests if a.tests else 0
        design = f"{a.false_alarm:g}" if a.false_alarm is not None else "–"
        med = f"{np.median(a.ratio):.1f}" if a.ratio else "–"
        lines.append(f"| {name} | {a.ok} | {a.hmi}/{a.ok} ({cp_upper(a.hmi, a.ok):.2g}) | "
                     f"{k_eff}/{n_eff} ({cp_upper(k_eff, n_eff):.2g}) | {nees} | {ratio} | "
                     f"{a.alarms}/{a.tests} ({rate:.4f}; {design}) | "
                     f"{a.ok / max(1, a.frames):.3f} | {med} |")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    run_main(TOOL, main)
