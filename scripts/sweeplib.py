"""Shared helpers of the sweep drivers (monte_carlo.py, param_sweep.py): run `mvrp sweep`, read
its summary.csv, and write a result directory under a staging name that is renamed when complete.
"""
import contextlib
import csv
import math
import os
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_MVRP = os.path.join(ROOT, "build", "sim", "mvrp")
METRICS = ["t_fe_ms", "n_miss", "e_x", "e_y", "e_z", "e_psi", "e_theta", "e_phi", "share_ok"]
MARKER = ".mvrp-result"  # as sim/output.h: --force replaces only directories that hold it


def add_common_args(ap, scene, out):
    """The options every driver takes: scene, detectors, frames, output, binary, --force."""
    ap.add_argument("--scene", default=os.path.join(ROOT, "scenes", scene))
    ap.add_argument("--detectors", default="harris,susan,fast")
    ap.add_argument("--frames", default="")
    ap.add_argument("--out", default=os.path.join(ROOT, "results", out))
    ap.add_argument("--mvrp", default=DEFAULT_MVRP)
    ap.add_argument("--force", action="store_true", help="replace an existing non-empty --out")


def fail(tool, message):
    sys.exit(f"{tool}: {message}")


def check_mvrp(tool, mvrp):
    if not os.access(mvrp, os.X_OK):
        fail(tool, f"{mvrp}: not built (run scripts/build.sh)")


def _is_result(path):
    return not os.listdir(path) or any(
        os.path.exists(os.path.join(path, f))
        for f in (MARKER, "truth.csv", "monte_carlo.csv", "param_sweep.csv"))


def _staging_for(tool, out, force):
    """A fresh, uniquely named staging directory beside `out`, after the checks: never the
    working directory or a parent, never over a file, an existing non-empty `out` only with
    force and only when it is an mvrp result."""
    out_abs = os.path.realpath(out)
    cwd = os.getcwd()
    if out_abs == "/" or cwd == out_abs or cwd.startswith(out_abs.rstrip("/") + "/"):
        fail(tool, f"--out {out}: refusing to write over the working directory or a parent")
    if os.path.exists(out) and not os.path.isdir(out):
        fail(tool, f"--out {out}: exists and is not a directory")
    if os.path.isdir(out) and os.listdir(out):
        if not force:
            fail(tool, f"--out {out}: exists and is not empty (use --force to replace it)")
        if not _is_result(out):
            fail(tool, f"--out {out}: exists and is not an mvrp result (no {MARKER}); "
                       "--force replaces only mvrp results: remove it yourself")
    parent = os.path.dirname(out_abs)
    os.makedirs(parent, exist_ok=True)
    staging = tempfile.mkdtemp(prefix="." + os.path.basename(out_abs) + ".partial-", dir=parent)
    with open(os.path.join(staging, MARKER), "w") as f:
        f.write("written by mvrp-sim\n")
    return staging


def _commit(staging, out):
    """Moves the complete staging directory into place; the old result goes only then."""
    old = None
    if os.path.exists(out):
        old = staging + ".old"
        os.rename(out, old)
    try:
        os.rename(staging, out)
    except OSError:
        if old:
            os.rename(old, out)
        raise
    if old:
        shutil.rmtree(old, ignore_errors=True)


@contextlib.contextmanager
def staged(tool, out, force):
    """with staged(...) as staging: fill staging; it becomes `out` only if the block completes.
    On any failure the staging directory is removed and nothing else is touched."""
    staging = _staging_for(tool, out, force)
    try:
        yield staging
        _commit(staging, out)
    except OSError as e:
        shutil.rmtree(staging, ignore_errors=True)
        fail(tool, f"--out {out}: {e.strerror or e}")
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise


def check_settings(tool, mvrp, scene, sets):
    """Validates scene overrides (["KEY=VALUE", ...]) with `mvrp scene` before any sweep runs."""
    cmd = [mvrp, "scene", scene] + [a for kv in sets for a in ("--set", kv)]
    r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        fail(tool, r.stderr.strip().splitlines()[-1] if r.stderr.strip() else " ".join(cmd))


def split_values(text):
    """Splits V1,V2,... at top-level commas, so YAML lists stay whole: [1,2],[3,4] -> 2 values."""
    values, depth, cur = [], 0, ""
    for c in text:
        depth += (c in "[{") - (c in "]}")
        if c == "," and depth == 0:
            values.append(cur)
            cur = ""
        else:
            cur += c
    values.append(cur)
    return values


def run_sweep(tool, mvrp, scene, out, args):
    cmd = [mvrp, "sweep", scene, "--out", out, "--quiet", "--no-plots"] + args
    if subprocess.run(cmd).returncode != 0:
        fail(tool, "the sweep failed: " + " ".join(cmd))


def read_summary(sweep_dir):
    """{(detector, estimator): {metric: value}} from DIR/summary.csv, the paper's rows left out."""
    out = {}
    with open(os.path.join(sweep_dir, "summary.csv"), newline="") as f:
        for row in csv.DictReader(f):
            if row["estimator"] != "paper":
                out[(row["detector"], row["estimator"])] = {m: float(row[m]) for m in METRICS}
    return out


def mean_sd(values):
    mean = sum(values) / len(values)
    sd = math.sqrt(sum((x - mean) ** 2 for x in values) / (len(values) - 1)) if len(values) > 1 else 0.0
    return mean, sd
