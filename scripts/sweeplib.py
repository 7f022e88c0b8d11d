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

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_MVRP = os.path.join(ROOT, "build", "sim", "mvrp")
METRICS = ["t_fe_ms", "n_miss", "e_x", "e_y", "e_z", "e_psi", "e_theta", "e_phi", "share_ok"]


def fail(tool, message):
    sys.exit(f"{tool}: {message}")


def check_mvrp(tool, mvrp):
    if not os.access(mvrp, os.X_OK):
        fail(tool, f"{mvrp}: not built (run scripts/build.sh)")


def staging_for(tool, out, force):
    """A fresh staging directory for `out`; refuses the working directory, its parents, and an
    existing non-empty `out` without force."""
    out_abs = os.path.realpath(out)
    cwd = os.getcwd()
    if out_abs == "/" or cwd == out_abs or cwd.startswith(out_abs.rstrip("/") + "/"):
        fail(tool, f"--out {out}: refusing to write over the working directory or a parent")
    if os.path.isdir(out) and os.listdir(out) and not force:
        fail(tool, f"--out {out}: exists and is not empty (use --force to replace it)")
    staging = out.rstrip("/") + ".partial"
    shutil.rmtree(staging, ignore_errors=True)
    os.makedirs(staging)
    return staging


def commit(staging, out):
    """Moves the complete staging directory into place (the old result goes only then)."""
    old = out.rstrip("/") + ".old"
    shutil.rmtree(old, ignore_errors=True)
    if os.path.exists(out):
        os.rename(out, old)
    os.rename(staging, out)
    shutil.rmtree(old, ignore_errors=True)


@contextlib.contextmanager
def staged(tool, out, force):
    """with staged(...) as staging: fill staging; it becomes `out` only if the block completes."""
    staging = staging_for(tool, out, force)
    try:
        yield staging
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    commit(staging, out)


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
