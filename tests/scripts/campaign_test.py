#!/usr/bin/env python3
"""Campaigns (scripts/campaign.py): the same small campaign through GNU parallel and through a real
single-node SLURM cluster started here, with a task that fails and a rerun that completes it; the
merged numbers identical between the engines and equal to a direct computation from the runs; a
kill -9 in the middle of a local campaign, then a resume, gives the same merged bytes. Issue 21: a
removed run is run again, scenes of the same file name are two conditions, and the campaign file
(its kind, size, YAML, task count, seeds) and the engine options are checked, each refusal one line
with exit status 2 and nothing written.

    /usr/bin/python3 tests/scripts/campaign_test.py MVRP_EXE
"""
import csv
import json
import math
import os
import resource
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
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import campaign  # noqa: E402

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
                                "estimator.t1_pix: unknown key"),
                               # Issue 21: a key with a line break is shown escaped.
                               ('"a\\nb": 1\n', "a\\nb: unknown key"),
                               (f"scenes: [{ROOT}/scenes/paper.yaml]\ngrid: {{1: [1]}}\n",
                                "grid: 1: expected a setting name"),
                               (f"scenes: [{ROOT}/scenes/paper.yaml]\nname: [1]\n",
                                "name: expected a string, got [1] (a list)")):
            with open(bad, "w") as f:
                f.write(text)
            r = self.campaign("run", bad, "--dir", os.path.join(self.tmp, "never"), timeout=20)
            # (2: the campaign file; 1 for a setting `mvrp scene` refuses, as before)
            self.assertEqual(r.returncode, 1 if "t1_pix" in text else 2, r.stderr)
            self.assertIn(expected, r.stderr)
            self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
            self.assertFalse(os.path.exists(os.path.join(self.tmp, "never")))

    def refused(self, *args, expected, timeout=20):
        """`campaign.py ARGS...` with at most 1 GiB of address space: exit status 2, one line on
        stderr holding `expected`, within `timeout` seconds, and no campaign directory."""
        never = os.path.join(self.tmp, "never")
        start = time.time()
        def limit():
            resource.setrlimit(resource.RLIMIT_AS, (1 << 30, 1 << 30))
        r = self.campaign(*args, "--dir", never, timeout=timeout, preexec_fn=limit)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
        self.assertIn(expected, r.stderr)
        self.assertFalse(os.path.exists(never))
        return r, time.time() - start

    def write(self, name, text):
        path = os.path.join(self.tmp, name)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w") as f:
            f.write(text)
        return path

    def test_a_removed_run_is_run_again(self):
        # Issue 21 item 4: what is pending is decided by the done markers, never by GNU parallel's
        # job log of an earlier run (which says the removed run succeeded).
        spec = self.write("removed.yaml", f"""scenes: [{ROOT}/scenes/paper.yaml]
seeds: [1, 2]
detectors: harris
frames: "0:70:35"
""")
        d = os.path.join(self.tmp, "removed")
        r = self.campaign("run", spec, "--dir", d, "--jobs", "2")
        self.assertEqual(r.returncode, 0, r.stderr)
        merged = read(os.path.join(d, "merged", "merged.csv"))
        shutil.rmtree(os.path.join(d, "runs", "00001"))
        r = self.campaign("status", d)
        self.assertEqual(r.returncode, 1)
        self.assertIn("1 done, 0 failed, 1 not run", r.stdout)
        r = self.campaign("run", spec, "--dir", d, "--jobs", "2")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("2 tasks, 1 to run", r.stderr)
        self.assertTrue(os.path.isfile(os.path.join(d, "runs", "00001", ".mvrp-result")))
        self.assertEqual(read(os.path.join(d, "merged", "merged.csv")), merged)
        self.assertEqual(self.campaign("status", d).returncode, 0)

    def test_scenes_of_the_same_file_name_are_two_conditions(self):
        # Issue 21 item 5: a/paper.yaml and b/paper.yaml (here the noisy sensor) are two
        # conditions, named by the shortest end of their paths that tells them apart.
        for sub, scene in (("a", "paper.yaml"), ("b", "noisy_sensor.yaml")):
            with open(os.path.join(ROOT, "scenes", scene)) as f:
                self.write(f"same_name/{sub}/paper.yaml", f.read())
        os.symlink(os.path.join(ROOT, "assets"), os.path.join(self.tmp, "same_name", "assets"))
        spec = self.write("same_name/campaign.yaml", f"""scenes: [a/paper.yaml, b/paper.yaml,
         {ROOT}/scenes/night.yaml]
seeds: [1]
detectors: harris
frames: "0:70:35"
""")
        d = os.path.join(self.tmp, "same_name_run")
        r = self.campaign("run", spec, "--dir", d, "--jobs", "2")
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(d, "tasks.csv")) as f:
            self.assertEqual([t["condition"] for t in csv.DictReader(f)],
                             ["a/paper", "b/paper", "night"])
        with open(os.path.join(d, "merged", "merged.csv")) as f:
            rows = [r for r in csv.DictReader(f) if r["estimator"] == "mvrp"]
        self.assertEqual([r["condition"] for r in rows], ["a/paper", "b/paper", "night"])
        self.assertNotEqual(rows[0]["e_y_mean"], rows[1]["e_y_mean"])
        # Without a collision the names are the file names, as before (tasks.csv unchanged).
        tasks = campaign.make_tasks(campaign.load_spec(
            os.path.join(ROOT, "scenes", "campaigns", "paper_family.yaml")))
        self.assertEqual(sorted({t["condition"] for t in tasks})[:2],
                         ["dim_beacons estimator.t1_px=5", "dim_beacons estimator.t1_px=8"])
        self.assertEqual(len({t["condition"] for t in tasks}), 10)
        self.assertEqual(campaign.scene_names(["/s/a/paper.yaml", "/s/b/paper.yaml",
                                               "/t/a/paper.yaml", "/s/a/paper.yml",
                                               "/s/night.yaml"]),
                         ["s/a/paper.yaml", "b/paper", "t/a/paper", "paper.yml", "night"])
        # The same scene twice, or a grid value twice, would be one condition: refused.
        self.refused("run", self.write("twice.yaml", f"scenes: [{ROOT}/scenes/paper.yaml, "
                                       f"{ROOT}/scenes/../scenes/paper.yaml]\n"),
                     expected="paper.yaml: appears twice")
        self.refused("run", self.write("twice.yaml", f"scenes: [{ROOT}/scenes/paper.yaml]\n"
                                       "grid: {estimator.t1_px: [5, 8, 5]}\n"),
                     expected="grid.estimator.t1_px: 5: appears twice")

    def test_the_campaign_file_is_a_small_regular_file(self):
        # Issue 21 item 11: a FIFO (which hung), a directory, a device and a huge file are
        # refused before they are opened or read.
        fifo = os.path.join(self.tmp, "fifo.yaml")
        os.mkfifo(fifo)
        self.refused("run", fifo, expected="fifo.yaml: a FIFO, not a regular file", timeout=10)
        self.refused("submit", fifo, expected="fifo.yaml: a FIFO, not a regular file", timeout=10)
        self.refused("run", self.tmp, expected="a directory, not a regular file")
        self.refused("run", "/dev/zero",
                     expected="/dev/zero: a character device, not a regular file")
        huge = self.write("huge.yaml", "# " + "x" * campaign.MAX_FILE_BYTES + "\n")
        self.refused("run", huge, expected=f"more than the {campaign.MAX_FILE_BYTES} bytes "
                     "(256 KiB) a campaign file may have")

    def test_the_task_count_and_the_seeds_are_bounded(self):
        # Issue 21 item 14: counted before anything is made (a grid of 10^6 combinations planned
        # for minutes; count: 10^9 ended in a MemoryError), the seeds what `mvrp sweep` takes.
        paper = f"scenes: [{ROOT}/scenes/paper.yaml, {ROOT}/scenes/night.yaml]\n"
        values = ", ".join(map(str, range(10)))
        grid = "grid: {" + ", ".join(f"k{i}: [{values}]" for i in range(6)) + "}\n"
        r, took = self.refused("run", self.write("million.yaml", paper + grid), expected=(
            "million.yaml: 2000000 tasks (2 scenes x 10 values of k0 x 10 values of k1 x 10 values "
            "of k2 x 10 values of k3 x 10 values of k4 x 10 values of k5 x 1 seed), more than the "
            "100000 a campaign may hold"))
        self.assertLess(took, 5)
        for seeds, expected in (
                ("{from: 1, count: 1e9}", "seeds: count: expected an integer, got 1e9 (a string)"),
                ("{from: 1, count: 1.0e+9}", "seeds: count: expected an integer, got 1000000000.0"),
                ("{from: 1, count: 1000000000}", "2000000000 tasks (2 scenes x 1000000000 seeds)"),
                ("{from: true, count: 2}",
                 "seeds: from: expected an integer, got true (a boolean)"),
                ("{from: 999999999999999999, count: 2}",
                 "the last seed is beyond 999999999999999999"),
                ("[1, true]",
                 "seeds: true (a boolean): expected integers from 0 to 999999999999999999"),
                ("[1000000000000000000]",
                 "seeds: 1000000000000000000 (an integer): expected integers")):
            r, took = self.refused("run", self.write("seeds.yaml", paper + f"seeds: {seeds}\n"),
                                   expected=expected)
            self.assertLess(took, 5, seeds)

    def test_yaml_bombs_and_odd_values_are_one_line(self):
        # Issue 21: what the fuzzer (tests/fuzz/fuzz_campaign.py) found, each refused in one line
        # before anything is expanded (the aliases' "billion laughs" of 9^9 values, a value that
        # contains itself, nesting beyond Python's recursion) within 1 GiB and seconds.
        paper = f"scenes: [{ROOT}/scenes/paper.yaml]\n"
        laughs = "set:\n" + "".join(
            f"  l{i}: &l{i} [{', '.join([f'*l{i - 1}'] * 9)}]\n" if i else
            "  l0: &l0 [1, 1, 1, 1, 1, 1, 1, 1, 1]\n" for i in range(9))
        merges = "set:\n  m0: &m0 {a: 1, b: 2, c: 3}\n" + "".join(
            f"  m{i}: &m{i} {{<<: [{', '.join([f'*m{i - 1}'] * 9)}], x{i}: 1}}\n"
            for i in range(1, 9))
        for text, expected in (
                (laughs, "more than 200000 values (aliases counted at every use)"),
                (merges, "more than 200000 values (aliases counted at every use)"),
                ("set: &a {k: *a}\n", "an alias within the list or map it names"),
                ("set: {k: &a [1, *a]}\n", "an alias within the list or map it names"),
                ("set: {k: " + "[" * 40 + "]" * 40 + "}\n",
                 "nested too deeply (more than 32 levels"),
                ("set: {k: " + "[" * 5000 + "]" * 5000 + "}\n", "nested too deeply"),
                ("set: {k: 2020-13-45}\n", "malformed YAML: month must be in 1..12"),
                ("set: {k: 2020-01-05}\n", "set.k: a timestamp (2020-01-05)"),
                ("set: {k: !!binary aGk=}\n", "set.k: binary data"),
                ("set: {k: !!set {a: null}}\n", "set.k: a set"),
                ("set: {k: " + "1" * 5000 + "}\n", "malformed YAML: an integer of more than"),
                ("set: {k: '" + "x" * 40000 + "'}\n", "bytes of settings, more than the 32768"),
                ("\ufeff\x00\n", "unacceptable character #x0000"),
                ("set: {1: 2}\n", "set: 1: expected a setting name"),
                ("name: [1]\n", "name: expected a string, got [1] (a list)"),
                ("frames: true\n", "detectors and frames: expected strings")):
            self.refused("run", self.write("odd.yaml", paper + text), expected=expected)

    def test_engine_options_are_checked_before_anything_is_written(self):
        # Issue 21 item 16: --throttle -3 went to sbatch.
        for args, expected in ((["submit", self.spec, "--throttle", "-3"],
                                "--throttle: expected 0 (no throttle) or more, got -3"),
                               (["submit", self.spec, "--tasks-per-job", "0"],
                                "--tasks-per-job: expected at least 1, got 0"),
                               (["run", self.spec, "--jobs", "0"],
                                "--jobs: expected at least 1, got 0"),
                               (["run", self.spec, "--jobs", "two"],
                                "run: argument --jobs: invalid int value: 'two'")):
            self.refused(*args, expected=expected)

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
