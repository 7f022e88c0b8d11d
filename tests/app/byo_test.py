#!/usr/bin/env python3
"""Issue 14 (bring your own detector and frames) through the real command line: training labels,
`mvrp estimate` on an external detector's points, `mvrp compare`, `mvrp run` on recorded frames.
Each path is checked on frames the harness renders, against the sweep on the same frames.

    /usr/bin/python3 tests/app/byo_test.py MVRP_EXE
"""
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MVRP = os.path.abspath(sys.argv.pop(1)) if len(sys.argv) > 1 else os.path.join(ROOT, "build", "app", "mvrp")
PY = "/usr/bin/python3"
SCENE = os.path.join(ROOT, "scenes", "paper.yaml")
N = 12  # frames 0..N-1 of the paper scene (a quick, still varied stretch)
ENV = dict(os.environ, MPLBACKEND="Agg")


def mvrp(*args, **kw):
    return subprocess.run([MVRP, *args], capture_output=True, text=True, env=ENV, **kw)


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def without_timings(rows):
    return [{k: v for k, v in r.items() if not k.startswith("t_")} for r in rows]


class Byo(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="mvrp_byo_")
        cls.frames = os.path.join(cls.tmp, "frames")
        r = mvrp("render", SCENE, "--all", "--labels", "--out", cls.frames)
        assert r.returncode == 0, r.stderr
        cls.sweep = os.path.join(cls.tmp, "sweep")
        r = mvrp("sweep", SCENE, "--out", cls.sweep, "--frames", f"0:{N - 1}", "--detectors",
                 "harris,fast", "--quiet", "--no-plots")
        assert r.returncode == 0, r.stderr

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def path(self, *names):
        return os.path.join(self.tmp, *names)

    # Part 4: labels.
    def test_labels_agree_with_truth_csv_and_reproject(self):
        truth = read_csv(os.path.join(self.frames, "truth.csv"))
        with open(os.path.join(self.frames, "camera.json")) as f:
            cam = json.load(f)
        self.assertEqual((cam["width"], cam["height"]), (cam["Nu"], cam["Nv"]))
        K = cam["camera_matrix"]
        n_frames = len({r["frame"] for r in truth})
        self.assertEqual(n_frames, 71)
        for f in (0, 35, 70):
            with open(os.path.join(self.frames, f"frame_{f:04d}.json")) as fp:
                label = json.load(fp)
            self.assertEqual(label["frame"], f)
            self.assertTrue(os.path.isfile(os.path.join(self.frames, label["image"])))
            w, x, y, z = label["q_camera_from_tanker"]
            R = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                 [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                 [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
            t = label["t_camera_from_tanker"]
            rows = [r for r in truth if int(r["frame"]) == f]
            self.assertEqual(len(rows), len(label["beacons"]))
            for b, r in zip(label["beacons"], rows):
                self.assertAlmostEqual(b["u"], float(r["u"]), places=3)
                self.assertAlmostEqual(b["v"], float(r["v"]), places=3)
                self.assertEqual(b["visible"], r["visible"] == "1")
                # The label's own camera pose and K project the beacon onto its pixel truth.
                p = cam["beacons_tanker"][b["id"]]
                pc = [sum(R[i][j] * p[j] for j in range(3)) + t[i] for i in range(3)]
                self.assertAlmostEqual(pc[2], b["depth"], places=3)
                u = K[0][0] * pc[0] / pc[2] + K[0][2]
                v = K[1][1] * pc[1] / pc[2] + K[1][2]
                self.assertLess(math.hypot(u - b["u"], v - b["v"]), 1e-3, (f, b))

    # Part 1: mvrp estimate, the README's tutorial (a Python SimpleBlobDetector).
    def test_estimate_on_an_external_python_detector_writes_a_sweep_directory(self):
        pts = self.path("blob.csv")
        r = subprocess.run([PY, os.path.join(ROOT, "scripts", "blob_detector.py"), self.frames,
                            "--out", pts], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        out = self.path("est")
        r = mvrp("estimate", SCENE, "--points", pts, "--detector", "blob", "--visibility",
                 os.path.join(self.frames, "truth.csv"), "--frames", f"0:{N - 1}", "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        for name in ("frames.csv", "summary.csv", "summary.md", "truth.csv", "scene.json",
                     "errors.png", "trajectory_blob.tum", "trajectory_blob_solvepnp.tum",
                     "trajectory_truth.tum", ".mvrp-result"):
            self.assertTrue(os.path.isfile(os.path.join(out, name)), name)
        rows = read_csv(os.path.join(out, "frames.csv"))
        self.assertEqual(len(rows), 2 * N)
        self.assertEqual({r["detector"] for r in rows}, {"blob"})
        sweep_rows = read_csv(os.path.join(self.sweep, "frames.csv"))
        # The truth columns and counts of visible beacons are the sweep's.
        for a, b in zip(rows[::2], sweep_rows[::4]):
            self.assertEqual([a[k] for k in ("frame", "x", "y", "z", "n_visible")],
                             [b[k] for k in ("frame", "x", "y", "z", "n_visible")])
        with open(os.path.join(out, "truth.csv")) as f, open(os.path.join(self.sweep, "truth.csv")) as g:
            self.assertEqual(f.read(), g.read())

    def test_estimate_bad_points_are_one_located_line_and_nothing_written(self):
        pts = self.path("bad.csv")
        with open(pts, "w") as f:
            f.write("frame,u,v\n0,1,2\n1,2,x\n")
        out = self.path("est_bad")
        r = mvrp("estimate", SCENE, "--points", pts, "--detector", "b", "--out", out)
        self.assertEqual(r.returncode, 2)
        self.assertEqual(r.stderr, f"mvrp estimate: {pts}:3:5: v: expected a finite number, got 'x'\n")
        self.assertFalse(os.path.exists(out))
        r = mvrp("estimate", SCENE, "--points", pts, "--detector", "a/b", "--out", out)
        self.assertEqual(r.returncode, 2)
        self.assertIn("--detector:", r.stderr)
        self.assertEqual(len(r.stderr.splitlines()), 1)
        self.assertFalse(os.path.exists(out))

    # Part 5: mvrp compare.
    def edited_copy(self, name, edit):
        """A copy of the sweep with summary.csv rows passed through edit(row) (None drops it)."""
        d = self.path(name)
        shutil.copytree(self.sweep, d)
        rows = read_csv(os.path.join(d, "summary.csv"))
        with open(os.path.join(d, "summary.csv")) as f:
            header = f.readline().strip().split(",")
        with open(os.path.join(d, "summary.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, header, lineterminator="\n")
            w.writeheader()
            for r in rows:
                r = edit(dict(r))
                if r is not None:
                    w.writerow(r)
        return d

    def test_compare_passes_on_itself_and_fails_on_a_worse_metric(self):
        r = mvrp("compare", self.sweep, self.sweep)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("0 of", r.stdout.splitlines()[0])

        def worse(row):
            if row["detector"] == "fast" and row["estimator"] == "mvrp":
                row["e_y"] = f"{float(row['e_y']) * 1.2 + 0.01:.5f}"   # beyond 0.002 + 5 %
                row["e_z"] = f"{float(row['e_z']) * 1.01:.5f}"          # within
            return row
        new = self.edited_copy("cmp_worse", worse)
        r = mvrp("compare", self.sweep, new)
        self.assertEqual(r.returncode, 1, r.stderr)
        bad = [l for l in r.stdout.splitlines() if "❌" in l and l.startswith("|")]
        self.assertTrue(bad)
        self.assertTrue(all(l.startswith("| fast | mvrp | e_y |") for l in bad), bad)
        # A tolerance file can open it up again.
        tol = self.path("tol.csv")
        with open(tol, "w") as f:
            f.write("detector,estimator,metric,abs,rel,better\nfast,*,e_y,0.5,0,lower\n")
        r = mvrp("compare", self.sweep, new, "--tolerances", tol)
        self.assertEqual(r.returncode, 0, r.stdout)
        with open(tol, "w") as f:
            f.write("detector,estimator,metric,abs,rel\n*,*,e_y,off,0\n")
        self.assertEqual(mvrp("compare", self.sweep, new, "--tolerances", tol).returncode, 0)

    def test_compare_a_missing_detector_is_worse_and_bad_input_exits_2(self):
        new = self.edited_copy("cmp_missing", lambda r: None if r["detector"] == "harris" else r)
        r = mvrp("compare", self.sweep, new)
        self.assertEqual(r.returncode, 1)
        self.assertIn("| harris | mvrp | e_y |", r.stdout)
        self.assertIn("missing in NEW", r.stdout)
        tol = self.path("bad_tol.csv")
        with open(tol, "w") as f:
            f.write("detector,estimator,metric,abs,rel\n*,*,e_y,lots,0\n")
        r = mvrp("compare", self.sweep, self.sweep, "--tolerances", tol)
        self.assertEqual((r.returncode, r.stdout), (2, ""))
        self.assertEqual(r.stderr, f"mvrp compare: {tol}:2:9: abs: expected a non-negative number "
                                   "or off, got 'lots'\n")
        r = mvrp("compare", self.sweep, self.path("nowhere"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("nowhere/summary.csv: cannot read", r.stderr)

    # Part 2: mvrp run on recorded frames (the rendered frames, treated as recorded).
    def recorded(self, name, ext=".png"):
        """Frames 0..N-1 of the render in a folder of their own (as PNG or JPEG)."""
        import cv2
        d = self.path(name)
        os.makedirs(d)
        for f in range(N):
            src = os.path.join(self.frames, f"frame_{f:04d}.png")
            if ext == ".png":
                shutil.copy(src, d)
            else:
                cv2.imwrite(os.path.join(d, f"frame_{f:04d}{ext}"), cv2.imread(src),
                            [cv2.IMWRITE_JPEG_QUALITY, 95])
        return d

    def opencv_calibration(self, distortion=(0, 0, 0, 0, 0)):
        import cv2
        import numpy as np
        with open(os.path.join(self.frames, "camera.json")) as f:
            cam = json.load(f)
        path = self.path("calib_opencv.yaml")
        fs = cv2.FileStorage(path, cv2.FILE_STORAGE_WRITE)
        fs.write("image_width", cam["width"])
        fs.write("image_height", cam["height"])
        fs.write("camera_matrix", np.array(cam["camera_matrix"], dtype=np.float64))
        fs.write("distortion_coefficients", np.array([distortion], dtype=np.float64))
        fs.release()
        return path

    def ros_calibration(self):
        with open(os.path.join(self.frames, "camera.json")) as f:
            cam = json.load(f)
        k = [v for row in cam["camera_matrix"] for v in row]
        path = self.path("calib_ros.yaml")
        with open(path, "w") as f:
            f.write(f"image_width: {cam['width']}\nimage_height: {cam['height']}\n"
                    f"camera_name: harness\ncamera_matrix:\n  rows: 3\n  cols: 3\n"
                    f"  data: [{', '.join(repr(float(v)) for v in k)}]\n"
                    "distortion_model: plumb_bob\ndistortion_coefficients:\n  rows: 1\n"
                    "  cols: 5\n  data: [0, 0, 0, 0, 0]\n")
        return path

    def truth_csv(self):
        scene = json.loads(mvrp("scene", SCENE).stdout)
        path = self.path("truth_poses.csv")
        with open(path, "w") as f:
            f.write("x,y,z,psi,theta,phi\n")
            for p in scene["trajectory"][:N]:
                f.write(",".join(repr(float(v)) for v in p) + "\n")
        return path

    def summary_without_timings(self, d):
        return without_timings(read_csv(os.path.join(d, "summary.csv")))

    def test_run_on_rendered_frames_gives_the_sweeps_table(self):
        # With the render's own camera.yaml, and with one written by Python's cv2.FileStorage.
        out = self.path("run_png_own")
        r = mvrp("run", SCENE, "--images", self.recorded("rec_own"), "--calibration",
                 os.path.join(self.frames, "camera.yaml"), "--truth", self.truth_csv(),
                 "--visibility", os.path.join(self.frames, "truth.csv"), "--detectors",
                 "harris,fast", "--out", out, "--no-plots")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(self.summary_without_timings(out), self.summary_without_timings(self.sweep))
        out = self.path("run_png")
        r = mvrp("run", SCENE, "--images", self.recorded("rec_png"), "--calibration",
                 self.opencv_calibration(), "--truth", self.truth_csv(), "--visibility",
                 os.path.join(self.frames, "truth.csv"), "--detectors", "harris,fast", "--out", out,
                 "--no-plots")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(without_timings(read_csv(os.path.join(out, "frames.csv"))),
                         without_timings(read_csv(os.path.join(self.sweep, "frames.csv"))))
        self.assertEqual(self.summary_without_timings(out), self.summary_without_timings(self.sweep))
        with open(os.path.join(out, "truth.csv")) as f, open(os.path.join(self.sweep, "truth.csv")) as g:
            self.assertEqual(f.read(), g.read())
        for name in ("trajectory_harris.tum", "trajectory_fast_solvepnp.tum", "inputs.csv"):
            self.assertTrue(os.path.isfile(os.path.join(out, name)), name)

    def test_run_with_ros_camera_info_and_tum_truth_matches_to_the_tum_precision(self):
        out = self.path("run_ros")
        r = mvrp("run", "--scene", SCENE, "--images", self.recorded("rec_ros"), "--calibration",
                 self.ros_calibration(), "--truth", os.path.join(self.sweep, "trajectory_truth.tum"),
                 "--visibility", os.path.join(self.frames, "truth.csv"), "--detectors",
                 "harris,fast", "--out", out, "--no-plots")
        self.assertEqual(r.returncode, 0, r.stderr)
        got, want = (read_csv(os.path.join(d, "frames.csv")) for d in (out, self.sweep))
        self.assertEqual(len(got), len(want))
        for a, b in zip(got, want):
            self.assertEqual((a["frame"], a["detector"], a["status"], a["n_matched"]),
                             (b["frame"], b["detector"], b["status"], b["n_matched"]))
            for k in ("x_est", "y_est", "z_est", "psi_est", "theta_est", "phi_est"):
                self.assertAlmostEqual(float(a[k]), float(b[k]), delta=1e-4)

    def test_run_undistorts_the_points_of_a_distorted_camera(self):
        """Frames warped through a plumb_bob lens: with its coefficients the estimate is far
        closer to the truth than when the same frames are taken as pinhole images."""
        import cv2
        import numpy as np
        with open(os.path.join(self.frames, "camera.json")) as f:
            cam = json.load(f)
        K = np.array(cam["camera_matrix"], dtype=np.float64)
        D = np.array([-0.12, 0.03, 0.0005, -0.0005, 0.0])
        W, H = cam["width"], cam["height"]
        u, v = np.meshgrid(np.arange(W, dtype=np.float64), np.arange(H, dtype=np.float64))
        grid = np.stack([u.ravel(), v.ravel()], axis=1).reshape(-1, 1, 2)
        crit = (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 100, 1e-10)
        src = cv2.undistortPointsIter(grid, K, D, None, K, crit).reshape(H, W, 2).astype(np.float32)
        d = self.path("rec_distorted")
        os.makedirs(d)
        for f in range(N):
            img = cv2.imread(os.path.join(self.frames, f"frame_{f:04d}.png"))
            cv2.imwrite(os.path.join(d, f"frame_{f:04d}.png"),
                        cv2.remap(img, src[..., 0], src[..., 1], cv2.INTER_LINEAR,
                                  borderMode=cv2.BORDER_REPLICATE))
        errors = {}
        for name, dist in (("lens", D), ("pinhole", np.zeros(5))):
            cal = self.path(f"calib_{name}.yaml")
            fs = cv2.FileStorage(cal, cv2.FILE_STORAGE_WRITE)
            fs.write("image_width", W)
            fs.write("image_height", H)
            fs.write("camera_matrix", K)
            fs.write("distortion_coefficients", dist.reshape(1, 5))
            fs.release()
            out = self.path(f"run_{name}")
            r = mvrp("run", SCENE, "--images", d, "--calibration", cal, "--truth", self.truth_csv(),
                     "--detectors", "harris", "--out", out, "--no-plots")
            self.assertEqual(r.returncode, 0, r.stderr)
            row = [r for r in read_csv(os.path.join(out, "summary.csv")) if r["estimator"] == "mvrp"][0]
            errors[name] = math.hypot(float(row["e_y"]), float(row["e_z"]))
        sweep = [r for r in read_csv(os.path.join(self.sweep, "summary.csv"))
                 if r["detector"] == "harris" and r["estimator"] == "mvrp"][0]
        reference = math.hypot(float(sweep["e_y"]), float(sweep["e_z"]))
        self.assertLess(abs(errors["lens"] - reference), 0.5 * abs(errors["pinhole"] - reference),
                        (errors, reference))

    def test_run_reports_bad_frames_by_name_and_goes_on(self):
        import cv2
        d = self.recorded("rec_bad")
        with open(os.path.join(d, "frame_0003.png"), "wb") as f:
            f.write(b"\x89PNG broken")
        img = cv2.imread(os.path.join(d, "frame_0005.png"))
        cv2.imwrite(os.path.join(d, "frame_0005.png"), cv2.resize(img, (256, 192)))
        out = self.path("run_bad")
        r = mvrp("run", SCENE, "--images", d, "--calibration", self.opencv_calibration(), "--truth",
                 self.truth_csv(), "--detectors", "harris", "--out", out, "--no-plots")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("skipped frame 3 (frame_0003.png): cannot read", r.stderr)
        self.assertIn("skipped frame 5 (frame_0005.png): 256x192 pixels, expected 512x384", r.stderr)
        inputs = read_csv(os.path.join(out, "inputs.csv"))
        self.assertEqual([i["read"] for i in inputs].count("0"), 2)
        frames = {r["frame"] for r in read_csv(os.path.join(out, "frames.csv"))}
        self.assertEqual(frames, {str(f) for f in range(N) if f not in (3, 5)})

    def test_run_without_truth_writes_estimates_and_statuses(self):
        out = self.path("run_notruth")
        r = mvrp("run", SCENE, "--images", self.recorded("rec_jpg", ".jpg"), "--calibration",
                 self.ros_calibration(), "--prior", "0,80,60,0,0,0", "--detectors", "harris",
                 "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        rows = read_csv(os.path.join(out, "estimates.csv"))
        self.assertEqual(len(rows), 2 * N)
        self.assertNotIn("x", rows[0])
        self.assertNotIn("n_miss", rows[0])
        self.assertIn("status", rows[0])
        self.assertFalse(os.path.exists(os.path.join(out, "summary.csv")))
        # Without --prior nor --truth: acquisition from the first frame's detections (issue 19).
        out2 = self.path("run_noprior")
        r = mvrp("run", SCENE, "--images", self.recorded("rec_noprior"), "--calibration",
                 self.ros_calibration(), "--detectors", "harris+fit", "--out", out2)
        self.assertEqual(r.returncode, 0, r.stderr)
        rows = [x for x in read_csv(os.path.join(out2, "estimates.csv")) if x["estimator"] == "mvrp"]
        self.assertEqual(rows[0]["acquisition"], "acquired")
        self.assertIn(rows[0]["status"], ("ok", "unavailable"))
        # The same frames from the truth-noise prior give the same pose to the estimator's noise.
        self.assertAlmostEqual(float(rows[0]["y_est"]), 80.0, delta=0.5)

    def test_run_on_a_video(self):
        import cv2
        video = self.path("flight.avi")
        w = cv2.VideoWriter(video, cv2.VideoWriter_fourcc(*"MJPG"), 10, (512, 384))
        for f in range(N):
            w.write(cv2.imread(os.path.join(self.frames, f"frame_{f:04d}.png")))
        w.release()
        out = self.path("run_video")
        r = mvrp("run", SCENE, "--video", video, "--calibration", self.opencv_calibration(),
                 "--truth", self.truth_csv(), "--detectors", "harris", "--out", out, "--no-plots")
        self.assertEqual(r.returncode, 0, r.stderr)
        inputs = read_csv(os.path.join(out, "inputs.csv"))
        self.assertEqual([i["image"] for i in inputs], [f"flight.avi#{f}" for f in range(N)])

    def test_run_bad_calibration_is_one_located_line(self):
        bad = self.path("calib_bad.yaml")
        with open(self.ros_calibration()) as f:
            text = f.read().replace("plumb_bob", "fisheye")
        with open(bad, "w") as f:
            f.write(text)
        out = self.path("run_badcal")
        r = mvrp("run", SCENE, "--images", self.frames, "--calibration", bad, "--truth",
                 self.truth_csv(), "--out", out)
        self.assertEqual(r.returncode, 2)
        self.assertEqual(r.stderr, f"mvrp run: {bad}:8:19: distortion_model: expected plumb_bob or "
                                   "rational_polynomial, got 'fisheye'\n")
        self.assertFalse(os.path.exists(out))
        # 12 truth poses for the 71 frames of the render.
        r = mvrp("run", SCENE, "--images", self.frames, "--calibration", self.ros_calibration(),
                 "--truth", self.truth_csv(), "--out", out)
        self.assertEqual(r.returncode, 2)
        self.assertIn(f"12 poses for 71 frames", r.stderr)


if __name__ == "__main__":
    unittest.main(verbosity=2)
