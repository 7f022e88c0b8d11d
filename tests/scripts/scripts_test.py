#!/usr/bin/env python3
"""Tests of the Python tools: the Monte Carlo driver and the error plots (run by ctest).

    /usr/bin/python3 tests/scripts/scripts_test.py MVRP_EXE
"""
import csv
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MVRP = sys.argv.pop(1) if len(sys.argv) > 1 else os.path.join(ROOT, "build", "app", "mvrp")
PY = "/usr/bin/python3"


class Tools(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="mvrp_scripts_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def test_monte_carlo_aggregates_over_seeds(self):
        out = os.path.join(self.tmp, "mc")
        r = subprocess.run([PY, os.path.join(ROOT, "scripts", "monte_carlo.py"), "--seeds", "2",
                            "--frames", "0:2", "--detectors", "fast,oracle", "--out", out,
                            "--mvrp", MVRP], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(out, "monte_carlo.csv"), newline="") as f:
            rows = {(x["detector"], x["estimator"]): x for x in csv.DictReader(f)}
        self.assertEqual(set(rows), {("fast", "mvrp"), ("fast", "solvepnp"), ("oracle", "mvrp"),
                                     ("oracle", "solvepnp")})
        self.assertEqual(rows[("oracle", "mvrp")]["seeds"], "2")
        self.assertLess(float(rows[("oracle", "mvrp")]["e_y_mean"]), 1e-5)
        # The seeds drive sensor noise: the detector's error differs between them.
        self.assertGreater(float(rows[("fast", "mvrp")]["e_y_sd"]), 0.0)
        self.assertTrue(os.path.isdir(os.path.join(out, "runs", "00001")))
        self.assertFalse(os.path.exists(out + ".partial"))
        # An existing result is replaced only with --force.
        again = [PY, os.path.join(ROOT, "scripts", "monte_carlo.py"), "--seeds", "2", "--frames",
                 "0:1", "--detectors", "oracle", "--out", out, "--mvrp", MVRP]
        r = subprocess.run(again, capture_output=True, text=True)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("--force", r.stderr)
        self.assertEqual(subprocess.run(again + ["--force"], capture_output=True).returncode, 0)

    def test_monte_carlo_refuses_one_seed(self):
        r = subprocess.run([PY, os.path.join(ROOT, "scripts", "monte_carlo.py"), "--seeds", "1",
                            "--mvrp", MVRP], capture_output=True, text=True)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("--seeds", r.stderr)

    def test_param_sweep_runs_every_combination(self):
        out = os.path.join(self.tmp, "ps")
        r = subprocess.run([PY, os.path.join(ROOT, "scripts", "param_sweep.py"), "--vary",
                            "estimator.t1_px=3,8", "--vary", "render.sensor.noise_sigma=0,6",
                            "--frames", "0:2", "--detectors", "fast,oracle", "--out", out,
                            "--mvrp", MVRP], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(out, "param_sweep.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), 2 * 2 * 2 * 2)  # combinations x detectors x estimators
        combos = {(x["estimator.t1_px"], x["render.sensor.noise_sigma"]) for x in rows}
        self.assertEqual(combos, {("3", "0"), ("3", "6"), ("8", "0"), ("8", "6")})
        for x in rows:
            if x["detector"] == "oracle":
                self.assertLess(float(x["e_y"]), 1e-5)
        # Each run really used its settings: scene.json of run 1 (t1 = 3, noise 6).
        with open(os.path.join(out, "runs", "00001", "scene.json")) as f:
            text = f.read()
        self.assertIn('"t1_px": 3', text)
        self.assertIn('"noise_sigma": 6', text)
        bad = subprocess.run([PY, os.path.join(ROOT, "scripts", "param_sweep.py"), "--vary",
                              "estimator.t1_px", "--out", os.path.join(self.tmp, "x"), "--mvrp", MVRP],
                             capture_output=True, text=True)
        self.assertNotEqual(bad.returncode, 0)
        self.assertIn("expected KEY=V1,V2", bad.stderr)
        typo = subprocess.run([PY, os.path.join(ROOT, "scripts", "param_sweep.py"), "--vary",
                               "estimator.t1_pix=3", "--frames", "0", "--out",
                               os.path.join(self.tmp, "y"), "--mvrp", MVRP], capture_output=True, text=True)
        self.assertNotEqual(typo.returncode, 0)
        self.assertIn("--set: estimator.t1_pix: unknown key", typo.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "y")))
        self.assertEqual([e for e in os.listdir(self.tmp) if e.endswith(".partial")], [],
                         "a failed run leaves no staging directory")

    def test_drivers_never_touch_what_they_did_not_write(self):
        mine = os.path.join(self.tmp, "mine")
        os.makedirs(mine)
        with open(os.path.join(mine, "thesis.tex"), "w") as f:
            f.write("precious")
        for name in ("mine.old", "mine.partial"):
            os.makedirs(os.path.join(self.tmp, name))
        a_file = os.path.join(self.tmp, "res.txt")
        with open(a_file, "w") as f:
            f.write("data")
        base = [PY, os.path.join(ROOT, "scripts", "monte_carlo.py"), "--seeds", "2", "--frames", "0",
                "--detectors", "oracle", "--mvrp", MVRP]
        r = subprocess.run(base + ["--out", mine, "--force"], capture_output=True, text=True)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("is not an mvrp result", r.stderr)
        r = subprocess.run(base + ["--out", a_file, "--force"], capture_output=True, text=True)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("exists and is not a directory", r.stderr)
        with open(os.path.join(mine, "thesis.tex")) as f:
            self.assertEqual(f.read(), "precious")
        with open(a_file) as f:
            self.assertEqual(f.read(), "data")
        self.assertTrue(os.path.isdir(os.path.join(self.tmp, "mine.old")))
        self.assertTrue(os.path.isdir(os.path.join(self.tmp, "mine.partial")))
        # A new result beside them leaves them alone too.
        r = subprocess.run(base + ["--out", os.path.join(self.tmp, "new")], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(sorted(os.listdir(self.tmp)),
                         ["mine", "mine.old", "mine.partial", "new", "res.txt"])

    def test_param_sweep_varies_yaml_lists_and_checks_every_value_first(self):
        out = os.path.join(self.tmp, "lists")
        r = subprocess.run([PY, os.path.join(ROOT, "scripts", "param_sweep.py"), "--vary",
                            "prior.sigma=[0,0,0,0,0,0],[1,1,1,1,1,1]", "--frames", "0",
                            "--detectors", "oracle", "--out", out, "--mvrp", MVRP],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(out, "param_sweep.csv"), newline="") as f:
            values = sorted({x["prior.sigma"] for x in csv.DictReader(f)})
        self.assertEqual(values, ["[0,0,0,0,0,0]", "[1,1,1,1,1,1]"])
        bad = subprocess.run([PY, os.path.join(ROOT, "scripts", "param_sweep.py"), "--vary",
                              "estimator.t1_px=3,abc", "--out", os.path.join(self.tmp, "bad"),
                              "--mvrp", MVRP], capture_output=True, text=True)
        self.assertNotEqual(bad.returncode, 0)
        self.assertIn("estimator.t1_px: expected a number, got 'abc'", bad.stderr)
        self.assertNotIn("param_sweep: run 1", bad.stderr, "no sweep ran before the check")

    def test_plots_are_redrawn_from_a_sweep_directory(self):
        out = os.path.join(self.tmp, "sweep")
        r = subprocess.run([MVRP, "sweep", "--quiet", "--no-plots", "--frames", "0:3",
                            "--detectors", "harris,oracle", "--out", out], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertFalse(os.path.exists(os.path.join(out, "errors.png")))
        r = subprocess.run([PY, os.path.join(ROOT, "scripts", "plot_errors.py"), out],
                           capture_output=True, text=True, env=dict(os.environ, MPLBACKEND="Agg"))
        self.assertEqual(r.returncode, 0, r.stderr)
        for c in ["x", "y", "z", "psi", "theta", "phi"]:
            p = os.path.join(out, f"errors_{c}.png")
            with open(p, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n", p)
        self.assertGreater(os.path.getsize(os.path.join(out, "errors.png")), 10000)
        for name in ["stanford_harris.png", "stanford_oracle.png", "stanford.png"]:
            p = os.path.join(out, name)
            with open(p, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n", p)

    def test_plots_of_a_missing_directory_fail_with_one_line(self):
        r = subprocess.run([PY, os.path.join(ROOT, "scripts", "plot_errors.py"),
                            os.path.join(self.tmp, "none")], capture_output=True, text=True)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("frames.csv: no such file", r.stderr)
        self.assertEqual(len(r.stderr.strip().splitlines()), 1)


if __name__ == "__main__":
    unittest.main()
