#!/usr/bin/env python3
"""Issue 21 through the real command line: `mvrp run`, `estimate`, `compare`, `truth`, `scene`
and `render --labels` refuse bad input as the scene loader does (one line naming the file, line or
key; exit 2), never hang on a FIFO, hold bounded memory on huge or sparse inputs, and lose no data.
Each test names its item. (The campaign items are in tests/scripts/campaign_test.py, the bindings'
fork in tests/python/test_bindings.py, the readers' details in the C++ unit tests.)

    /usr/bin/python3 tests/app/new_surfaces_test.py MVRP_EXE
"""
import csv
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MVRP = os.path.abspath(sys.argv.pop(1)) if len(sys.argv) > 1 else os.path.join(ROOT, "build", "app", "mvrp")
PAPER = os.path.join(ROOT, "scenes", "paper.yaml")
WIDE = os.path.join(ROOT, "scenes", "wide_angle_lens.yaml")
WIDE_CAL = os.path.join(ROOT, "scenes", "cameras", "wide_angle_opencv.yaml")
ENV = dict(os.environ, MPLBACKEND="Agg")
SANITIZED = "asan" in MVRP  # the ASan tier: memory bounds do not apply to its shadow memory


def run(*args, timeout=120, **kw):
    return subprocess.run([MVRP, *args], capture_output=True, text=True, timeout=timeout, env=ENV,
                          **kw)


def peak_rss_mb(args, timeout=120):
    """Runs mvrp in a child that reports its own peak RSS (ru_maxrss of its only child)."""
    code = ("import resource, subprocess, sys; r = subprocess.run(sys.argv[1:], capture_output=True);"
            "print(r.returncode, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss // 1024)")
    out = subprocess.run(["/usr/bin/python3", "-c", code, MVRP, *args], capture_output=True,
                         text=True, timeout=timeout, env=ENV).stdout.split()
    return int(out[0]), int(out[1])


class Shared:
    """Frames of the wide-angle scene (with labels) and its sweep, made once."""
    tmp = None

    @classmethod
    def get(cls):
        if cls.tmp is None:
            cls.tmp = tempfile.mkdtemp(prefix="mvrp_surfaces_")
            r = run("render", WIDE, "--all", "--labels", "--out", os.path.join(cls.tmp, "frames"))
            assert r.returncode == 0, r.stderr
            r = run("sweep", WIDE, "--detectors", "harris", "--no-plots", "--quiet", "--out",
                    os.path.join(cls.tmp, "sweep"))
            assert r.returncode == 0, r.stderr
        return cls.tmp


