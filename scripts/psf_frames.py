#!/usr/bin/env python3
"""Recorded frames with another light profile than the renderer's, for `mvrp run`.

    /usr/bin/python3 scripts/psf_frames.py SCENE --psf moffat|airy|defocus|astigmatic|gaussian
        [--psf-width PX] [--oversample 4] [--noise-sigma DN] [--seed S] [--frames RANGE]
        --out DIR [--force] [--mvrp build/app/mvrp] [--set KEY=VALUE ...]

1. `mvrp render SCENE` at f = --oversample times the resolution (camera.width = f W, height = f H,
   fx = f fx, fy = f fy, and, OpenCV's convention with integer pixel coordinates at pixel centres,
   cx = f (cx + 1/2) - 1/2, cy likewise; a scene with camera.calibration gets a scaled copy of its
   calibration, distortion unchanged), sensor noise and JPEG off (render.sensor.noise_sigma = 0,
   render.jpeg_quality = 0), blooming's sigma_px and streak_px times f when blooming is on. The
   high-resolution labels are checked against the native ones: every beacon in view must project to
   f (u + 1/2) - 1/2 of its native pixel (within 1e-3 px), or the tool stops.
2. Each high-resolution frame is decoded to linear level with the scene's gamma
   (L = (DN / 255) ^ render.sensor.gamma; with gamma 1, the paper scene's, L is DN / 255) and
   block-averaged over f x f pixels: the native pixel integrates the light over its area. Assumed:
   the renderer's exposure gain applies before the gamma (it does, render/renderer.cc SensorPass),
   and what the high-resolution 8-bit image clips at 255 stays clipped (saturated beacons keep their
   flat top; the light above full scale is lost before the PSF spreads it).
3. The native linear image is convolved with the PSF, each kernel tap the PSF's mean over its native
   pixel (8 x 8 samples), normalised to unit sum; the border is mirrored (scipy.signal.fftconvolve
   on the reflect-padded image). --psf-width (native pixels; by default the width whose FWHM is
   the renderer's beacon PSF's, F = 2.3548 render.beacon.psf_sigma_px, 1.41 px on the shipped
   scenes, so that the profile changes and not its width):
     gaussian    FWHM (sigma = FWHM / 2.3548); default F
     moffat      FWHM, beta = 2.5: (1 + (r / alpha)^2)^-beta, alpha = FWHM / (2 sqrt(2^(1/beta) - 1));
                 default F
     airy        radius of the first dark ring: (2 J1(x) / x)^2, x = 3.8317 r / width (FWHM
                 0.8437 width); default 1.1853 F
     defocus     radius of a uniform disc; default F / 2
     astigmatic  elliptical Gaussian, FWHM `width` along the major axis, width / 2 across it, the
                 major axis at 30 degrees from +u toward +v (image x toward image y, y down);
                 default sqrt(2) F (the axes' geometric mean F)
   A width below a tenth of a pixel gives a one-tap kernel (no blur) for every shape.
4. Re-encoded (DN = 255 L ^ (1 / gamma)), plus Gaussian read noise of --noise-sigma DN (default the
   scene's render.sensor.noise_sigma) drawn per frame by numpy.random.default_rng([seed, frame])
   (seed default: the scene's render.sensor.seed), so a frame's noise does not depend on which
   other frames were asked for; rounded half up and clipped to 0..255 as the renderer's sensor;
   then the scene's JPEG round trip (OpenCV, render.jpeg_quality) when it has one.
5. DIR/frame_NNNN.png (NNNN the scene's frame number), and at native resolution from a native
   `mvrp render --all --labels` of the same scene and --set: frame_NNNN.json (labels), camera.json,
   camera.yaml (the calibration for `mvrp run --calibration`), truth.csv (the poses,
   x,y,z,psi,theta,phi, one row per written frame, for `mvrp run --truth`), visibility.csv (the
   render's truth.csv rows of the written frames, `frame` renumbered to the image's position, as
   `mvrp run --visibility` counts them) and psf.json (the arguments and the kernel's size).

    mvrp run SCENE --images DIR --calibration DIR/camera.yaml --truth DIR/truth.csv \\
        --visibility DIR/visibility.csv --detectors harris+fit,fast+fit,susan+fit --out OUT

DIR is written under a staging name and renamed when complete (an existing DIR only with --force,
and only an mvrp result). Same arguments, same bytes. Bad arguments: one line, exit 2.
"""
import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

os.environ.setdefault("MPLBACKEND", "Agg")
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import cv2  # noqa: E402
import numpy as np  # noqa: E402
import scipy.signal  # noqa: E402
import scipy.special  # noqa: E402

