#!/usr/bin/env python3
"""Campaigns (scripts/campaign.py): the same small campaign through GNU parallel and through a real
single-node SLURM cluster started here, with a task that fails and a rerun that completes it; the
merged numbers identical between the engines and equal to a direct computation from the runs; a
kill -9 in the middle of a local campaign, then a resume, gives the same merged bytes.

    /usr/bin/python3 tests/scripts/campaign_test.py MVRP_EXE
"""
import csv
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
MVRP = os.path.abspath(sys.argv.pop(1)) if len(sys.argv) > 1 else os.path.join(ROOT, "build", "app", "mvrp")
PY = "/usr/bin/python3"
CAMPAIGN = os.path.join(ROOT, "scripts", "campaign.py")
sys.path.insert(0, HERE)
import slurm_cluster  # noqa: E402

MERGED = ["merged.csv", "merged.md", "envelope_0.png", "cdf_0.png", "metric_estimator.t1_px.png"]


def read(path):
    with open(path, "rb") as f:
        return f.read()


class Campaign(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="mvrp_campaign_")
        os.chmod(cls.tmp, 0o755)
        # A scene whose mesh is broken: `mvrp scene` accepts it, its sweeps fail at render time.
        cls.broken_mesh = os.path.join(cls.tmp, "mesh.glb")
        with open(cls.broken_mesh, "wb") as f:
            f.write(b"glTF not really")
        with open(os.path.join(ROOT, "scenes", "paper.yaml")) as f:
            paper = f.read()
        cls.broken_scene = os.path.join(cls.tmp, "broken.yaml")
        with open(cls.broken_scene, "w") as f:
            # The paper scene names its mesh: point that key at the broken one.
            assert "  mesh: ../assets/tanker.glb\n" in paper
            f.write(paper.replace("  mesh: ../assets/tanker.glb\n", "  mesh: mesh.glb\n", 1))
        cls.spec = os.path.join(cls.tmp, "small.yaml")
        with open(cls.spec, "w") as f:
            f.write(f"""scenes: [{ROOT}/scenes/paper.yaml, {ROOT}/scenes/noisy_sensor.yaml]
seeds: [1, 2]
grid: {{estimator.t1_px: [5, 8]}}
detectors: fast,oracle
frames: "0:70:35"
""")
        cls.failing = os.path.join(cls.tmp, "failing.yaml")
        with open(cls.failing, "w") as f:
            f.write(f"""scenes: [{ROOT}/scenes/paper.yaml, broken.yaml]
seeds: [3]
detectors: fast
frames: "0:70:35"
""")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def campaign(self, *args, **kw):
        return subprocess.run([PY, CAMPAIGN, *args, "--mvrp", MVRP] if args[0] in ("run", "submit")
                              else [PY, CAMPAIGN, *args], capture_output=True, text=True, **kw)

    def local(self, name):
        d = os.path.join(self.tmp, name)
        if not os.path.isdir(d):
            r = self.campaign("run", self.spec, "--dir", d, "--jobs", "2")
            self.assertEqual(r.returncode, 0, r.stderr)
        return d

    def test_local_campaign_merges_what_the_runs_say(self):
        d = self.local("local")
        with open(os.path.join(d, "tasks.csv")) as f:
            tasks = list(csv.DictReader(f))
        self.assertEqual(len(tasks), 8)  # 2 scenes x 2 settings x 2 seeds
        with open(os.path.join(d, "merged", "merged.csv")) as f:
            merged = {(r["condition"], r["detector"], r["estimator"]): r for r in csv.DictReader(f)}
        self.assertEqual(len(merged), 4 * 2 * 2)  # conditions x detectors x estimators
        # Direct: mean over the sweeps of each sweep's mean |e_y|, and the pooled maximum.
        for cond in {t["condition"] for t in tasks}:
            per_sweep, pooled, oks = [], [], []
            for t in tasks:
                if t["condition"] != cond:
                    continue
                with open(os.path.join(d, "runs", t["id"], "frames.csv")) as f:
                    rows = [r for r in csv.DictReader(f)
                            if r["detector"] == "fast" and r["estimator"] == "mvrp"]
                e = [abs(float(r["y_est"]) - float(r["y"])) for r in rows]
                per_sweep.append(sum(e) / len(e))
                pooled += e
                oks += [r["status"] == "ok" for r in rows]
            m = merged[(cond, "fast", "mvrp")]
            self.assertAlmostEqual(float(m["e_y_mean"]), sum(per_sweep) / 2, places=5)
            self.assertAlmostEqual(float(m["y_max"]), max(pooled), places=5)
            self.assertLessEqual(float(m["e_y_ci_lo"]), float(m["e_y_mean"]))
            self.assertGreaterEqual(float(m["e_y_ci_hi"]), float(m["e_y_mean"]))
            sd = math.sqrt(sum((x - sum(per_sweep) / 2) ** 2 for x in per_sweep))
            self.assertAlmostEqual(float(m["e_y_sd"]), sd, places=5)
            self.assertAlmostEqual(float(m["availability_mean"]), sum(oks) / len(oks), places=8)
        for name in MERGED:
            self.assertGreater(os.path.getsize(os.path.join(d, "merged", name)), 100, name)
        # A finished campaign is a no-op.
        before = os.path.getmtime(os.path.join(d, "runs", "00000", "frames.csv"))
        r = self.campaign("run", self.spec, "--dir", d, "--jobs", "2")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("0 to run", r.stderr)
        self.assertEqual(before, os.path.getmtime(os.path.join(d, "runs", "00000", "frames.csv")))

    def test_kill_9_then_resume_gives_the_same_merged_bytes(self):
        d = os.path.join(self.tmp, "killed")
        p = subprocess.Popen([PY, CAMPAIGN, "run", self.spec, "--dir", d, "--jobs", "2", "--mvrp",
                              MVRP], stderr=subprocess.DEVNULL, start_new_session=True)
        deadline = time.time() + 120
        while not (os.path.isdir(os.path.join(d, "runs")) and
                   len([n for n in os.listdir(os.path.join(d, "runs")) if n[0] != "."]) >= 2):
            self.assertLess(time.time(), deadline)
            self.assertIsNone(p.poll(), "finished before it could be killed")
            time.sleep(0.01)
        os.killpg(p.pid, signal.SIGKILL)
        p.wait()
        self.assertFalse(os.path.isdir(os.path.join(d, "merged")))
        r = self.campaign("status", d)
        self.assertEqual(r.returncode, 1, "not complete: " + r.stdout)
        r = self.campaign("run", self.spec, "--dir", d, "--jobs", "2")
        self.assertEqual(r.returncode, 0, r.stderr)
        ref = self.local("local")
        for name in MERGED:
            self.assertEqual(read(os.path.join(d, "merged", name)),
                             read(os.path.join(ref, "merged", name)), name)

    def test_failed_tasks_are_named_and_a_rerun_completes_them(self):
        d = os.path.join(self.tmp, "failing_local")
        with open(self.broken_mesh, "wb") as f:
            f.write(b"glTF not really")
        r = self.campaign("run", self.failing, "--dir", d, "--jobs", "2")
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn("task 00001 (broken, seed 3) failed: ", r.stderr)
        self.assertIn("mesh.glb", r.stderr)
        self.assertTrue(os.path.isdir(os.path.join(d, "runs", "00000")))
        self.assertFalse(os.path.isdir(os.path.join(d, "merged")))
        shutil.copy(os.path.join(ROOT, "assets", "tanker.glb"), self.broken_mesh)
        r = self.campaign("run", self.failing, "--dir", d, "--jobs", "2")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("1 to run", r.stderr)
        self.assertTrue(os.path.isfile(os.path.join(d, "merged", "merged.csv")))

    def test_campaign_file_errors_are_one_line(self):
        bad = os.path.join(self.tmp, "bad.yaml")
        for text, expected in (("scenes: [x.yaml]\n", "x.yaml: no such regular file"),
                               (f"scenes: [{ROOT}/scenes/paper.yaml]\nseed: [1]\n",
                                "seed: unknown key"),
                               (f"scenes: [{ROOT}/scenes/paper.yaml]\ngrid: {{estimator.t1_pix: [1]}}\n",
                                "estimator.t1_pix: unknown key")):
            with open(bad, "w") as f:
                f.write(text)
            r = self.campaign("run", bad, "--dir", os.path.join(self.tmp, "never"))
            self.assertNotEqual(r.returncode, 0)
            self.assertIn(expected, r.stderr)
            self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
            self.assertFalse(os.path.exists(os.path.join(self.tmp, "never")))

    def test_slurm_job_array_merges_to_the_same_numbers(self):
        try:
            cluster = slurm_cluster.SlurmCluster().__enter__()
        except slurm_cluster.SlurmUnavailable as e:
            if os.environ.get("CI"):
                raise
            self.skipTest(str(e))
        try:
            env = cluster.env
            d = os.path.join(self.tmp, "slurm")
            r = self.campaign("submit", self.spec, "--dir", d, "--throttle", "2",
                              "--tasks-per-job", "3", "--partition", cluster.partition,
                              "--time", "10", "--mem", "500", env=env)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("3 elements, 3 per element", r.stderr)
            ids = json.loads(r.stdout)
            self.assertEqual(set(cluster.wait(ids["array"])), {"COMPLETED"})
            self.assertEqual(cluster.wait(ids["merge"]), ["COMPLETED"])
            ref = self.local("local")
            self.assertEqual(read(os.path.join(d, "merged", "merged.csv")),
                             read(os.path.join(ref, "merged", "merged.csv")))
            self.assertEqual(read(os.path.join(d, "merged", "merged.md")),
                             read(os.path.join(ref, "merged", "merged.md")))
            # A failing task: the array reports it, the merge names it; resubmitting after the
            # fix runs only that task.
            with open(self.broken_mesh, "wb") as f:
                f.write(b"glTF not really")
            f2 = os.path.join(self.tmp, "failing_slurm")
            r = self.campaign("submit", self.failing, "--dir", f2, env=env)
            self.assertEqual(r.returncode, 0, r.stderr)
            ids = json.loads(r.stdout)
            self.assertEqual(sorted(cluster.wait(ids["array"])), ["COMPLETED", "FAILED"])
            self.assertEqual(cluster.wait(ids["merge"]), ["FAILED"])
            r = self.campaign("status", f2)
            self.assertEqual(r.returncode, 1)
            self.assertIn("task 00001", r.stderr)
            self.assertIn("1 done, 1 failed", r.stdout)
            shutil.copy(os.path.join(ROOT, "assets", "tanker.glb"), self.broken_mesh)
            r = self.campaign("submit", self.failing, "--dir", f2, env=env)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("submitted 1 tasks", r.stderr)
            ids = json.loads(r.stdout)
            self.assertEqual(cluster.wait(ids["array"]), ["COMPLETED"])
            self.assertEqual(cluster.wait(ids["merge"]), ["COMPLETED"])
            self.assertTrue(os.path.isfile(os.path.join(f2, "merged", "merged.csv")))
        finally:
            cluster.__exit__(None, None, None)


if __name__ == "__main__":
    unittest.main()
