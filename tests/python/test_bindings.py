"""`import mvrp` (issue 14 part 3): the bindings give what the CLI gives on the same scene.

    PYTHONPATH=build/python MVRP_EXE=build/app/mvrp /usr/bin/python3 -m pytest tests/python
"""
import csv
import json
import os
import subprocess
import tempfile

import cv2
import numpy as np
import pytest

import mvrp

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EXE = os.environ.get("MVRP_EXE", os.path.join(ROOT, "build", "app", "mvrp"))
SCENE = os.path.join(ROOT, "scenes", "paper.yaml")


@pytest.fixture(scope="module")
def scene():
    return mvrp.load_scene(SCENE)


def cli(*args):
    r = subprocess.run([EXE, *args], capture_output=True, text=True, check=True,
                       env=dict(os.environ, MPLBACKEND="Agg"))
    return r.stdout


def test_load_scene_matches_mvrp_scene(scene):
    j = json.loads(cli("scene", SCENE))
    assert (scene.name, scene.width, scene.height) == (j["name"], j["camera"]["width"],
                                                        j["camera"]["height"])
    assert scene.K[0, 0] == pytest.approx(j["camera"]["fx"], abs=1e-6)
    assert scene.trajectory.shape == (len(j["trajectory"]), 6)
    assert np.allclose(scene.trajectory, np.array(j["trajectory"]), atol=1e-9)
    assert scene.beacons.shape == (len(j["beacons"]), 3)
    with pytest.raises(ValueError, match="estimator.t1_px"):
        mvrp.load_scene(SCENE, ["estimator.t1_px=-1"])


def test_render_gives_the_cli_s_image_and_truth(scene, tmp_path):
    image, truth = mvrp.render(scene, 35)
    assert image.shape == (scene.height, scene.width, 3) and image.dtype == np.uint8
    assert not image.flags["OWNDATA"]  # a view of the renderer's buffer, not a copy
    png = tmp_path / "f.png"
    cli("render", SCENE, "--frame", "35", "--out", str(png))
    assert np.array_equal(image, cv2.cvtColor(cv2.imread(str(png)), cv2.COLOR_BGR2RGB))
    rows = [r for r in csv.DictReader(cli("truth", SCENE).splitlines()) if r["frame"] == "35"]
    assert np.allclose(truth["uv"], [[float(r["u"]), float(r["v"])] for r in rows], atol=1e-4)
    assert list(truth["in_view"]) == [r["in_view"] == "1" for r in rows]
    with pytest.raises(IndexError):
        mvrp.render(scene, len(scene))


def test_detect_and_estimate_reproduce_the_sweep_s_first_frame(scene, tmp_path):
    out = tmp_path / "sweep"
    cli("sweep", SCENE, "--out", str(out), "--frames", "0", "--detectors", "harris", "--quiet",
        "--no-plots")
    with open(out / "frames.csv") as f:
        rows = {r["estimator"]: r for r in csv.DictReader(f)}
    image, _ = mvrp.render(scene, 0)
    points, cov = mvrp.detect("harris", mvrp.v_channel(image), scene.detector_options("harris"),
                              with_covariance=True)
    assert points.shape == (int(rows["mvrp"]["n_extracted"]), 2)
    assert cov.shape == (len(points), 2, 2) and (cov[:, 0, 0] > 0).all()
    with pytest.raises(ValueError, match="covariances"):
        mvrp.estimate(scene, points, scene.prior(0), covariances=cov[:-1])
    for estimator in ("mvrp", "solvepnp"):
        r = mvrp.estimate(scene, points, scene.prior(0), estimator=estimator, covariances=cov)
        want = rows[estimator]
        assert r["status"] == want["status"]
        assert r["n_matched"] == int(want["n_matched"])
        assert r["pairs"].shape == (r["n_matched"], 2)
        got = r["pose"]
        for i, k in enumerate(("x_est", "y_est", "z_est", "psi_est", "theta_est", "phi_est")):
            assert got[i] == pytest.approx(float(want[k]), abs=1.5e-6), k


def test_detect_takes_any_layout_and_reports_bad_input(scene):
    image, _ = mvrp.render(scene, 10)
    v = mvrp.v_channel(image)
    a = mvrp.detect("fast", v)
    strided = np.zeros((v.shape[0], v.shape[1] * 2), np.uint8)
    strided[:, ::2] = v
    b = mvrp.detect("fast", strided[:, ::2])  # not contiguous: converted, same points
    assert np.array_equal(a, b)
    pts, response = mvrp.detect("fast", v, with_response=True)
    assert len(response) == len(pts) and np.all(np.diff(response) <= 0)  # strongest first
    with pytest.raises(ValueError, match="treshold"):
        mvrp.detect("fast", v, {"treshold": 3})
    with pytest.raises(ValueError, match="unknown|expected a detector name"):
        mvrp.detect("nope", v)
    with pytest.raises(ValueError, match="6 values"):
        mvrp.estimate(scene, a, [0, 80, 60])
    assert mvrp.estimate(scene, a[:2], scene.prior(0))["status"] == "lost"