import sweeplib  # noqa: E402

TOOL = "psf_frames.py"
PSFS = ("moffat", "airy", "defocus", "astigmatic", "gaussian")
MOFFAT_BETA = 2.5
ASTIGMATIC_ANGLE_DEG = 30.0
SUBSAMPLES = 8
FWHM_PER_SIGMA = 2.0 * math.sqrt(2.0 * math.log(2.0))
MAX_WIDTH_PX = 50.0
# --psf-width per FWHM: the default width of each shape is this times the renderer's beacon FWHM.
DEFAULT_PER_FWHM = {"gaussian": 1.0, "moffat": 1.0, "airy": 1.1853032445965872, "defocus": 0.5,
                    "astigmatic": math.sqrt(2.0)}


class Usage(Exception):
    """A bad argument or input: one line, exit 2."""


def bad(message):
    raise Usage(message)


class Parser(argparse.ArgumentParser):
    def error(self, message):  # argparse's usage block would be several lines
        bad(message)


def run_mvrp(cmd, what):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        lines = (r.stderr.strip() or r.stdout.strip() or f"exit {r.returncode}").splitlines()
        raise Usage(f"{what}: {lines[-1]}") if r.returncode == 2 else RuntimeError(
            f"{what}: {lines[-1]}")
    return r.stdout


def parse_frames(text, n):
    """As sim/pipeline/frame_source.cc ParseFrameRange: START:END[:STEP] (inclusive) or i,j,k."""
    if text == "":
        return list(range(n))
    why = f" (expected START:END[:STEP] or i,j,k within 0..{n - 1})"

    def number(s):
        if not s or not s.isdigit() or len(s) > 9:
            return None
        return int(s)
    if ":" in text:
        parts = text.split(":")
        nums = [number(p) for p in parts]
        if len(parts) not in (2, 3) or None in nums or (len(parts) == 3 and nums[2] == 0):
            bad(f"--frames {text}: not a range{why}")
        a, b = nums[0], nums[1]
        step = nums[2] if len(parts) == 3 else 1
        if a > b or b >= n:
            bad(f"--frames {text}: out of range{why}")
        return list(range(a, b + 1, step))
    frames = []
    for p in text.split(","):
        f = number(p)
        if f is None:
            bad(f"--frames {text}: not a frame number: '{p}'{why}")
        if f >= n:
            bad(f"--frames {text}: out of range{why}")
        if frames and f <= frames[-1]:
            bad(f"--frames {text}: frames must increase{why}")
        frames.append(f)
    return frames


def psf_value(kind, width, x, y):
    """The unnormalised PSF at offsets (x, y) in native pixels (x along u, y along v)."""
    r2 = x * x + y * y
    if kind == "gaussian":
        s = width / FWHM_PER_SIGMA
        return np.exp(-0.5 * r2 / (s * s))
    if kind == "moffat":
        alpha = width / (2.0 * math.sqrt(2.0 ** (1.0 / MOFFAT_BETA) - 1.0))
        return (1.0 + r2 / (alpha * alpha)) ** (-MOFFAT_BETA)
    if kind == "airy":
        t = 3.8317059702075125 * np.sqrt(r2) / width
        safe = np.where(t > 1e-12, t, 1.0)
        return np.where(t > 1e-12, (2.0 * scipy.special.j1(safe) / safe) ** 2, 1.0)
    if kind == "defocus":
        return (r2 <= width * width).astype(np.float64)
    if kind == "astigmatic":
        a = math.radians(ASTIGMATIC_ANGLE_DEG)
        along = x * math.cos(a) + y * math.sin(a)
        across = -x * math.sin(a) + y * math.cos(a)
        s1, s2 = width / FWHM_PER_SIGMA, 0.5 * width / FWHM_PER_SIGMA
        return np.exp(-0.5 * (along * along / (s1 * s1) + across * across / (s2 * s2)))
    raise ValueError(kind)


def psf_radius(kind, width):
    """Half-size of the kernel in pixels: where the PSF's energy outside is negligible."""
    if kind in ("gaussian", "astigmatic"):
        r = 3.5 * width / FWHM_PER_SIGMA
    elif kind == "moffat":  # energy outside R: (1 + (R/alpha)^2)^(1-beta) = 1e-3
        alpha = width / (2.0 * math.sqrt(2.0 ** (1.0 / MOFFAT_BETA) - 1.0))
        r = alpha * math.sqrt(1e-3 ** (1.0 / (1.0 - MOFFAT_BETA)) - 1.0)
    elif kind == "airy":
        r = 10.0 * width  # ten rings: about 98 % of the energy
    else:
        r = width
    return int(math.ceil(r + 0.5))


