"""Shared helpers of the sweep drivers (monte_carlo.py, param_sweep.py): run `mvrp sweep`, read
its summary.csv, and write a result directory under a staging name that is renamed when complete.
"""
import contextlib
import csv
import ctypes
import json
import math
import os
import shutil
import signal
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_MVRP = os.path.join(ROOT, "build", "app", "mvrp")
METRICS = ["t_fe_ms", "n_miss", "e_x", "e_y", "e_z", "e_psi", "e_theta", "e_phi", "share_ok"]
MARKER = ".mvrp-result"  # as util/output.h: --force replaces only directories that hold it


def add_common_args(ap, scene, out):
    """The options every driver takes: scene, detectors, frames, output, binary, --force."""
    ap.add_argument("--scene", default=os.path.join(ROOT, "scenes", scene))
    ap.add_argument("--detectors", default="harris,susan,fast")
    ap.add_argument("--frames", default="")
    ap.add_argument("--out", default=os.path.join(ROOT, "results", out))
    ap.add_argument("--mvrp", default=DEFAULT_MVRP)
    ap.add_argument("--force", action="store_true", help="replace an existing non-empty --out")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="sweeps at once")


def fail(tool, message):
    sys.exit(f"{tool}: {message}")


def check_mvrp(tool, mvrp):
    if not os.access(mvrp, os.X_OK):
        fail(tool, f"{mvrp}: not built (run scripts/build.sh)")


def _is_result(path):
    """Only the marker makes a directory an mvrp result (or it is empty), as in util/output.cc."""
    return not os.listdir(path) or os.path.isfile(os.path.join(path, MARKER))


def hidden_stem(name):
    """As util/output.cc HiddenStem: the name, or when too long for a suffix within the 255-byte
    limit, its first 160 bytes, "~" and its FNV-1a hash."""
    b = os.fsencode(name)
    if len(b) <= 190:
        return name
    h = 2166136261
    for c in b:
        h = ((h ^ c) * 16777619) & 0xFFFFFFFF
    return os.fsdecode(b[:160]) + f"~{h:08x}"


def _pid_after(name, prefix):
    if not name.startswith(prefix):
        return None
    digits = ""
    for c in name[len(prefix):]:
        if not c.isdigit():
            break
        digits += c
    return int(digits) if 0 < len(digits) <= 9 else None


def _dead(pid):
    if pid == os.getpid():
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    except PermissionError:
        return False
    return False


def recover_dead_runs(tool, out):
    """As util/output.cc: staging directories of runs that died are removed, and an old result set
    aside by an interrupted replace is renamed back when `out` is missing."""
    parent = os.path.dirname(os.path.abspath(out))
    stem = "." + hidden_stem(os.path.basename(os.path.abspath(out)))
    try:
        names = os.listdir(parent)
    except OSError:
        return
    for n in sorted(names):
        path = os.path.join(parent, n)
        pid = _pid_after(n, stem + ".old-")
        if pid is not None and _dead(pid):
            if not os.path.exists(out):
                os.rename(path, out)
                print(f"{tool}: {out}: restored the previous result (a replace was interrupted)",
                      file=sys.stderr)
            else:
                shutil.rmtree(path, ignore_errors=True)
        pid = _pid_after(n, stem + ".partial-")
        if pid is not None and _dead(pid):
            shutil.rmtree(path, ignore_errors=True)


def _first_unremovable(path):
    for d, _, _ in os.walk(path):
        if not os.access(d, os.W_OK | os.X_OK):
            return d
    return None


def check_out(tool, out, force):
    """The checks before writing the result directory `out`: never the working directory or a
    parent, never over a file, an existing non-empty `out` only with force and only when it is an
    mvrp result whose files can be removed. Dead runs' leftovers beside it are cleaned first."""
    out_abs = os.path.realpath(out)
    cwd = os.getcwd()
    if out_abs == "/" or cwd == out_abs or cwd.startswith(out_abs.rstrip("/") + "/"):
        fail(tool, f"--out {out}: refusing to write over the working directory or a parent")
    recover_dead_runs(tool, out)
    if os.path.exists(out) and not os.path.isdir(out):
        fail(tool, f"--out {out}: exists and is not a directory")
    if os.path.isdir(out) and os.listdir(out):
        if not force:
            fail(tool, f"--out {out}: exists and is not empty (use --force to replace it)")
        if not _is_result(out):
            fail(tool, f"--out {out}: exists and is not an mvrp result (no {MARKER}); "
                       "--force replaces only mvrp results: remove it yourself")
        ro = _first_unremovable(out)
        if ro:
            fail(tool, f"--out {out}: cannot be replaced: {ro} is read-only, so the old result "
                       "could not be removed (make it writable or remove it yourself)")


def _staging_for(tool, out, force):
    """The staging directory beside `out` (".NAME.partial-PID"), after check_out."""
    check_out(tool, out, force)
    out_abs = os.path.realpath(out)
    parent = os.path.dirname(out_abs)
    os.makedirs(parent, exist_ok=True)
    staging = os.path.join(parent, "." + hidden_stem(os.path.basename(out_abs)) +
                           f".partial-{os.getpid()}")
    shutil.rmtree(staging, ignore_errors=True)
    os.mkdir(staging)
    with open(os.path.join(staging, MARKER), "w") as f:
        f.write("written by mvrp-sim\n")
    return staging


def _exchange(a, b):
    """Atomically swaps two paths (renameat2 RENAME_EXCHANGE); False where not supported."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        return libc.renameat2(-100, os.fsencode(a), -100, os.fsencode(b), 2) == 0
    except (OSError, AttributeError):
        return False


def _commit(staging, out):
    """Moves the complete staging directory into place in one exchange, so `out` is at every
    moment the old or the new result; the old one is removed only then."""
    if not os.path.exists(out):
        os.rename(staging, out)
        return
    old = staging
    if not _exchange(staging, out):
        old = staging.replace(".partial-", ".old-")
        os.rename(out, old)  # restored by the next run if we die before the next line
        try:
            os.rename(staging, out)
        except OSError:
            os.rename(old, out)
            raise
    shutil.rmtree(old)


class Interrupted(KeyboardInterrupt):
    """SIGTERM, raised where the driver is (run_main installs the handler), like Ctrl-C."""
    status = 143


def _on_term(signum, frame):
    raise Interrupted()


@contextlib.contextmanager
def staged(tool, out, force):
    """with staged(...) as staging: fill staging; it becomes `out` only if the block completes.
    On any failure or signal the staging directory is removed and nothing else is touched."""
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
    """Validates scene overrides (["KEY=VALUE", ...]) with `mvrp scene` before any sweep runs;
    returns the resolved scene (its JSON; {} when it is not JSON)."""
    cmd = [mvrp, "scene", scene] + [a for kv in sets for a in ("--set", kv)]
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        fail(tool, r.stderr.strip().splitlines()[-1] if r.stderr.strip() else " ".join(cmd))
    try:
        return json.loads(r.stdout)
    except ValueError:
        return {}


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


def run_main(tool, main):
    """Runs a driver's main: SIGINT or SIGTERM anywhere end it with one line and 130 or 143, no
    traceback (what it was writing is removed on the way out)."""
    signal.signal(signal.SIGTERM, _on_term)
    try:
        main()
    except KeyboardInterrupt as e:
        print(f"{tool}: interrupted", file=sys.stderr)
        sys.exit(getattr(e, "status", 130))