def test_frames_and_chain_reproduce_the_sweep(scene, tmp_path):
    out = tmp_path / "sweep"
    cli("sweep", SCENE, "--out", str(out), "--frames", "0:2", "--detectors", "harris", "--quiet",
        "--no-plots")
    with open(out / "frames.csv") as f:
        rows = {int(r["frame"]): r for r in csv.DictReader(f) if r["estimator"] == "mvrp"}
    assert sorted(rows) == [0, 1, 2]
    chain = mvrp.Chain(scene, "harris")  # from scene.prior(0), as the sweep from frame 0
    frames = mvrp.frames(scene, [0, 1, 2])
    assert len(frames) == 3
    seen = []
    for f in frames:
        seen.append(f["frame"])
        image, truth = mvrp.render(scene, f["frame"])
        assert f["image"].shape == (scene.height, scene.width, 3) and f["image"].dtype == np.uint8
        assert np.array_equal(f["image"], image)
        assert np.array_equal(f["v"], mvrp.v_channel(image))
        assert f["truth"]["frame"] == truth["frame"] == f["frame"]
        for k in ("pose", "uv", "depth", "in_view", "visible"):
            assert np.array_equal(f["truth"][k], truth[k]), k
        r = chain.step(f)
        want = rows[f["frame"]]
        assert r["status"] == want["status"]
        assert r["n_extracted"] == int(want["n_extracted"])
        assert r["n_matched"] == int(want["n_matched"])
        for i, k in enumerate(("x_est", "y_est", "z_est", "psi_est", "theta_est", "phi_est")):
            assert r["pose"][i] == pytest.approx(float(want[k]), abs=1.5e-6), k
    assert seen == [0, 1, 2]


def test_a_chain_without_a_prior_acquires_as_the_sweep_does(tmp_path):
    cold = os.path.join(ROOT, "scenes", "cold_start.yaml")
    out = tmp_path / "sweep"
    cli("sweep", cold, "--out", str(out), "--frames", "0:1", "--detectors", "harris+fit",
        "--quiet", "--no-plots")
    with open(out / "frames.csv") as f:
        rows = {int(r["frame"]): r for r in csv.DictReader(f) if r["estimator"] == "mvrp"}
    s = mvrp.load_scene(cold)
    assert s.prior(0) is None  # prior.source: none
    chain = mvrp.Chain(s, "harris+fit")
    for f in mvrp.frames(s, [0, 1]):
        r = chain.step(f)
        want = rows[f["frame"]]
        assert r["status"] == want["status"]
        assert r["acquisition"] == want["acquisition"]
        assert r["acq_hypotheses"] == int(want["acq_hypotheses"])
        for i, k in enumerate(("x_est", "y_est", "z_est", "psi_est", "theta_est", "phi_est")):
            assert r["pose"][i] == pytest.approx(float(want[k]), abs=1.5e-6), k
    assert rows[0]["acquisition"] == "acquired" and rows[0]["status"] == "ok"


def test_frames_own_their_buffers_and_report_bad_frames(scene):
    a, b = list(mvrp.frames(scene, "3:4", v_channel=False))
    assert "v" not in a and (a["frame"], b["frame"]) == (3, 4)
    assert a["time_s"] == pytest.approx(3 * b["time_s"] / 4)
    assert not np.array_equal(a["image"], b["image"])  # frame 3 not overwritten by frame 4
    assert np.array_equal(a["image"], mvrp.render(scene, 3)[0])
    image, _ = mvrp.render(scene, 5)
    mvrp.render(scene, 6)
    assert np.array_equal(image, mvrp.render(scene, 5)[0])  # render's array is its own too
    with pytest.raises(IndexError, match="frame -1"):
        mvrp.frames(scene, [0, -1])
    with pytest.raises(IndexError, match=f"frame {len(scene)}"):
        mvrp.frames(scene, [len(scene)])
    with pytest.raises(ValueError, match="empty"):
        mvrp.frames(scene, [])
    with pytest.raises(ValueError, match="out of range"):
        mvrp.frames(scene, f"0:{len(scene)}")
    with pytest.raises(ValueError, match="unknown|expected a detector name"):
        mvrp.Chain(scene, "nope")
    with pytest.raises(ValueError, match="6 values"):
        mvrp.Chain(scene, "harris", [0, 80, 60])
    with pytest.raises(ValueError, match="v or image"):
        mvrp.Chain(scene, "harris").step({"frame": 0})


def _render_in_child(scene_path, frame, fresh):
    s = mvrp.load_scene(scene_path) if fresh else _FORK_SCENE[0]
    return mvrp.render(s, frame)[0].shape


_FORK_SCENE = []


@pytest.mark.parametrize("fresh", [False, True])
def test_a_forked_child_is_refused_not_hung(fresh):
    """Issue 21 item 17: after mvrp.render, a child made by fork() cannot draw (llvmpipe's threads
    are not copied): rendering there raises a clear RuntimeError within seconds instead of hanging,
    both with the parent's scene and with a scene loaded in the child; a 'spawn' pool renders."""
    import multiprocessing as mp
    s = mvrp.load_scene(SCENE)
    mvrp.render(s, 0)
    _FORK_SCENE[:] = [s]
    with mp.get_context("fork").Pool(1) as pool:
        r = pool.apply_async(_render_in_child, (SCENE, 1, fresh))
        with pytest.raises(RuntimeError, match="forked from process .* 'spawn'"):
            r.get(timeout=60)
    with mp.get_context("spawn").Pool(1) as pool:
        assert pool.apply_async(_render_in_child, (SCENE, 1, True)).get(timeout=120) == (384, 512, 3)