def psf_kernel(kind, width):
    """(2R+1)^2 taps, each the PSF's mean over its pixel, unit sum; one tap below 0.1 px."""
    if width < 0.1:
        return np.ones((1, 1))
    R = psf_radius(kind, width)
    sub = (np.arange(SUBSAMPLES) + 0.5) / SUBSAMPLES - 0.5
    centres = np.arange(-R, R + 1, dtype=np.float64)
    xs = (centres[:, None] + sub[None, :]).ravel()  # every sub-sample position along one axis
    x, y = np.meshgrid(xs, xs)  # y rows (v), x columns (u)
    v = psf_value(kind, width, x, y)
    n = 2 * R + 1
    k = v.reshape(n, SUBSAMPLES, n, SUBSAMPLES).mean(axis=(1, 3))
    if not k.sum() > 0:
        bad(f"--psf-width {width}: gives an empty kernel")
    return k / k.sum()


def convolve(linear, kernel):
    """Each channel with the kernel, borders mirrored; same size."""
    R = kernel.shape[0] // 2
    if R == 0:
        return linear * kernel[0, 0]
    out = np.empty_like(linear)
    for c in range(linear.shape[2]):
        padded = np.pad(linear[:, :, c], R, mode="reflect")
        out[:, :, c] = scipy.signal.fftconvolve(padded, kernel, mode="valid")
    return out


def quantise(levels):
    """As the renderer's Quantise: round half up, clip to 0..255."""
    return np.clip(np.floor(levels + 0.5), 0, 255).astype(np.uint8)


def read_rgb(path):
    im = cv2.imread(path, cv2.IMREAD_COLOR)
    if im is None:
        raise RuntimeError(f"{path}: cannot read the rendered frame")
    return cv2.cvtColor(im, cv2.COLOR_BGR2RGB)


def high_resolution_sets(scene, f, tmp):
    """The --set overrides that render `scene` (resolved JSON) at f times the resolution."""
    cam = scene["camera"]
    W, H = int(cam["width"]), int(cam["height"])
    fx, fy, cx, cy = (float(cam[k]) for k in ("fx", "fy", "cx", "cy"))
    hx, hy = f * (cx + 0.5) - 0.5, f * (cy + 0.5) - 0.5
    sets = []
    if "calibration" in cam:
        fs = cv2.FileStorage(cam["calibration"], cv2.FILE_STORAGE_READ)
        d = fs.getNode("distortion_coefficients").mat() if fs.isOpened() else None
        fs.release()
        if d is None:  # a ROS camera_info: its coefficients from yaml
            d = np.zeros((1, 5))
            try:
                import yaml
                with open(cam["calibration"]) as fh:
                    d = np.array(yaml.safe_load(fh)["distortion_coefficients"]["data"],
                                 dtype=np.float64).reshape(1, -1)
            except Exception as e:  # noqa: BLE001
                raise RuntimeError(f"{cam['calibration']}: cannot read its distortion: {e}")
        path = os.path.join(tmp, "camera_hi.yaml")
        out = cv2.FileStorage(path, cv2.FILE_STORAGE_WRITE)
        out.write("image_width", f * W)
        out.write("image_height", f * H)
        out.write("camera_matrix", np.array([[f * fx, 0, hx], [0, f * fy, hy], [0, 0, 1]]))
        out.write("distortion_coefficients", np.asarray(d, dtype=np.float64).reshape(1, -1))
        out.release()
        sets.append(f"camera.calibration={path}")
    else:
        sets += [f"camera.width={f * W}", f"camera.height={f * H}"]
        if "hfov_deg" not in cam:  # with hfov_deg, fx follows the width: f fx exactly
            sets += [f"camera.fx={f * fx!r}", f"camera.fy={f * fy!r}"]
        sets += [f"camera.cx={hx!r}", f"camera.cy={hy!r}"]
    render = scene["render"]
    sets += ["render.sensor.noise_sigma=0", "render.jpeg_quality=0"]
    bloom = render.get("bloom", {})
    if float(bloom.get("spill", 0)) > 0:
        sets += [f"render.bloom.sigma_px={f * float(bloom['sigma_px'])!r}",
                 f"render.bloom.streak_px={f * float(bloom['streak_px'])!r}"]
    return sets


