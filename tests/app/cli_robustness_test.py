#!/usr/bin/env python3
"""Issue 10 items 1-6 through the real command line: --force never deletes what mvrp did not
write, an interrupted or failed plot commits nothing and exits non-zero, a read-only result is
refused before anything is done, and the Python drivers clean up after signals and kills.

    /usr/bin/python3 tests/app/cli_robustness_test.py MVRP_EXE
"""
import os
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MVRP = os.path.abspath(sys.argv.pop(1)) if len(sys.argv) > 1 else os.path.join(ROOT, "build", "app", "mvrp")
PY = "/usr/bin/python3"
FEW = ["--frames", "0:70:35", "--detectors", "fast"]


def children_running(pattern):
    r = subprocess.run(["pgrep", "-f", pattern], capture_output=True, text=True)
    return r.returncode == 0


class Cli(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="mvrp_robust_")

    def tearDown(self):
        subprocess.run(["chmod", "-R", "u+w", self.tmp])
        shutil.rmtree(self.tmp, ignore_errors=True)

    def entries(self):
        return sorted(os.listdir(self.tmp))

    def sweep(self, out, *extra, **kw):
        return subprocess.run([MVRP, "sweep", "--out", out, *FEW, *extra], capture_output=True,
                              text=True, **kw)

    def test_force_keeps_a_directory_that_only_looks_like_a_result(self):  # item 1
        d = os.path.join(self.tmp, "d")
        os.makedirs(os.path.join(d, "raw"))
        for name in ("truth.csv", "monte_carlo.csv", "param_sweep.csv", "thesis.tex"):
            with open(os.path.join(d, name), "w") as f:
                f.write("mine\n")
        r = self.sweep(d, "--force", "--no-plots")
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("is not an mvrp result", r.stderr)
        self.assertTrue(os.path.isfile(os.path.join(d, "thesis.tex")))
        self.assertTrue(os.path.isdir(os.path.join(d, "raw")))
        r = subprocess.run([PY, os.path.join(ROOT, "scripts", "monte_carlo.py"), "--seeds", "2",
                            "--frames", "0:1", "--detectors", "oracle", "--out", d, "--force",
                            "--mvrp", MVRP], capture_output=True, text=True)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("is not an mvrp result", r.stderr)
        self.assertTrue(os.path.isfile(os.path.join(d, "thesis.tex")))

    def interrupt_while_plotting(self, sig, group):
        out = os.path.join(self.tmp, "p")
        p = subprocess.Popen([MVRP, "sweep", "--out", out, *FEW], stderr=subprocess.PIPE,
                             text=True, start_new_session=True)
        deadline = time.time() + 60
        while not children_running("plot_errors.py " + os.path.join(self.tmp, ".p.partial")):
            self.assertLess(time.time(), deadline, "the plot script never started")
            self.assertIsNone(p.poll(), "the sweep ended before plotting")
            time.sleep(0.01)
        time.sleep(0.2)  # inside the plot script
        if group:
            os.killpg(p.pid, sig)
        else:
            os.kill(p.pid, sig)
        err = p.communicate(timeout=60)[1]
        self.assertEqual(p.returncode, 128 + sig, err)
        self.assertIn("interrupted", err)
        self.assertNotIn("Traceback", err)
        self.assertEqual(self.entries(), [], "nothing committed, no staging left")
        self.assertFalse(children_running("plot_errors.py " + os.path.join(self.tmp, ".p.partial")))

    def test_sigint_to_the_group_while_plotting(self):  # item 2
        self.interrupt_while_plotting(signal.SIGINT, True)

    def test_sigterm_to_mvrp_alone_while_plotting(self):  # item 2
        self.interrupt_while_plotting(signal.SIGTERM, False)

    def test_a_plot_that_cannot_be_written_is_a_failure(self):  # item 3 (disk full: EFBIG)
        out = os.path.join(self.tmp, "q")
        # 60 kB per file: the CSVs of 3 frames fit, errors.png (~170 kB) does not.
        limit = lambda: resource.setrlimit(resource.RLIMIT_FSIZE, (60000, 60000))
        r = self.sweep(out, preexec_fn=limit)
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn("plotting failed", r.stderr)
        self.assertIn("errors.png: cannot write", r.stderr)
        self.assertEqual(self.entries(), [])

    @unittest.skipUnless(shutil.which("setpriv"), "setpriv (util-linux) is needed")
    def test_a_read_only_result_is_refused_before_anything_is_done(self):  # item 5
        # As an unprivileged user (root may delete anything): chown the work dir to nobody.
        os.chmod(self.tmp, 0o755)
        os.chown(self.tmp, 65534, 65534)
        out = os.path.join(self.tmp, "r")
        as_nobody = ["setpriv", "--reuid=65534", "--regid=65534", "--clear-groups", MVRP, "sweep",
                     "--out", out, *FEW, "--no-plots"]
        # Under the sanitizers the suppressions file must be readable by nobody too: a copy here.
        env = dict(os.environ)
        supp = os.path.join(ROOT, "tests", "lsan.supp")
        if "LSAN_OPTIONS" in env and os.path.isfile(supp):
            copy = self.tmp + ".lsan.supp"  # beside the work dir, which the test lists
            shutil.copy(supp, copy)
            os.chmod(copy, 0o644)
            self.addCleanup(os.remove, copy)
            env["LSAN_OPTIONS"] = env["LSAN_OPTIONS"].replace(supp, copy)
        r = subprocess.run(as_nobody, capture_output=True, text=True, env=env)
        if r.returncode != 0 and "Permission denied" in r.stderr:
            self.skipTest("the build is not readable by nobody: " + r.stderr)
        self.assertEqual(r.returncode, 0, r.stderr)
        os.chmod(out, 0o555)
        before = sorted(os.listdir(out))
        r = subprocess.run(as_nobody + ["--force"], capture_output=True, text=True, env=env)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("read-only", r.stderr)
        self.assertEqual(sorted(os.listdir(out)), before)
        self.assertEqual(self.entries(), ["r"], "no hidden copy left")

    def driver(self, *extra):
        return [PY, os.path.join(ROOT, "scripts", "monte_carlo.py"), "--seeds", "4", "--frames",
                "0:70", "--detectors", "harris,susan,fast", "--jobs", "2", "--mvrp", MVRP, *extra]

    def hidden(self):
        return [os.path.join(r, n) for r, ds, fs in os.walk(self.tmp) for n in ds + fs
                if ".partial-" in n or ".tmp-" in n or ".old-" in n]

    def wait_for_sweeps(self):
        deadline = time.time() + 60
        while not children_running("sweep .*--out " + self.tmp):
            self.assertLess(time.time(), deadline)
            time.sleep(0.01)
        time.sleep(0.3)

    def test_drivers_stop_cleanly_on_signals(self):  # item 6
        out = os.path.join(self.tmp, "mc")
        for sig, group in ((signal.SIGINT, True), (signal.SIGTERM, False)):
            p = subprocess.Popen(self.driver("--out", out), stderr=subprocess.PIPE, text=True,
                                 start_new_session=True)
            self.wait_for_sweeps()
            (os.killpg if group else os.kill)(p.pid, sig)
            err = p.communicate(timeout=60)[1]
            self.assertEqual(p.returncode, 128 + sig, err)
            self.assertIn("interrupted", err)
            self.assertNotIn("Traceback", err)
            time.sleep(0.5)
            self.assertFalse(children_running("sweep .*--out " + self.tmp), "sweeps ended too")
            self.assertEqual(self.hidden(), [], "no staging or temporary left")
            self.assertFalse(os.path.exists(os.path.join(out, "monte_carlo.md")))

    def test_a_killed_driver_leaves_staging_that_the_next_run_removes(self):  # item 6
        out = os.path.join(self.tmp, "mc")
        p = subprocess.Popen(self.driver("--out", out), stderr=subprocess.DEVNULL,
                             start_new_session=True)
        self.wait_for_sweeps()
        # A sweep's staging exists (under the sanitizers a sweep takes seconds to get there).
        deadline = time.time() + 60
        while not self.hidden():
            self.assertLess(time.time(), deadline)
            time.sleep(0.01)
        os.killpg(p.pid, signal.SIGKILL)  # the driver, GNU parallel and every sweep
        p.wait()
        time.sleep(0.3)
        self.assertNotEqual(self.hidden(), [], "a sweep was killed in the middle")
        r = subprocess.run(self.driver("--out", out), capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(self.hidden(), [])
        self.assertEqual(len(os.listdir(os.path.join(out, "runs"))), 4)
        self.assertTrue(os.path.isfile(os.path.join(out, "monte_carlo.md")))


if __name__ == "__main__":
    unittest.main()
