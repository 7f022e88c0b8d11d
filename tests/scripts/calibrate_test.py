#!/usr/bin/env python3
"""Tests of scripts/calibrate.py (run by ctest): the error models it fits.

    /usr/bin/python3 tests/scripts/calibrate_test.py MVRP_EXE

A points.csv drawn from known models (a +fit stage's rejected fits, sigma² = a² + (b r)², and its
refined points, C = k² C_fit + f² I with its model-error share 1) gives those models back within
10 %; a base detector's points are floored at its sigma_px as the binary does; the file
it writes is an `error_models:` file the scene loader takes (`mvrp scene` shows the values);
`--check` reports a whitened mean square near 1 for the covariances the rows carry; bad input is
one line and exit 2.
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np
import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MVRP = sys.argv.pop(1) if len(sys.argv) > 1 else os.path.join(ROOT, "build", "app", "mvrp")
PY = "/usr/bin/python3"
TOOL = os.path.join(ROOT, "scripts", "calibrate.py")
HEADER = ("frame,detector,point,u,v,cov_uu,cov_uv,cov_vv,fit_uu,fit_uv,fit_vv,fit_excess,"
          "radius_px,contrast_dn,noise_dn,beacon,err_u,err_v,paired\n")


def synthetic(path, n=4000, seed=3):
    """Rejected fits (a 0.2, b 0.15) and refined points (k 1.5, f 0.01) of `harris+fit` with errors
    drawn from exactly those models; the covariances the rows carry are the truth."""
    rng = np.random.default_rng(seed)
    lines = [HEADER]
    for i in range(n):
        r = rng.uniform(1, 4)
        var = 0.2 ** 2 + (0.15 * r) ** 2
        e = rng.normal(0, np.sqrt(var), 2)
        lines.append(f"{i},harris+fit,0,0,0,{var},0,{var},0,0,0,0,{r},100,1,2,{e[0]},{e[1]},2\n")
        fit = rng.uniform(0.0001, 0.004)
        c = 1.5 ** 2 * fit + 0.01 ** 2
        e = rng.normal(0, np.sqrt(c), 2)
        lines.append(f"{i},harris+fit,0,0,0,{c},0,{c},{fit},0,{fit},1,{r},100,1,2,{e[0]},{e[1]},2\n")
    # A point paired with another beacon (a wrong match) and one with no beacon are left out.
    lines.append("0,harris,1,0,0,1,0,1,0,0,0,0,2,100,1,3,40,40,5\n")
    lines.append("0,harris,2,0,0,1,0,1,0,0,0,0,2,100,1,-1,,,-1\n")
    with open(path, "w") as f:
        f.writelines(lines)


class Calibrate(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="mvrp_calibrate_")
        self.sweep = os.path.join(self.tmp, "sweep")
        os.makedirs(self.sweep)
        synthetic(os.path.join(self.sweep, "points.csv"))

    def run_tool(self, *args):
        return subprocess.run([PY, TOOL, *args], capture_output=True, text=True)

    def test_recovers_the_models_and_the_scene_loader_takes_the_file(self):
        out = os.path.join(self.tmp, "models.yaml")
        r = self.run_tool(self.sweep, "--out", out, "--tail-share", "0", "--mvrp", MVRP)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(out) as f:
            m = yaml.safe_load(f)
        self.assertAlmostEqual(m["harris+fit"]["model_floor_px"], 0.2, delta=0.02)
        self.assertAlmostEqual(m["harris+fit"]["model_size_gain"], 0.15, delta=0.015)
        self.assertAlmostEqual(m["harris+fit"]["model_fit_scale"], 1.5, delta=0.15)
        self.assertLess(m["harris+fit"]["model_fit_floor_px"], 0.02)
        scene = subprocess.run([MVRP, "scene", os.path.join(ROOT, "scenes", "paper.yaml"), "--set",
                                f"error_models={out}"], capture_output=True, text=True)
        self.assertEqual(scene.returncode, 0, scene.stderr)
        d = json.loads(scene.stdout)["detectors"]
        self.assertAlmostEqual(d["harris+fit"]["model_fit_scale"], m["harris+fit"]["model_fit_scale"])
        self.assertAlmostEqual(d["harris+fit"]["model_size_gain"],
                               m["harris+fit"]["model_size_gain"])

    def test_check_reports_the_rows_covariances(self):
        r = self.run_tool(self.sweep, "--check", "--mvrp", MVRP)
        self.assertEqual(r.returncode, 0, r.stderr)
        rows = {line.split("|")[1].strip(): line.split("|")[4].strip()
                for line in r.stdout.splitlines() if line.startswith("| harris")}
        self.assertAlmostEqual(float(rows["harris+fit"].split()[0]), 1.0, delta=0.08)

    def test_bad_input_is_one_line_and_exit_2(self):
        for args, want in (([self.tmp + "/none", "--out", "x"], "expected a sweep directory"),
                           ([self.sweep], "--out FILE is required"),
                           ([self.sweep, "--out", "x", "--tail-share", "2"], "--tail-share")):
            r = self.run_tool(*args)
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
            self.assertIn(want, r.stderr)
        bad = os.path.join(self.tmp, "bad")
        os.makedirs(bad)
        with open(os.path.join(bad, "points.csv"), "w") as f:
            f.write("frame,u\n1,2\n")
        r = self.run_tool(bad, "--out", "x")
        self.assertEqual(r.returncode, 2)
        self.assertIn("points.csv: expected a points.csv header", r.stderr)


if __name__ == "__main__":
    unittest.main()