def check_projection(hi_json, native_json, f):
    with open(hi_json) as fh:
        hi = json.load(fh)
    with open(native_json) as fh:
        lo = json.load(fh)
    for a, b in zip(hi["beacons"], lo["beacons"]):
        if not b["in_view"]:
            continue
        du = (a["u"] + 0.5) / f - 0.5 - b["u"]
        dv = (a["v"] + 0.5) / f - 0.5 - b["v"]
        if abs(du) > 1e-3 or abs(dv) > 1e-3:
            raise RuntimeError(f"frame {lo['frame']} beacon {b['id']}: the {f}x render projects "
                               f"({du:+.4f}, {dv:+.4f}) px off the native labels")


def parse_args(argv):
    ap = Parser(prog=TOOL, description=__doc__.split("\n")[1])
    ap.add_argument("scene")
    ap.add_argument("--psf", required=True)
    ap.add_argument("--psf-width", type=float, default=None)
    ap.add_argument("--oversample", type=int, default=4)
    ap.add_argument("--noise-sigma", type=float, default=None)
    ap.add_argument("--seed", type=int, default=None)
    ap.add_argument("--frames", default="")
    ap.add_argument("--out", required=True)
    ap.add_argument("--force", action="store_true")
    ap.add_argument("--mvrp", default=sweeplib.DEFAULT_MVRP)
    ap.add_argument("--set", dest="sets", action="append", default=[], metavar="KEY=VALUE")
    a = ap.parse_args(argv)
    if a.psf not in PSFS:
        bad(f"--psf {a.psf}: expected one of {', '.join(PSFS)}")
    if a.psf_width is not None and not (math.isfinite(a.psf_width) and
                                        0 <= a.psf_width <= MAX_WIDTH_PX):
        bad(f"--psf-width {a.psf_width:g}: expected a width in [0, {MAX_WIDTH_PX:g}] pixels")
    if not 1 <= a.oversample <= 8:
        bad(f"--oversample {a.oversample}: expected an integer in [1, 8]")
    if a.noise_sigma is not None and not (math.isfinite(a.noise_sigma) and
                                          0 <= a.noise_sigma <= 255):
        bad(f"--noise-sigma {a.noise_sigma:g}: expected a sigma in [0, 255] DN")
    if a.seed is not None and not 0 <= a.seed < 2 ** 63:
        bad(f"--seed {a.seed}: expected a non-negative integer")
    if not os.path.isfile(a.scene):
        bad(f"{a.scene}: no such scene file")
    if not os.access(a.mvrp, os.X_OK):
        bad(f"--mvrp {a.mvrp}: not an executable (run scripts/build.sh)")
    for kv in a.sets:
        if "=" not in kv:
            bad(f"--set {kv}: expected KEY=VALUE")
    return a


