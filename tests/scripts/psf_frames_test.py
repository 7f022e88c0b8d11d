#!/usr/bin/env python3
"""Tests of scripts/psf_frames.py (run by ctest): frames with another light profile.

    /usr/bin/python3 tests/scripts/psf_frames_test.py MVRP_EXE

On frames 0, 35 and 70 of scenes/paper.yaml: without a PSF the down-sampled 4x render is the native
render to a few DN away from edges, and the beacons' light centroids lie on the native labels'
projections; a wide Moffat lowers the peak and keeps the flux; bad arguments are one line, exit 2;
the output is deterministic and `mvrp run` scores it against its truth.
"""
import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import cv2
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MVRP = sys.argv.pop(1) if len(sys.argv) > 1 else os.path.join(ROOT, "build", "app", "mvrp")
PY = "/usr/bin/python3"
TOOL = os.path.join(ROOT, "scripts", "psf_frames.py")
SCENE = os.path.join(ROOT, "scenes", "paper.yaml")
FRAMES = "0:70:35"
NAMES = ["frame_0000", "frame_0035", "frame_0070"]


def tool(*args):
    return subprocess.run([PY, TOOL, *args, "--mvrp", MVRP], capture_output=True, text=True,
                          env=dict(os.environ, MPLBACKEND="Agg"))


def read(d, name):
    im = cv2.imread(os.path.join(d, name + ".png"), cv2.IMREAD_COLOR)
    assert im is not None, os.path.join(d, name)
    return im.astype(np.float64)


def labels(d, name):
    with open(os.path.join(d, name + ".json")) as f:
        return json.load(f)


def centroids(img, background, lab, radius=6):
    """Per visible beacon, the centroid of the beacon's light (the frame minus the same frame
    rendered without beacons, V channel) in a window around its label, minus the label."""
    v = np.maximum((img - background).max(axis=2), 0.0)
    out = []
    for b in lab["beacons"]:
        if not b["visible"]:
            continue
        x0, y0 = int(round(b["u"])), int(round(b["v"]))
        w = v[y0 - radius:y0 + radius + 1, x0 - radius:x0 + radius + 1]
        yy, xx = np.mgrid[y0 - radius:y0 + radius + 1, x0 - radius:x0 + radius + 1]
        out.append(((w * xx).sum() / w.sum() - b["u"], (w * yy).sum() / w.sum() - b["v"]))
    return np.array(out)