class NewSurfaces(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="mvrp_surfaces_t_")
        self.shared = Shared.get()
        self.frames = os.path.join(self.shared, "frames")
        self.sweep = os.path.join(self.shared, "sweep")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def path(self, name):
        return os.path.join(self.tmp, name)

    def write(self, name, data):
        p = self.path(name)
        with open(p, "wb" if isinstance(data, bytes) else "w") as f:
            f.write(data)
        return p

    @staticmethod
    def read(p):
        with open(p) as f:
            return f.read()

    def assertRefused(self, r, *words, status=2):
        lines = r.stderr.strip().splitlines()
        self.assertEqual(r.returncode, status, r.stderr)
        self.assertEqual(len(lines), 1, r.stderr)
        for w in words:
            self.assertIn(w, lines[0])
        return lines[0]

    def run_frames(self, *extra, images=None, calibration=None):
        return run("run", WIDE, "--images", images or self.frames, "--calibration",
                   calibration or os.path.join(self.frames, "camera.yaml"), "--detectors", "harris",
                   "--no-plots", "--quiet", "--force", *extra)

    # -- item 2: the labels' camera carries the lens it was rendered through ---------------------
    def test_labels_camera_carries_the_lens_and_run_agrees_with_the_sweep(self):
        with open(os.path.join(self.frames, "camera.yaml")) as f:
            text = f.read()
        self.assertIn("-2.9999999999999999e-01", text)  # k1 = -0.3 of scenes/cameras/
        out = self.path("recorded")
        r = self.run_frames("--truth", os.path.join(self.sweep, "trajectory_truth.tum"),
                            "--visibility", os.path.join(self.frames, "truth.csv"), "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)

        def e_y(d):
            with open(os.path.join(d, "summary.csv")) as f:
                row = next(x for x in csv.DictReader(f) if x["estimator"] == "mvrp")
            return float(row["e_y"])
        # Without the lens the recorded run's e_y was 0.98 m against the sweep's 0.20 m.
        self.assertLess(abs(e_y(out) - e_y(self.sweep)), 0.05, (e_y(out), e_y(self.sweep)))

    # -- item 6: inputs.csv quotes names with commas, quotes or line breaks ----------------------
    def test_inputs_csv_reads_back_every_file_name(self):
        imgs = self.path("imgs")
        os.makedirs(imgs)
        names = ["a,b.png", 'say "hi".png', "two\nlines.png", "plain.png"]
        for i, n in enumerate(names):
            shutil.copy(os.path.join(self.frames, "frame_%04d.png" % i), os.path.join(imgs, n))
        r = self.run_frames("--out", self.path("r"), images=imgs)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(self.path("r/inputs.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(sorted(x["image"] for x in rows), sorted(names))
        self.assertTrue(all(x["read"] == "1" for x in rows))

    # -- item 7: one calibration check for `run --calibration` and `camera.calibration` ----------
    def test_calibrations_the_scene_refuses_run_refuses(self):
        with open(WIDE_CAL) as f:
            text = f.read()
        cases = {"nan": ("-0.3, 0.1", "nan, 0.1", "distortion_coefficients"),
                 "inf_k": ("-0.3, 0.1", "-0.3, .inf", "distortion_coefficients"),
                 "big_k": ("-0.3, 0.1", "1e300, 0.1", "coefficient 1"),
                 "inf_fx": ("333.6, 0., 256.", ".inf, 0., 256.", "fx"),
                 "big_fx": ("333.6, 0., 256.", "1e300, 0., 256.", "fx"),
                 "tiny_fx": ("333.6, 0., 256.", "1e-300, 0., 256.", "fx"),
                 "fold2": ("-0.3, 0.1", "-2, 0.1", "folds over"),
                 "fold08": ("-0.3, 0.1", "-0.8, 0.1", "folds over")}
        for name, (a, b, word) in cases.items():
            cal = self.write(name + ".yaml", text.replace(a, b))
            line = self.assertRefused(self.run_frames("--out", self.path("o"), calibration=cal),
                                      cal, word)
            # The scene path gives the same reason.
            scene = self.write(name + "_scene.yaml",
                               self.read(WIDE).replace("cameras/wide_angle_opencv.yaml", cal))
            s = run("scene", scene)
            self.assertEqual(s.returncode, 2, s.stderr)
            self.assertIn(word, s.stderr, (line, s.stderr))
        self.assertFalse(os.path.exists(self.path("o")))

    # -- item 8: compare fails when it compares nothing or cannot find what it gates -------------
    def test_compare_is_not_vacuous(self):
        base = self.path("base")
        os.makedirs(base)
        with open(os.path.join(self.sweep, "summary.csv")) as f:
            header = f.readline()
        self.write("base/summary.csv", header)
        self.assertRefused(run("compare", base, self.sweep), "no detector rows")
        tol = self.write("tol.csv", "detector,estimator,metric,abs,rel\n*,*,e_yy,0.1,0\n")
        self.assertRefused(run("compare", self.sweep, self.sweep, "--tolerances", tol),
                           "tol.csv:2:5", "e_yy", "is not a column")
        ok = run("compare", self.sweep, self.sweep)
        self.assertEqual(ok.returncode, 0, ok.stderr)

    # -- item 9: estimate's points with CR line ends, --min-score, duplicated visibility --------
    def test_estimate_inputs(self):
        with open(os.path.join(self.frames, "truth.csv")) as f:
            truth = list(csv.DictReader(f))
        lines = ["frame,u,v,score"] + ["%s,%s,%s,1" % (t["frame"], t["u"], t["v"])
                                       for t in truth if t["visible"] == "1"]
        cr = self.write("cr.csv", "\r".join(lines) + "\r")
        lf = self.write("lf.csv", "\n".join(lines) + "\n")
        three = self.write("three.csv", "\n".join(x.rsplit(",", 1)[0] for x in lines[1:]) + "\n")
        outs = {}
        for name, p in (("cr", cr), ("lf", lf)):
            r = run("estimate", WIDE, "--points", p, "--detector", "ext", "--no-plots", "--quiet",
                    "--out", self.path(name))
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(self.path(name + "/frames.csv")) as f:
                outs[name] = [x["n_extracted"] for x in csv.DictReader(f)]
        self.assertEqual(outs["cr"], outs["lf"])  # CR-only: every point read, not one line
        self.assertGreater(sum(map(int, outs["cr"])), 400)
        self.assertRefused(run("estimate", WIDE, "--points", lf, "--detector", "ext",
                               "--min-score", "nan", "--out", self.path("x")), "--min-score")
        self.assertRefused(run("estimate", WIDE, "--points", three, "--detector", "ext",
                               "--min-score", "0.5", "--out", self.path("x")), "no score column")
        with open(os.path.join(self.frames, "truth.csv")) as f:
            vis = f.read().splitlines()
        vis[2] = vis[1]  # frame 0: beacon 0 twice, beacon 1 missing
        dup = self.write("dup.csv", "\n".join(vis) + "\n")
        self.assertRefused(run("estimate", WIDE, "--points", lf, "--detector", "ext",
                               "--visibility", dup, "--out", self.path("x")),
                           "dup.csv:3:", "already")
        self.assertRefused(run("estimate", WIDE, "--points", lf, "--detector", "d" * 300,
                               "--out", self.path("x")), "at most 100 characters")  # item 16
        self.assertFalse(os.path.exists(self.path("x")))

    # -- item 10: a full device is a failure ----------------------------------------------------
    def test_output_to_a_full_device_fails(self):
        for args in (["truth", PAPER], ["scene", PAPER], ["compare", self.sweep, self.sweep]):
            with open("/dev/full", "w") as full:
                r = subprocess.run([MVRP, *args], stdout=full, stderr=subprocess.PIPE, text=True,
                                   timeout=60)
            self.assertNotEqual(r.returncode, 0, args)
            self.assertIn("cannot write to standard output", r.stderr)
            self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)

    # -- item 11: FIFOs, devices, directories and sparse files are refused unread ----------------
    def test_special_files_are_refused_without_hanging(self):
        fifo = self.path("fifo")
        os.mkfifo(fifo)
        sparse = self.path("sparse.yaml")
        with open(sparse, "wb") as f:
            f.truncate(1 << 30)
        truth = os.path.join(self.sweep, "trajectory_truth.tum")
        for flag, value, word in (("--calibration", fifo, "a FIFO"),
                                  ("--calibration", "/dev/zero", "a character device"),
                                  ("--calibration", self.tmp, "is a directory"),
                                  ("--calibration", sparse, "limit"),
                                  ("--truth", fifo, "a FIFO"),
                                  ("--truth", "/dev/zero", "a character device")):
            args = ["--out", self.path("o")]
            if flag == "--calibration":
                r = self.run_frames(*args, calibration=value)
            else:
                r = self.run_frames(*args, "--truth", value)
            self.assertRefused(r, value, word)
        imgs = self.path("imgs")
        os.makedirs(imgs)
        shutil.copy(os.path.join(self.frames, "frame_0000.png"), imgs)
        os.mkfifo(os.path.join(imgs, "frame_0001.png"))
        r = self.run_frames("--truth", truth, "--out", self.path("o"), images=imgs)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("skipped frame 1 (frame_0001.png): cannot read the image (it is not a "
                      "regular file (a FIFO))", r.stderr)

    # -- items 12 and 13: blank lines and huge declared images in bounded memory -----------------
    @unittest.skipIf(SANITIZED, "memory bounds are for the plain build")
    def test_huge_inputs_take_bounded_memory(self):
        blank = self.write("blank.csv", "\n" * (50 << 20) + "0,255,231\n")
        rc, mb = peak_rss_mb(["estimate", WIDE, "--points", blank, "--detector", "ext",
                              "--no-plots", "--quiet", "--out", self.path("b")])
        self.assertEqual(rc, 0)
        self.assertLess(mb, 500)  # 2.2 GB before: one string a line
        tol = self.write("tol.csv", "detector,estimator,metric,abs,rel\n" + "\n" * (50 << 20))
        rc, mb = peak_rss_mb(["compare", self.sweep, self.sweep, "--tolerances", tol])
        self.assertEqual(rc, 0)
        self.assertLess(mb, 500)
        # A 12 KB PNG that declares 20000 x 20000 pixels is skipped from its header.
        import struct
        import zlib

        def chunk(t, d):
            return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d))
        png = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 20000, 20000, 8, 2, 0,
                                                                 0, 0)) +
               chunk(b"IDAT", zlib.compress(b"\0" * (60001 * 200))) + chunk(b"IEND", b""))
        imgs = self.path("imgs")
        os.makedirs(imgs)
        self.write("imgs/huge.png", png)
        shutil.copy(os.path.join(self.frames, "frame_0000.png"), imgs)
        rc, mb = peak_rss_mb(["run", WIDE, "--images", imgs, "--calibration",
                              os.path.join(self.frames, "camera.yaml"), "--detectors", "harris",
                              "--no-plots", "--quiet", "--out", self.path("h")])
        self.assertEqual(rc, 0)
        self.assertLess(mb, 400)  # 2.4 GB before: decoded, then refused
        with open(self.path("h/inputs.csv")) as f:
            self.assertIn("20000x20000 pixels; expected 512x384", f.read())

    # -- item 15: what a frame costs is estimated from a formula that holds ---------------------
    @unittest.skipIf(SANITIZED, "memory bounds are for the plain build")
    def test_the_memory_estimate_holds_on_a_size_it_was_not_fitted_on(self):
        # Fitted on the sizes of docs/scenes.md; checked at 1280 x 960, MSAA 2.
        size = ["--set", "camera.width=1280", "--set", "camera.height=960",
                "--set", "render.msaa_samples=2"]
        rc, mb = peak_rss_mb(["render", PAPER, "--frame", "0", "--out", self.path("f.png"), *size])
        self.assertEqual(rc, 0)
        estimate = (166e6 + 1280 * 960 * (46 + 80 + 36)) / 2**20
        self.assertLess(abs(mb - estimate) / estimate, 0.2, (mb, estimate))

    # -- item 16: a truncated video warns ------------------------------------------------------
    def test_a_truncated_video_warns(self):
        import cv2
        video = self.path("v.avi")
        w = cv2.VideoWriter(video, cv2.VideoWriter_fourcc(*"MJPG"), 10, (512, 384))
        for i in range(3):
            w.write(cv2.imread(os.path.join(self.frames, "frame_%04d.png" % i)))
        w.release()
        with open(video, "rb") as f:
            data = f.read()
        # Keep the header and the first frame and a half: the index says 3 frames.
        cut = self.write("cut.avi", data[:len(data) * 45 // 100])
        r = run("run", WIDE, "--video", cut, "--calibration", os.path.join(self.frames, "camera.yaml"),
                "--detectors", "harris", "--no-plots", "--out", self.path("r"))
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertRegex(r.stderr, r"warning: .*cut.avi: \d frames decoded, but the video declares 3")


if __name__ == "__main__":
    try:
        unittest.main(verbosity=2)
    finally:
        if Shared.tmp:
            shutil.rmtree(Shared.tmp, ignore_errors=True)
