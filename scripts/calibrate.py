#!/usr/bin/env python3
"""Fits each detector's error model (vision/point_uncertainty.h) from labelled points.

    /usr/bin/python3 scripts/calibrate.py DIR [DIR ...] --out models.yaml [--detectors a,b]
        [--check]

DIR is a sweep directory with points.csv (`mvrp sweep --points-csv`) or a campaign directory
(scripts/campaign.py with `points: true`: every runs/*/points.csv), e.g. the calibration campaign
scenes/campaigns/calibration.yaml. Only points within T1 of a visible beacon's truth projection
that the estimator paired with that beacon are used (a point paired with another beacon is a
wrong match, not an error of the detector's). Per detector, by maximum likelihood of the errors
(e_u, e_v) under a zero-mean Gaussian:
  base model (points the +fit stage did not refine, and every point of a base detector)
      sigma² = floor² + (size_gain r)² + (noise_gain sigma_n max(r, 1) / max(contrast, 1))²
  fit model (refined points)   C = ((1 - x) + fit_scale² x) C_fit + fit_floor² I (x: fit_excess)
  (either at least 2 px per axis where the contrast is under 3 times the frame's noise; a base
  detector's points at least its sigma_px, read from `mvrp scene` with --mvrp, as the binary does)
then, where more than --tail-share (0.002) of the whitened errors lie beyond chi2_2(0.999) = 13.8
(errors are heavier-tailed than a Gaussian: merged or clipped lights, a fit caught by an edge),
every term is scaled up by the factor c that brings that share down to it (the residual test and
the protection levels are tail statistics; the mean square then falls below 1).
Writes OUT (the `error_models:` file a scene can name: NAME: {model_floor_px: ..., ...}) and prints
per detector the points used and the whitened errors' mean square per axis before (the models the
binary had) and after (expected 1) and their share beyond chi2_2(0.999) = 13.8 (expected 0.001).
--check fits nothing: it prints the statistics of the covariances in the files (validation).
"""
import argparse
import csv
import glob
import math
import os
import sys

import numpy as np
from scipy.optimize import minimize

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sweeplib import run_main  # noqa: E402

TOOL = "calibrate.py"
HEADER = ["frame", "detector", "point", "u", "v", "cov_uu", "cov_uv", "cov_vv", "fit_uu", "fit_uv",
          "fit_vv", "fit_excess", "radius_px", "contrast_dn", "noise_dn", "beacon", "err_u",
          "err_v", "paired"]
CHI2_2_999 = 13.815510557964274  # chi2inv_2(0.999)
BASE_KEYS = ["model_floor_px", "model_size_gain", "model_noise_gain"]
FIT_KEYS = ["model_fit_scale", "model_fit_floor_px"]


def fail(message):
    print(f"{TOOL}: {message}", file=sys.stderr)
    sys.exit(2)


def point_files(dirs):
    files = []
    for d in dirs:
        if os.path.isfile(os.path.join(d, "points.csv")):
            files.append(os.path.join(d, "points.csv"))
        elif os.path.isfile(os.path.join(d, "tasks.csv")):
            found = sorted(glob.glob(os.path.join(d, "runs", "*", "points.csv")))
            if not found:
                fail(f"{d}: a campaign without points.csv in its runs (set points: true)")
            files += found
        else:
            fail(f"{d}: expected a sweep directory with points.csv or a campaign directory")
    return files


def read_points(files, detectors, floors):
    """{detector: dict of numpy arrays} of the usable points."""
    cols = {k: [] for k in ("e_u", "e_v", "cov_uu", "cov_uv", "cov_vv", "fit_uu", "fit_uv",
                            "fit_vv", "fit_excess", "radius", "contrast", "noise")}
    by = {}
    for path in files:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            need = set(HEADER)
            if not reader.fieldnames or not need <= set(reader.fieldnames):
                fail(f"{path}: expected a points.csv header (mvrp sweep --points-csv)")
            for line, r in enumerate(reader, start=2):
                if None in r.values() or None in r:
                    fail(f"{path}:{line}: expected {len(reader.fieldnames)} columns as the header")
                if r["beacon"] == "-1" or r["paired"] != r["beacon"] or r["cov_uu"] in ("0", ""):
                    continue
                if detectors and r["detector"] not in detectors:
                    continue
                d = by.setdefault(r["detector"], {k: [] for k in cols})
                try:
                    d["e_u"].append(float(r["err_u"]))
                    d["e_v"].append(float(r["err_v"]))
                    for k in ("cov_uu", "cov_uv", "cov_vv", "fit_uu", "fit_uv", "fit_vv",
                              "fit_excess"):
                        d[k].append(float(r[k]))
                    d["radius"].append(float(r["radius_px"]))
                    d["contrast"].append(float(r["contrast_dn"]))
                    d["noise"].append(float(r["noise_dn"]))
                except ValueError:
                    fail(f"{path}:{line}: expected numbers in the point's columns")
    out = {k: {c: np.array(v) for c, v in d.items()} for k, d in sorted(by.items())}
    for name, d in out.items():  # the binary's floor on a base detector's points
        d["sigma_floor"] = np.full(len(d["e_u"]), floors.get(name, 0.0))
    return out