def write_outputs(a, scene, frames, kernel, tmp, staging):
    f = a.oversample
    sets = [x for kv in a.sets for x in ("--set", kv)]
    native = os.path.join(tmp, "native")
    run_mvrp([a.mvrp, "render", a.scene, "--all", "--labels", "--out", native] + sets,
             "mvrp render (native)")
    hi = os.path.join(tmp, "hi")
    hi_sets = sets + [x for kv in high_resolution_sets(scene, f, tmp) for x in ("--set", kv)]
    if 3 * len(frames) >= len(scene["trajectory"]):
        run_mvrp([a.mvrp, "render", a.scene, "--all", "--labels", "--out", hi] + hi_sets,
                 f"mvrp render ({f}x)")
    else:
        os.mkdir(hi)
        for k in frames:
            run_mvrp([a.mvrp, "render", a.scene, "--frame", str(k), "--labels", "--out",
                      os.path.join(hi, f"frame_{k:04d}.png")] + hi_sets, f"mvrp render ({f}x)")
    sensor = scene["render"]["sensor"]
    gamma = float(sensor["gamma"])
    sigma = float(sensor["noise_sigma"]) if a.noise_sigma is None else a.noise_sigma
    seed = int(sensor["seed"]) if a.seed is None else a.seed
    jpeg = int(scene["render"].get("jpeg_quality", 0))
    W, H = int(scene["camera"]["width"]), int(scene["camera"]["height"])
    for k in frames:
        name = f"frame_{k:04d}"
        check_projection(os.path.join(hi, name + ".json"), os.path.join(native, name + ".json"), f)
        rgb = read_rgb(os.path.join(hi, name + ".png"))
        if rgb.shape[:2] != (f * H, f * W):
            raise RuntimeError(f"{name}: the {f}x render is {rgb.shape[1]}x{rgb.shape[0]}")
        lin = (rgb.astype(np.float64) / 255.0) ** gamma
        lin = lin.reshape(H, f, W, f, 3).mean(axis=(1, 3))
        lin = np.maximum(convolve(lin, kernel), 0.0)
        levels = 255.0 * lin ** (1.0 / gamma)
        if sigma > 0:
            rng = np.random.default_rng([seed, k])
            levels = levels + rng.normal(0.0, sigma, size=levels.shape)
        out = cv2.cvtColor(quantise(levels), cv2.COLOR_RGB2BGR)
        if jpeg > 0:
            ok, buf = cv2.imencode(".jpg", out, [cv2.IMWRITE_JPEG_QUALITY, jpeg])
            out = cv2.imdecode(buf, cv2.IMREAD_COLOR)
        if not cv2.imwrite(os.path.join(staging, name + ".png"), out):
            raise OSError(f"{name}.png: cannot write")
        shutil.copyfile(os.path.join(native, name + ".json"), os.path.join(staging, name + ".json"))
    for n in ("camera.yaml", "camera.json"):
        shutil.copyfile(os.path.join(native, n), os.path.join(staging, n))
    position = {k: i for i, k in enumerate(frames)}
    with open(os.path.join(staging, "truth.csv"), "w") as fh:
        fh.write("x,y,z,psi,theta,phi\n")
        for k in frames:
            with open(os.path.join(native, f"frame_{k:04d}.json")) as jf:
                p = json.load(jf)["pose"]
            fh.write(",".join(f"{p[c]:.6f}" for c in ("x", "y", "z", "psi", "theta", "phi")) + "\n")
    with open(os.path.join(native, "truth.csv"), newline="") as src, \
            open(os.path.join(staging, "visibility.csv"), "w", newline="") as dst:
        r = csv.reader(src)
        w = csv.writer(dst, lineterminator="\n")
        w.writerow(next(r))
        for row in r:
            if int(row[0]) in position:
                w.writerow([str(position[int(row[0])])] + row[1:])
    info = {"scene": a.scene, "set": a.sets, "frames": frames, "psf": a.psf,
            "psf_width_px": a.psf_width, "kernel_size": list(kernel.shape), "oversample": f,
            "gamma": gamma, "noise_sigma": sigma, "seed": seed, "jpeg_quality": jpeg,
            "moffat_beta": MOFFAT_BETA, "astigmatic_angle_deg": ASTIGMATIC_ANGLE_DEG,
            "high_resolution_set": high_resolution_sets(scene, f, tmp)}
    info["high_resolution_set"] = [s if not s.startswith("camera.calibration=") else
                                   "camera.calibration=<scaled copy>"
                                   for s in info["high_resolution_set"]]
    with open(os.path.join(staging, "psf.json"), "w") as fh:
        json.dump(info, fh, indent=1)
        fh.write("\n")


def main():
    try:
        a = parse_args(sys.argv[1:])
        scene = json.loads(run_mvrp([a.mvrp, "scene", a.scene] +
                                    [x for kv in a.sets for x in ("--set", kv)], "mvrp scene"))
        frames = parse_frames(a.frames, len(scene["trajectory"]))
        if a.psf_width is None:
            fwhm = FWHM_PER_SIGMA * float(scene["render"]["beacon"]["psf_sigma_px"])
            a.psf_width = min(DEFAULT_PER_FWHM[a.psf] * fwhm, MAX_WIDTH_PX)
        kernel = psf_kernel(a.psf, a.psf_width)
        try:
            sweeplib.check_out(TOOL, a.out, a.force)
        except SystemExit as e:
            bad(str(e.code).removeprefix(f"{TOOL}: "))
    except Usage as e:
        print(f"{TOOL}: {e}", file=sys.stderr)
        sys.exit(2)
    try:
        with tempfile.TemporaryDirectory(prefix="psf_frames_") as tmp, \
                sweeplib.staged(TOOL, a.out, a.force) as staging:
            write_outputs(a, scene, frames, kernel, tmp, staging)
    except (Usage, RuntimeError) as e:
        print(f"{TOOL}: {e}", file=sys.stderr)
        sys.exit(2 if isinstance(e, Usage) else 1)
    print(f"{TOOL}: {len(frames)} frames, {a.psf} {a.psf_width:g} px "
          f"({kernel.shape[0]}x{kernel.shape[1]} taps), x{a.oversample}, noise {sigma_text(a, scene)}"
          f" DN -> {a.out}", file=sys.stderr)


def sigma_text(a, scene):
    s = scene["render"]["sensor"]["noise_sigma"] if a.noise_sigma is None else a.noise_sigma
    return f"{float(s):g}"


if __name__ == "__main__":
    sweeplib.run_main(TOOL, main)