class PsfFrames(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="mvrp_psf_")
        cls.native = os.path.join(cls.tmp, "native")
        cls.native_bg = os.path.join(cls.tmp, "native_bg")
        for out, sets in ((cls.native, []), (cls.native_bg, ["--set", "render.draw_beacons=false"])):
            r = subprocess.run([MVRP, "render", SCENE, "--all", "--labels", "--out", out, *sets],
                               capture_output=True, text=True)
            assert r.returncode == 0, r.stderr
        cls.delta = os.path.join(cls.tmp, "delta")
        cls.delta_bg = os.path.join(cls.tmp, "delta_bg")
        cls.moffat = os.path.join(cls.tmp, "moffat")
        cls.moffat_bg = os.path.join(cls.tmp, "moffat_bg")
        runs = [(cls.delta, ["--psf", "gaussian", "--psf-width", "0"]),
                (cls.delta_bg, ["--psf", "gaussian", "--psf-width", "0",
                                "--set", "render.draw_beacons=false"]),
                (cls.moffat, ["--psf", "moffat", "--psf-width", "4"]),
                (cls.moffat_bg, ["--psf", "moffat", "--psf-width", "4",
                                 "--set", "render.draw_beacons=false"])]
        for out, extra in runs:
            r = tool(SCENE, "--frames", FRAMES, "--out", out, *extra)
            assert r.returncode == 0, r.stderr

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_outputs_are_native_with_truth(self):
        self.assertEqual(sorted(n for n in os.listdir(self.delta) if n.endswith(".png")),
                         [n + ".png" for n in NAMES])
        for n in NAMES:
            self.assertEqual(read(self.delta, n).shape, (384, 512, 3))
            self.assertEqual(labels(self.delta, n), labels(self.native, n))
        with open(os.path.join(self.delta, "truth.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        self.assertEqual([float(r["y"]) for r in rows], [80.0, 62.5, 45.0])
        with open(os.path.join(self.delta, "visibility.csv"), newline="") as f:
            self.assertEqual(sorted({int(r["frame"]) for r in csv.DictReader(f)}), [0, 1, 2])

    def test_without_psf_the_downsampled_frame_is_the_native_render(self):
        kernel = np.ones((5, 5), np.uint8)
        for n in NAMES:
            a, b = read(self.delta, n), read(self.native, n)
            # Away from edges (either image's 5x5 range above 4 DN) and from the beacons.
            flat = np.ones(a.shape[:2], bool)
            for im in (a, b):
                g = cv2.morphologyEx(im.max(axis=2).astype(np.uint8), cv2.MORPH_GRADIENT, kernel)
                flat &= g <= 4
            yy, xx = np.mgrid[0:a.shape[0], 0:a.shape[1]]
            for bc in labels(self.native, n)["beacons"]:
                flat &= np.hypot(xx - bc["u"], yy - bc["v"]) > 10
            self.assertGreater(flat.mean(), 0.85, n)
            d = np.abs(a - b).max(axis=2)[flat]
            self.assertLessEqual(d.max(), 4.0, n)
            self.assertLess(d.mean(), 0.1, n)
            # The light's centroids on the native labels' projections.
            e = centroids(a, read(self.delta_bg, n), labels(self.native, n))
            self.assertEqual(len(e), 7, n)
            self.assertLess(np.abs(e).max(), 0.1, (n, e))
            # and at least as close as the native render's own.
            e_native = centroids(b, read(self.native_bg, n), labels(self.native, n))
            self.assertLess(np.abs(e).max(), np.abs(e_native).max() + 0.05, n)

    def test_wide_moffat_lowers_the_peak_and_keeps_the_flux(self):
        for n in NAMES:
            a, m = read(self.delta, n), read(self.moffat, n)
            # The beacons' light alone: each frame minus its twin rendered without beacons (the
            # paper scene's sensor is linear, gamma 1, and noise-free).
            light_a, light_m = a - read(self.delta_bg, n), m - read(self.moffat_bg, n)
            for b in labels(self.native, n)["beacons"]:
                if not b["visible"]:
                    continue
                x0, y0, r = int(round(b["u"])), int(round(b["v"])), 3
                peak_a = a.max(axis=2)[y0 - r:y0 + r + 1, x0 - r:x0 + r + 1].max()
                peak_m = m.max(axis=2)[y0 - r:y0 + r + 1, x0 - r:x0 + r + 1].max()
                self.assertLess(peak_m, peak_a - 20, (n, b["id"]))
            # The flux of the nose beacon (0, the most isolated), all channels, over a window
            # holding 99.4 % of a Moffat of FWHM 4 px (radius 20 px).
            b = labels(self.native, n)["beacons"][0]
            x0, y0, r = int(round(b["u"])), int(round(b["v"])), 20
            win = (slice(y0 - r, y0 + r + 1), slice(x0 - r, x0 + r + 1))
            flux_a, flux_m = light_a[win].sum(), light_m[win].sum()
            self.assertGreater(flux_a, 1000, n)
            self.assertLess(abs(flux_m - flux_a), 0.02 * flux_a, (n, flux_a, flux_m))

    def test_deterministic(self):
        again = os.path.join(self.tmp, "moffat_again")
        r = tool(SCENE, "--frames", FRAMES, "--out", again, "--psf", "moffat", "--psf-width", "4")
        self.assertEqual(r.returncode, 0, r.stderr)
        for n in sorted(os.listdir(self.moffat)):
            with open(os.path.join(self.moffat, n), "rb") as f1, \
                    open(os.path.join(again, n), "rb") as f2:
                self.assertEqual(f1.read(), f2.read(), n)

    def test_noise_is_seeded(self):
        outs = []
        for seed in ("3", "3", "4"):
            out = os.path.join(self.tmp, f"noise_{len(outs)}")
            r = tool(SCENE, "--frames", "35", "--out", out, "--psf", "airy", "--psf-width", "1.5",
                     "--noise-sigma", "2", "--seed", seed)
            self.assertEqual(r.returncode, 0, r.stderr)
            outs.append(read(out, "frame_0035"))
        self.assertTrue(np.array_equal(outs[0], outs[1]))
        self.assertFalse(np.array_equal(outs[0], outs[2]))
        self.assertAlmostEqual(float(np.std(outs[0] - outs[2])), 2 * np.sqrt(2), delta=0.3)

    def test_bad_arguments_are_one_line_and_exit_2(self):
        out = os.path.join(self.tmp, "bad")
        cases = [(["--psf", "lorentz"], "--psf lorentz"),
                 (["--psf", "moffat", "--psf-width", "-1"], "--psf-width"),
                 (["--psf", "moffat", "--psf-width", "nan"], "--psf-width"),
                 (["--psf", "moffat", "--psf-width", "wide"], "--psf-width"),
                 (["--psf", "moffat", "--oversample", "0"], "--oversample"),
                 (["--psf", "moffat", "--frames", "0:71"], "--frames"),
                 (["--psf", "moffat", "--set", "estimator.t1_px=-3"], "t1_px"),
                 (["--psf", "moffat", "--out", self.delta], "--force")]
        for extra, word in cases:
            r = tool(SCENE, "--out", out, *extra)
            self.assertEqual(r.returncode, 2, (extra, r.stderr))
            self.assertEqual(len(r.stderr.strip().splitlines()), 1, (extra, r.stderr))
            self.assertIn(word, r.stderr, extra)
        r = tool(os.path.join(self.tmp, "no_such_scene.yaml"), "--psf", "moffat", "--out", out)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
        self.assertIn("no_such_scene.yaml", r.stderr)
        self.assertFalse(os.path.exists(out))
        self.assertEqual([n for n in os.listdir(self.tmp) if ".partial-" in n], [])

    def test_mvrp_run_scores_the_frames(self):
        out = os.path.join(self.tmp, "run")
        r = subprocess.run([MVRP, "run", SCENE, "--images", self.moffat, "--calibration",
                            os.path.join(self.moffat, "camera.yaml"), "--truth",
                            os.path.join(self.moffat, "truth.csv"), "--visibility",
                            os.path.join(self.moffat, "visibility.csv"), "--detectors",
                            "harris+fit,fast+fit,susan+fit", "--out", out, "--no-plots"],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("3 frames (0 skipped)", r.stderr)
        with open(os.path.join(out, "summary.csv"), newline="") as f:
            rows = [x for x in csv.DictReader(f) if x["estimator"] == "mvrp"]
        self.assertEqual({x["detector"] for x in rows}, {"harris+fit", "fast+fit", "susan+fit"})


if __name__ == "__main__":
    unittest.main()
