#!/usr/bin/env python3
"""Campaign statistics that count what they measured (issue 23, scripts/campaign.py): the effective
sample size of an AR(1) series within 10 % of n (1 - rho) / (1 + rho); the per-frame, per-trial and
per-sweep bounds agree when the frames are independent; a deterministic scene's campaign reports
its identical sweeps and counts one; `campaign.py plan --target-risk` gives the zero-event budget.

    /usr/bin/python3 tests/scripts/campaign_stats_test.py MVRP_EXE
"""
import csv
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
MVRP = os.path.abspath(sys.argv.pop(1)) if len(sys.argv) > 1 else os.path.join(ROOT, "build", "app", "mvrp")
PY = "/usr/bin/python3"
CAMPAIGN = os.path.join(ROOT, "scripts", "campaign.py")
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import campaign  # noqa: E402


def ar1(rho, n, rng):
    from scipy.signal import lfilter
    e = rng.normal(size=n)
    e[0] /= math.sqrt(1 - rho * rho)  # start in the stationary distribution
    return lfilter([1.0], [1.0, -rho], e)


class Statistics(unittest.TestCase):
    def test_ar1_effective_sample_size_within_10_percent(self):
        rng = np.random.default_rng(23)
        n = 100000
        for rho in (0.3, 0.5, 0.8, 0.9):
            x = ar1(rho, n, rng)
            n_eff = n / campaign.integrated_time(x)
            expected = n * (1 - rho) / (1 + rho)
            self.assertLess(abs(n_eff / expected - 1), 0.10, (rho, n_eff, expected))

    def test_independent_frames_bounds_agree(self):
        rng = np.random.default_rng(7)
        for n in (500, 5000):
            x = rng.normal(size=n)
            n_eff = n / campaign.integrated_time(x)
            self.assertGreater(n_eff, 0.9 * n)
            self.assertLessEqual(n_eff, n)
            for k in (0, 3):
                per_frame = campaign.clopper_pearson_upper(k, n)
                kk, nn, per_trial = campaign.neff_bound(k, n, n_eff)
                self.assertLess(abs(per_trial / per_frame - 1), 0.10, (n, k, per_trial, per_frame))
            # Exactly independent (tau 1): the same count, the same bound.
            self.assertEqual(campaign.neff_bound(2, n, float(n)), (2, n, campaign.clopper_pearson_upper(2, n)))

    def test_constant_and_short_series(self):
        self.assertEqual(campaign.integrated_time([1.0] * 50), 50.0)  # one trial
        self.assertEqual(campaign.integrated_time([0.3]), 1.0)
        self.assertEqual(campaign.neff_bound(0, 71, 0.6)[:2], (0, 0))
        self.assertEqual(campaign.neff_bound(0, 71, 0.6)[2], 1.0)

    def test_trials_needed_is_the_zero_event_clopper_pearson_count(self):
        for risk in (1e-2, 1e-3, 1e-4, 1e-5):
            n = campaign.trials_needed(risk)
            self.assertLessEqual((1 - risk) ** n, 0.05)
            self.assertGreater((1 - risk) ** (n - 1), 0.05)
            self.assertLessEqual(campaign.clopper_pearson_upper(0, n), risk * (1 + 1e-9))
            self.assertGreater(campaign.clopper_pearson_upper(0, n - 1), risk)
        self.assertEqual(campaign.trials_needed(1e-4), 29956)

    def test_same_cells_to_the_last_printed_digit(self):
        self.assertTrue(campaign.same_cells("60.262734", "60.262735"))
        self.assertTrue(campaign.same_cells("1.5e-07", "1.6e-07"))
        self.assertFalse(campaign.same_cells("60.262734", "60.262737"))
        self.assertFalse(campaign.same_cells("0", "1"))
        self.assertFalse(campaign.same_cells("7", "8"))
        self.assertFalse(campaign.same_cells("ok", "lost"))
        self.assertTrue(campaign.is_timing("t_fe_ms") and campaign.is_timing("t_new_ms"))
        self.assertFalse(campaign.is_timing("frame") or campaign.is_timing("pos_error_m"))

    def test_seed_sources(self):
        noisy = {"render": {"sensor": {"noise_sigma": 4}}, "prior": {"source": "truth_noise",
                                                                     "sigma": [0.5] * 6}}
        self.assertEqual([k for k, _ in campaign.seed_sources(noisy)],
                         ["render.sensor.noise_sigma", "prior"])
        paper = {"render": {"sensor": {"noise_sigma": 0}}, "prior": {"source": "truth_noise",
                                                                     "sigma": [0.5] * 6}}
        self.assertEqual([k for k, _ in campaign.seed_sources(paper)], ["prior"])
        cold = {"render": {"sensor": {"noise_sigma": 0}}, "prior": {"source": "none"}}
        self.assertEqual(campaign.seed_sources(cold), [])