def sigma_floors(mvrp):
    """A base detector's points keep at least its DefaultSigmaPx (vision/point_uncertainty.h): the
    nominal sigma_px `mvrp scene` resolves for every detector; 0 for the +fit stages."""
    import json
    import subprocess
    scene = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "scenes",
                         "paper.yaml")
    try:
        r = subprocess.run([mvrp, "scene", scene], capture_output=True, text=True)
        detectors = json.loads(r.stdout)["detectors"]
    except (OSError, ValueError, KeyError) as e:
        fail(f"--mvrp {mvrp}: cannot read the detectors' sigma_px ({e})")
    return {n: (0.0 if n.endswith("+fit") else float(v["sigma_px"])) for n, v in detectors.items()}


def base_var(p, d):
    floor, gain, ngain = p
    r = d["radius"]
    noise = ngain * d["noise"] * np.maximum(r, 1.0) / np.maximum(d["contrast"], 1.0)
    return np.maximum(np.maximum(floor ** 2 + (gain * r) ** 2 + noise ** 2, weak2(d)),
                      d["sigma_floor"] ** 2)


WEAK_SNR, WEAK_SIGMA = 3.0, 2.0  # vision/point_uncertainty.cc


def weak2(d):
    return np.where(d["contrast"] < WEAK_SNR * d["noise"], WEAK_SIGMA ** 2, 0.0)


def fit_cov(p, d):
    scale, floor = p
    s = (1 - d["fit_excess"]) + scale ** 2 * d["fit_excess"]
    w2 = weak2(d)
    return (np.maximum(s * d["fit_uu"] + floor ** 2, w2), s * d["fit_uv"],
            np.maximum(s * d["fit_vv"] + floor ** 2, w2))


def whitened(uu, uv, vv, e_u, e_v):
    """e^T C^-1 e per point (2 dof)."""
    det = uu * vv - uv * uv
    return (vv * e_u ** 2 - 2 * uv * e_u * e_v + uu * e_v ** 2) / det


def nll_base(q, d):
    var = base_var(np.exp(q), d) + 1e-12
    return np.sum(2 * np.log(var) + (d["e_u"] ** 2 + d["e_v"] ** 2) / var)


def nll_fit(q, d):
    uu, uv, vv = fit_cov(np.exp(q), d)
    det = uu * vv - uv * uv + 1e-24
    return np.sum(np.log(det) + whitened(uu, uv, vv, d["e_u"], d["e_v"]))


def subset(d, mask):
    return {k: v[mask] for k, v in d.items()}


def stats(t2):
    if len(t2) == 0:
        return "-"
    return f"{np.mean(t2) / 2:.2f} ({np.mean(t2 > CHI2_2_999):.4f})"


def calibrate(name, d):
    """The model's keys for one detector and the statistics line."""
    refined = d["fit_uu"] > 0
    model = {}
    base = subset(d, ~refined)
    if len(base["e_u"]) >= 20:
        q = minimize(nll_base, np.log([0.3, 0.2, 0.5]), args=(base,), method="Nelder-Mead",
                     options={"xatol": 1e-4, "fatol": 1e-6, "maxiter": 4000}).x
        for k, v in zip(BASE_KEYS, np.exp(q)):
            model[k] = float(f"{v:.4g}")
    fit = subset(d, refined)
    if len(fit["e_u"]) >= 20:
        q = minimize(nll_fit, np.log([1.0, 0.01]), args=(fit,), method="Nelder-Mead",
                     options={"xatol": 1e-4, "fatol": 1e-6, "maxiter": 4000}).x
        for k, v in zip(FIT_KEYS, np.exp(q)):
            model[k] = float(f"{v:.4g}")
    return model


def inflate(model, d, tail):
    """Scales every parameter of the model by the smallest c >= 1 (bisection) that leaves at most
    `tail` of the whitened squared errors beyond 13.8; returns c."""
    def share(c):
        return float(np.mean(after({k: v * c for k, v in model.items()}, d) > CHI2_2_999))
    lo, hi = 1.0, 1.0
    if share(1.0) > tail:
        while share(hi) > tail and hi < 64:
            lo, hi = hi, hi * 2
        for _ in range(30):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if share(mid) > tail else (lo, mid)
    for k in model:
        model[k] = float(f"{model[k] * hi:.4g}")
    return hi


def after(model, d):
    """Whitened squared errors under the fitted model (the binary's defaults where not fitted)."""
    refined = d["fit_uu"] > 0
    t2 = np.empty(len(d["e_u"]))
    if (~refined).any():
        b = subset(d, ~refined)
        if all(k in model for k in BASE_KEYS):
            var = base_var([model[k] for k in BASE_KEYS], b)
            t2[~refined] = (b["e_u"] ** 2 + b["e_v"] ** 2) / var
        else:
            t2[~refined] = whitened(b["cov_uu"], b["cov_uv"], b["cov_vv"], b["e_u"], b["e_v"])
    if refined.any():
        f = subset(d, refined)
        if all(k in model for k in FIT_KEYS):
            t2[refined] = whitened(*fit_cov([model[k] for k in FIT_KEYS], f), f["e_u"], f["e_v"])
        else:
            t2[refined] = whitened(f["cov_uu"], f["cov_uv"], f["cov_vv"], f["e_u"], f["e_v"])
    return t2


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("dirs", nargs="+")
    ap.add_argument("--out", help="the error_models file to write")
    ap.add_argument("--detectors", default="", help="comma-separated (default: every one found)")
    ap.add_argument("--check", action="store_true", help="statistics of the files' covariances")
    ap.add_argument("--mvrp", default=os.path.join(os.path.dirname(os.path.dirname(
        os.path.abspath(__file__))), "build", "app", "mvrp"),
        help="the binary whose detectors' sigma_px floors the base models (default build/app/mvrp)")
    ap.add_argument("--tail-share", type=float, default=0.002,
                    help="at most this share of whitened errors beyond chi2_2(0.999) (0: no "
                         "inflation)")
    args = ap.parse_args()
    if not args.check and not args.out:
        fail("--out FILE is required (or --check)")
    detectors = {x for x in args.detectors.split(",") if x}
    data = read_points(point_files(args.dirs), detectors, sigma_floors(args.mvrp))
    if not data:
        fail("no paired points with truth in the files")
    if not 0 <= args.tail_share < 1:
        fail("--tail-share: expected a share in [0, 1)")
    print("| detector | points | refined | mean square before (beyond 13.8) | after | c |")
    print("|---|---|---|---|---|---|")
    models = {}
    for name, d in data.items():
        before = whitened(d["cov_uu"], d["cov_uv"], d["cov_vv"], d["e_u"], d["e_v"])
        model = {} if args.check else calibrate(name, d)
        c = inflate(model, d, args.tail_share) if model and args.tail_share > 0 else 1.0
        if model:
            models[name] = model
        line = f"| {name} | {len(d['e_u'])} | {int(np.sum(d['fit_uu'] > 0))} | {stats(before)} |"
        print(line + (f" {stats(after(model, d))} | {c:.2f} |" if not args.check else " | |"))
    if args.check:
        return
    text = ["# Error models (vision/point_uncertainty.h) fitted by scripts/calibrate.py from:"]
    text += [f"#   {d}" for d in args.dirs]
    for name, model in models.items():
        text.append(f"{name}: {{" + ", ".join(f"{k}: {v}" for k, v in model.items()) + "}")
    tmp = args.out + f".tmp-{os.getpid()}"
    with open(tmp, "w") as f:
        f.write("\n".join(text) + "\n")
    os.replace(tmp, args.out)
    print(f"{TOOL}: wrote {args.out} ({len(models)} detectors)", file=sys.stderr)


if __name__ == "__main__":
    run_main(TOOL, main)