class Campaigns(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="mvrp_campaign_stats_")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def run_campaign(self, name, text):
        spec = os.path.join(self.tmp, name + ".yaml")
        with open(spec, "w") as f:
            f.write(text)
        d = os.path.join(self.tmp, name)
        r = subprocess.run([PY, CAMPAIGN, "run", spec, "--dir", d, "--jobs", "1", "--mvrp", MVRP],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(d, "merged", "merged.csv"), newline="") as f:
            rows = {(x["condition"], x["detector"], x["estimator"]): x for x in csv.DictReader(f)}
        with open(os.path.join(d, "merged", "merged.md")) as f:
            md = f.read()
        return d, r.stderr, rows, md

    def test_deterministic_scene_reports_its_duplicates(self):
        # The paper scene has no sensor noise: the seed moves only frame 0's prior, the chains
        # converge to the same frames, and the merge says so and counts one sweep; the cold start
        # (no prior) has nothing the seed drives at all.
        d, err, rows, md = self.run_campaign("paper3", f"""
scenes: [{ROOT}/scenes/paper.yaml, {ROOT}/scenes/cold_start.yaml]
seeds: [1, 2, 3]
detectors: harris+fit
frames: "0:70:10"
""")
        self.assertIn("paper: the seed drives only the GPS/INS prior", err)
        self.assertIn("cold_start: the seed drives nothing", err)
        self.assertIn("paper: all 3 sweeps give the same frames.csv", err)
        self.assertIn("All 3 sweeps give the same frames.csv", md)
        self.assertIn("6 sweeps, 2 distinct", md)
        for cond, drives in (("paper", "prior"), ("cold_start", "none")):
            for est in ("mvrp", "solvepnp"):
                r = rows[(cond, "harris+fit", est)]
                self.assertEqual((r["sweeps"], r["sweeps_run"], r["seed_drives"]), ("1", "3", drives))
                self.assertEqual(r["ok"], "8")  # one sweep's frames, not three
                self.assertEqual(r["sweeps_with_ok"], "1")
                self.assertLessEqual(float(r["n_eff"]), 8)
        self.assertIn("| harris+fit | mvrp | 1 of 3 |", md)
        # Every bound has its sample size beside it: k/n (bound).
        for line in md.splitlines():
            if line.startswith("| harris+fit |") and "`ok`" not in line and line.count("/") >= 6:
                self.assertRegex(line, r"\| 0/8 \(0\.\d+\) \| 0/\d+ \((0\.\d+|1)\) \| 0/1 \(0\.95\) \|")
        # The budget: nothing is gained from more seeds of a deterministic condition.
        r = subprocess.run([PY, CAMPAIGN, "plan", d, "--target-risk", "1e-4"], capture_output=True,
                           text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("29956 independent trials", r.stdout)
        self.assertIn("seeds add nothing", r.stdout)

    def test_independent_frames_per_sweep_and_per_frame_bounds_agree(self):
        # One frame per sweep of a noisy scene: every frame its own sweep and its own trial, so
        # the per-frame, per-trial and per-sweep counts and bounds are the same.
        d, err, rows, md = self.run_campaign("single", f"""
scenes: [{ROOT}/scenes/noisy_sensor.yaml]
seeds: {{from: 1, count: 6}}
detectors: harris+fit
frames: "0:0"
""")
        self.assertNotIn("distinct sweeps counted", md)
        for est in ("mvrp", "solvepnp"):
            r = rows[("noisy_sensor", "harris+fit", est)]
            self.assertEqual(r["sweeps"], "6")
            self.assertEqual(r["seed_drives"], "render.sensor.noise_sigma;prior")
            self.assertEqual(int(r["ok"]), int(r["sweeps_with_ok"]))
            self.assertEqual(float(r["n_eff"]), float(r["ok"]))
            self.assertEqual(r["hmi_ub95"], r["hmi_ub95_eff"])
            self.assertEqual(r["hmi_ub95"], r["hmi_ub95_sweep"])
            self.assertEqual(r["misleading_ub95"], r["misleading_ub95_sweep"])
        # The budget from this campaign's effective sample size: 1 trial per sweep.
        r = subprocess.run([PY, CAMPAIGN, "plan", d, "--target-risk", "1e-3", "--estimator",
                            "mvrp"], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        need = campaign.trials_needed(1e-3)
        ok = int(rows[("noisy_sensor", "harris+fit", "mvrp")]["ok"])
        self.assertIn(f"| {math.ceil(need * 6 / ok)} | {math.ceil(need * 6 / ok)} |", r.stdout)
        # The same runs merge to the same bytes.
        with open(os.path.join(d, "merged", "merged.md"), "rb") as f:
            before = f.read()
        r = subprocess.run([PY, CAMPAIGN, "merge", d], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(d, "merged", "merged.md"), "rb") as f:
            self.assertEqual(before, f.read())


if __name__ == "__main__":
    unittest.main()
