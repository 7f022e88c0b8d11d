#!/usr/bin/env python3
"""Campaigns: many `mvrp sweep` runs (scenes x seeds x a grid of settings), run locally by GNU
parallel or on a cluster as SLURM job arrays, merged into statistics with confidence intervals.

    /usr/bin/python3 scripts/campaign.py run CAMPAIGN.yaml --dir DIR [--jobs N] [--force]
    /usr/bin/python3 scripts/campaign.py submit CAMPAIGN.yaml --dir DIR [--partition P]
        [--time T] [--mem M] [--throttle K] [--tasks-per-job N] [--wait]
    /usr/bin/python3 scripts/campaign.py status DIR
    /usr/bin/python3 scripts/campaign.py merge DIR

A campaign file (YAML; paths relative to it):

    scenes: [../scenes/paper.yaml, ../scenes/noisy_sensor.yaml]
    seeds: [1, 2, 3]              # or {from: 1, count: 50}
    grid: {estimator.t1_px: [5, 8]}   # optional: every combination, as `mvrp sweep --set`
    set: {render.sensor.noise_sigma: 2}   # optional: the same for every task
    detectors: harris,susan,fast  # or all
    frames: "0:70:5"              # optional, as `mvrp sweep --frames`

`plan` (done by run and submit) writes DIR/tasks.csv, one row per sweep (id, scene, seed,
settings); every task is one idempotent `mvrp sweep` into DIR/runs/<id>/, which appears only when
complete (its done marker is the sweep's own .mvrp-result). Running again runs only the tasks that
are not done, so a killed or failed campaign resumes where it stopped and a finished one is a
no-op; a failed task leaves DIR/failed/<id>.txt with its error line. The merge (DIR/merged/) is a
function of the runs alone, so the same campaign merges to the same bytes on any engine;
timings, which differ from run to run, are kept apart in DIR/merged/timings.csv.
"""
import argparse
import contextlib
import csv
import io
import itertools
import json
import math
import os
import shutil
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sweeplib  # noqa: E402

TOOL = "campaign.py"
SELF = os.path.abspath(__file__)
PY = "/usr/bin/python3"
SPEC_KEYS = {"scenes", "seeds", "grid", "set", "detectors", "frames", "name"}
AXES = ["x", "y", "z", "psi", "theta", "phi"]
TASK_FIELDS = ["id", "condition", "scene", "seed", "settings", "detectors", "frames"]


def fail(message, status=2):
    print(f"{TOOL}: {message}", file=sys.stderr)
    sys.exit(status)


# ---------------------------------------------------------------------------------------------
# The campaign file and the task table


def yaml_value(v):
    """A --set VALUE as YAML (flow style, one line)."""
    import yaml
    return yaml.safe_dump(v, default_flow_style=True, width=1 << 20).strip().removesuffix("\n...")


def load_spec(path):
    import yaml
    where = path
    try:
        with open(path) as f:
            spec = yaml.safe_load(f)
    except OSError as e:
        fail(f"{where}: cannot read the campaign file ({e.strerror})")
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        pos = f":{mark.line + 1}:{mark.column + 1}" if mark else ""
        fail(f"{where}{pos}: malformed YAML: {getattr(e, 'problem', e)}")
    if not isinstance(spec, dict):
        fail(f"{where}: expected a map with scenes, seeds, ...")
    for k in spec:
        if k not in SPEC_KEYS:
            fail(f"{where}: {k}: unknown key (expected one of {', '.join(sorted(SPEC_KEYS))})")
    base = os.path.dirname(os.path.abspath(path))
    scenes = spec.get("scenes")
    if not isinstance(scenes, list) or not scenes or not all(isinstance(s, str) for s in scenes):
        fail(f"{where}: scenes: expected a non-empty list of scene files")
    scenes = [os.path.normpath(os.path.join(base, s)) for s in scenes]
    for s in scenes:
        if not os.path.isfile(s):
            fail(f"{where}: scenes: {s}: no such regular file")
    seeds = spec.get("seeds", [1])
    if isinstance(seeds, dict):
        if set(seeds) != {"from", "count"} or not all(isinstance(seeds[k], int) for k in seeds) \
                or seeds["count"] < 1 or seeds["from"] < 0:
            fail(f"{where}: seeds: expected a list of seeds or {{from: N, count: M}} (M >= 1)")
        seeds = list(range(seeds["from"], seeds["from"] + seeds["count"]))
    if not isinstance(seeds, list) or not seeds or \
            not all(isinstance(s, int) and not isinstance(s, bool) and s >= 0 for s in seeds):
        fail(f"{where}: seeds: expected a non-empty list of non-negative integers")
    if len(set(seeds)) != len(seeds):
        fail(f"{where}: seeds: a seed appears twice")
    grid = spec.get("grid") or {}
    fixed = spec.get("set") or {}
    for key, m in (("grid", grid), ("set", fixed)):
        if not isinstance(m, dict):
            fail(f"{where}: {key}: expected a map KEY: VALUE")
    for k, vs in grid.items():
        if not isinstance(vs, list) or not vs:
            fail(f"{where}: grid.{k}: expected a non-empty list of values")
    detectors = spec.get("detectors", "harris,susan,fast")
    frames = spec.get("frames", "")
    if not isinstance(detectors, str) or not isinstance(frames, (str, int)):
        fail(f"{where}: detectors and frames: expected strings (as `mvrp sweep` takes them)")
    return {"name": str(spec.get("name", os.path.splitext(os.path.basename(path))[0])),
            "scenes": scenes, "seeds": seeds, "grid": {str(k): v for k, v in grid.items()},
            "set": {str(k): v for k, v in fixed.items()}, "detectors": detectors,
            "frames": str(frames)}


def make_tasks(spec):
    """One task per scene x grid combination x seed, in that order (ids 00000, 00001, ...)."""
    keys = list(spec["grid"])
    combos = list(itertools.product(*[spec["grid"][k] for k in keys])) or [()]
    fixed = [f"{k}={yaml_value(v)}" for k, v in spec["set"].items()]
    tasks = []
    for scene in spec["scenes"]:
        for combo in combos:
            varied = [f"{k}={yaml_value(v)}" for k, v in zip(keys, combo)]
            condition = " ".join([os.path.splitext(os.path.basename(scene))[0]] + varied)
            for seed in spec["seeds"]:
                tasks.append({"id": f"{len(tasks):05d}", "condition": condition, "scene": scene,
                              "seed": str(seed), "settings": json.dumps(fixed + varied),
                              "detectors": spec["detectors"], "frames": spec["frames"]})
    return tasks


def tasks_csv(tasks):
    buf = io.StringIO()
    w = csv.DictWriter(buf, TASK_FIELDS, lineterminator="\n")
    w.writeheader()
    w.writerows(tasks)
    return buf.getvalue()


def read_tasks(d):
    path = os.path.join(d, "tasks.csv")
    if not os.path.isfile(path):
        fail(f"{d}: not a campaign directory (no tasks.csv; `campaign.py run` plans one)")
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def write_atomic(path, text):
    tmp = os.path.join(os.path.dirname(path), "." + os.path.basename(path) + f".tmp-{os.getpid()}")
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def plan(spec, d, mvrp, force, tool=TOOL):
    """Writes (or checks) DIR/tasks.csv for a campaign (load_spec's dict); returns the tasks. Every
    setting is checked with `mvrp scene` first, so a typo fails before anything runs or is
    written. The same campaign in DIR is resumed; a different one is replaced only with force."""
    tasks = make_tasks(spec)
    text = tasks_csv(tasks)
    sweeplib.check_mvrp(tool, mvrp)
    checked = set()
    for t in tasks:
        key = (t["scene"], t["settings"])
        if key not in checked:
            sweeplib.check_settings(tool, mvrp, t["scene"], json.loads(t["settings"]))
            checked.add(key)
    existing = os.path.join(d, "tasks.csv")
    if os.path.isfile(existing) and os.path.isfile(os.path.join(d, sweeplib.MARKER)):
        with open(existing) as f:
            if f.read() == text:
                return tasks  # the same campaign: resume it
        if not force:
            sweeplib.fail(tool, f"--out {d}: holds a different campaign (its tasks.csv differs; "
                                "--force starts over)")
    sweeplib.check_out(tool, d, force)
    if os.path.isdir(d):
        shutil.rmtree(d)
    os.makedirs(d)
    write_atomic(os.path.join(d, sweeplib.MARKER), "written by mvrp-sim (a campaign)\n")
    write_atomic(os.path.join(d, "campaign.json"), json.dumps(spec, indent=1) + "\n")
    write_atomic(existing, text)
    return tasks


def is_done(d, task_id):
    return os.path.isfile(os.path.join(d, "runs", task_id, sweeplib.MARKER))


# ---------------------------------------------------------------------------------------------
# One task (what GNU parallel and the SLURM array elements run)


def wait_through_signals(child):
    """Waits for a child that was told to stop, through any further SIGINT/SIGTERM (GNU parallel
    repeats its signal): leaving early would orphan a sweep that is still removing its staging."""
    while True:
        try:
            return child.wait()
        except KeyboardInterrupt:
            continue


def run_task(d, t, mvrp):
    """Runs one sweep unless done. Returns True on success."""
    if is_done(d, t["id"]):
        return True
    os.makedirs(os.path.join(d, "runs"), exist_ok=True)
    os.makedirs(os.path.join(d, "failed"), exist_ok=True)
    out = os.path.join(d, "runs", t["id"])
    cmd = [mvrp, "sweep", t["scene"], "--out", out, "--seed", t["seed"], "--detectors",
           t["detectors"], "--quiet", "--no-plots", "--force", "--jobs", "1"]  # one core a task
    if t["frames"]:
        cmd += ["--frames", t["frames"]]
    for kv in json.loads(t["settings"]):
        cmd += ["--set", kv]
    child = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        err = child.communicate()[1]
    except BaseException:
        child.terminate()
        wait_through_signals(child)  # the sweep removes its staging before it exits
        raise
    failed = os.path.join(d, "failed", t["id"] + ".txt")
    if child.returncode in (130, 143):
        raise sweeplib.Interrupted() if child.returncode == 143 else KeyboardInterrupt()
    if child.returncode != 0:
        line = (err.strip().splitlines() or [f"exit status {child.returncode}"])[-1]
        write_atomic(failed, line + "\n")
        print(f"{TOOL}: task {t['id']} failed: {line}", file=sys.stderr)
        return False
    with contextlib.suppress(FileNotFoundError):
        os.remove(failed)
    return True


def cmd_task(args):
    d = os.path.abspath(args.dir)
    tasks = {t["id"]: t for t in read_tasks(d)}
    ids = list(args.ids)
    if args.list:
        with open(args.list) as f:
            listed = [x.strip() for x in f if x.strip()]
        chunk = int(os.environ.get("SLURM_ARRAY_TASK_ID", args.chunk if args.chunk is not None
                                   else -1))
        if chunk < 0:
            fail("--list needs --chunk K or SLURM_ARRAY_TASK_ID")
        ids += listed[chunk * args.per:(chunk + 1) * args.per]
    ok = True
    for i in ids:
        if i not in tasks:
            fail(f"{d}: no task {i} in tasks.csv")
        ok = run_task(d, tasks[i], args.mvrp) and ok
    sys.exit(0 if ok else 1)


# ---------------------------------------------------------------------------------------------
# Engines


def pending(d, tasks):
    return [t for t in tasks if not is_done(d, t["id"])]


def report_failures(d, tasks):
    """Prints each failed task with its error line; returns how many there are."""
    n = 0
    for t in tasks:
        p = os.path.join(d, "failed", t["id"] + ".txt")
        if not is_done(d, t["id"]) and os.path.isfile(p):
            with open(p) as f:
                print(f"{TOOL}: task {t['id']} ({t['condition']}, seed {t['seed']}) failed: "
                      f"{f.read().strip()}", file=sys.stderr)
            n += 1
    return n


def run_local(d, tasks, mvrp, jobs, quiet):
    """GNU parallel over the tasks not done (by their done markers, not by an old job log: a run
    removed since, or one that failed, runs again), with a fresh job log of this run."""
    if not shutil.which("parallel"):
        fail("GNU parallel is not installed (scripts/install-deps.sh installs it)", 1)
    logs = os.path.join(d, "logs")
    os.makedirs(logs, exist_ok=True)
    ids = os.path.join(logs, "ids.txt")
    todo_tasks = pending(d, tasks)
    write_atomic(ids, "".join(t["id"] + "\n" for t in todo_tasks))
    todo = len(todo_tasks)
    if not quiet:
        print(f"{TOOL}: {len(tasks)} tasks, {todo} to run on {jobs} jobs", file=sys.stderr)
    joblog = os.path.join(logs, "parallel.joblog")
    with contextlib.suppress(FileNotFoundError):
        os.remove(joblog)
    # Stopped, GNU parallel signals each task's process tree; its default sequence ends in KILL
    # after 375 ms, too soon for a sweep on a loaded machine to remove its staging: 10 s of TERM.
    cmd = ["parallel", "--will-cite", "--jobs", str(jobs), "--joblog", joblog, "--halt", "never",
           "--termseq", "TERM,10000,KILL,25"]
    if not quiet and sys.stderr.isatty():
        cmd += ["--eta"]  # GNU parallel's progress line: jobs left, average time, ETA
    cmd += [PY, SELF, "task", d, "{}", "--mvrp", mvrp, "::::", ids]
    start = time.time()
    child = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, start_new_session=False)
    try:
        child.wait()
    except BaseException:
        child.terminate()
        wait_through_signals(child)
        raise
    left = pending(d, tasks)
    if not quiet and todo:
        el = time.time() - start
        print(f"{TOOL}: ran {todo - len(left)} sweeps in {el:.1f} s "
              f"({60.0 * (todo - len(left)) / max(el, 1e-9):.1f} sweeps/min)", file=sys.stderr)
    return left


def slurm_max_array_size():
    r = subprocess.run(["scontrol", "show", "config"], capture_output=True, text=True)
    for line in r.stdout.splitlines():
        if line.split("=")[0].strip() == "MaxArraySize":
            with contextlib.suppress(ValueError):
                return int(line.split("=", 1)[1])
    return 1001


def submit(d, tasks, mvrp, args):
    """One job array over the tasks not done (several per element when there are many) and the
    merge as a job that runs after it, whatever its outcome (afterany: the merge then names what
    is missing). Returns (array job id or None, merge job id)."""
    for tool in ("sbatch", "scontrol"):
        if not shutil.which(tool):
            fail(f"{tool} is not on PATH (SLURM's client tools)", 1)
    todo = pending(d, tasks)
    sdir = os.path.join(d, "slurm")
    logs = os.path.join(d, "logs")
    os.makedirs(sdir, exist_ok=True)
    os.makedirs(logs, exist_ok=True)
    common = []
    if args.partition:
        common += ["--partition", args.partition]
    if args.time:
        common += ["--time", args.time]
    if args.mem:
        common += ["--mem", args.mem]
    array_id = None
    if todo:
        per = max(args.tasks_per_job, math.ceil(len(todo) / slurm_max_array_size()))
        elements = math.ceil(len(todo) / per)
        k = len([n for n in os.listdir(sdir) if n.startswith("batch-")])
        batch = os.path.join(sdir, f"batch-{k}.txt")
        write_atomic(batch, "".join(t["id"] + "\n" for t in todo))
        script = os.path.join(sdir, f"array-{k}.sh")
        write_atomic(script, "#!/bin/sh\n# One element of the campaign's job array: tasks "
                             f"[i*{per}, (i+1)*{per}) of {os.path.basename(batch)}.\n"
                             f"exec {PY} {SELF} task {d} --mvrp {mvrp} --list {batch} "
                             f"--per {per}\n")
        os.chmod(script, 0o755)
        throttle = f"%{args.throttle}" if args.throttle else ""
        r = subprocess.run(["sbatch", "--parsable", f"--array=0-{elements - 1}{throttle}",
                            "--job-name", "mvrp-campaign", "--cpus-per-task", "1",
                            "--output", os.path.join(logs, "slurm-%A_%a.out")] + common +
                           [script], capture_output=True, text=True)
        if r.returncode != 0:
            fail("sbatch: " + (r.stderr.strip().splitlines() or ["failed"])[-1], 1)
        array_id = r.stdout.strip().split(";")[0]
        print(f"{TOOL}: submitted {len(todo)} tasks as job array {array_id} "
              f"({elements} elements, {per} per element)", file=sys.stderr)
    dep = ["--dependency", f"afterany:{array_id}"] if array_id else []
    r = subprocess.run(["sbatch", "--parsable", "--job-name", "mvrp-merge", "--output",
                        os.path.join(logs, "slurm-merge-%j.out")] + dep + common +
                       ["--wrap", f"{PY} {SELF} merge {d}"], capture_output=True, text=True)
    if r.returncode != 0:
        if array_id:
            subprocess.run(["scancel", array_id])
        fail("sbatch (merge): " + (r.stderr.strip().splitlines() or ["failed"])[-1], 1)
    merge_id = r.stdout.strip().split(";")[0]
    print(f"{TOOL}: merge job {merge_id}", file=sys.stderr)
    return array_id, merge_id


# ---------------------------------------------------------------------------------------------
# Merge


def wrap(d):
    return (d + 180.0) % 360.0 - 180.0


def read_run(path):
    """frames.csv of one sweep -> {(detector, estimator): [row dicts]}."""
    out = {}
    with open(os.path.join(path, "frames.csv"), newline="") as f:
        for row in csv.DictReader(f):
            out.setdefault((row["detector"], row["estimator"]), []).append(row)
    return out


def abs_errors(row):
    e = [float(row[a + "_est"]) - float(row[a]) for a in AXES]
    return [abs(v) if i < 3 else abs(wrap(v)) for i, v in enumerate(e)]


def clopper_pearson_upper(k, n, conf=0.95):
    from scipy.stats import beta
    if n == 0:
        return 1.0
    return 1.0 if k >= n else float(beta.ppf(conf, k + 1, n - k))


def bootstrap_ci(values, rng, b=2000):
    import numpy as np
    v = np.asarray(values, dtype=float)
    if len(v) < 2:
        return float(v.mean()), float(v.mean())
    means = v[rng.integers(0, len(v), size=(b, len(v)))].mean(axis=1)
    return float(np.percentile(means, 2.5)), float(np.percentile(means, 97.5))


def csv_text(rows):
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerows(rows)
    return buf.getvalue()


def g(x):
    return f"{x:.10g}"


def merge(d):
    """DIR/merged/: merged.csv and merged.md (per condition, detector and estimator), timings.csv,
    envelope_<n>.png, cdf_<n>.png and metric_<key>.png."""
    import numpy as np
    tasks = read_tasks(d)
    missing = [t for t in tasks if not is_done(d, t["id"])]
    if missing:
        report_failures(d, tasks)
        fail(f"{d}: {len(missing)} of {len(tasks)} tasks not done "
             f"({', '.join(t['id'] for t in missing[:10])}{' ...' if len(missing) > 10 else ''}); "
             "run or submit the campaign again to complete them", 1)
    # condition -> (detector, estimator) -> per sweep: list of rows
    groups, order = {}, []
    for t in tasks:
        if t["condition"] not in groups:
            groups[t["condition"]] = {}
            order.append(t["condition"])
        for key, rows in read_run(os.path.join(d, "runs", t["id"])).items():
            groups[t["condition"]].setdefault(key, []).append(rows)
    rng = np.random.default_rng(20261214)
    metrics = [f"e_{a}" for a in AXES] + ["e_pos", "n_miss", "availability"]
    header = ["condition", "detector", "estimator", "sweeps", "frames"]
    for m in metrics:
        header += [f"{m}_mean", f"{m}_sd", f"{m}_ci_lo", f"{m}_ci_hi"]
    for a in AXES + ["pos"]:
        header += [f"{a}_p50", f"{a}_p95", f"{a}_p99", f"{a}_max"]
    header += ["ok", "hmi", "hmi_ub95", "misleading", "misleading_ub95", "first_fix_prompt",
               "sweeps_wrong_ok"]
    lines = [header]
    timing_lines = [["condition", "detector", "estimator", "frames", "t_fe_ms_mean",
                     "t_match_ms_mean", "t_lm_ms_mean"]]
    with open(os.path.join(d, "campaign.json")) as f:
        name = json.load(f).get("name", "")
    md = [f"# Campaign {name}: {len(tasks)} sweeps\n",
          "Mean over sweeps of each sweep's mean |error| (m, deg), with its bootstrap 95 % interval; "
          "p95 and p99 of the per-frame position error (m); availability = share of `ok` frames; "
          "HMI and misleading counted over `ok` frames, with one-sided 95 % Clopper–Pearson upper "
          "bounds on their rate.\n"]
    envelopes = {}
    for cond in order:
        md += [f"\n## {cond}\n", "| detector | estimator | sweeps | e_y (m) | e_z (m) | e_θ (°) | "
               "pos p95 | pos p99 | availability | HMI (ub95) | misleading (ub95) | first fix ≤ 1 frame "
               "late | sweeps with a wrong ok |",
               "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
        for (det, est), sweeps in sorted(groups[cond].items()):
            per_sweep = {m: [] for m in metrics}
            pooled = [[] for _ in range(7)]
            ok = hmi = mis = 0
            frames = 0
            t_sum = [0.0, 0.0, 0.0]
            has_integrity = "hmi" in sweeps[0][0]
            prompt = wrong_sweeps = 0
            for rows in sweeps:
                # Acquisition: the first ok within one frame of the first frame with four visible
                # beacons (frames counted as rows); a sweep with any misleading ok is a wrong lock.
                four = next((i for i, r in enumerate(rows) if int(r["n_visible"]) >= 4), None)
                first = next((i for i, r in enumerate(rows) if r["status"] == "ok"), None)
                prompt += four is not None and first is not None and first <= four + 1
                wrong_sweeps += any(r.get("misleading") == "1" for r in rows)
                rows = [r for r in rows if r["x_est"]]  # rows without any estimate have no error
                if not rows:
                    continue
                errs = np.array([abs_errors(r) for r in rows])
                pos = np.sqrt((errs[:, :3] ** 2).sum(axis=1))
                for i, a in enumerate(AXES):
                    per_sweep[f"e_{a}"].append(errs[:, i].mean())
                    pooled[i].extend(errs[:, i])
                pooled[6].extend(pos)
                per_sweep["e_pos"].append(pos.mean())
                per_sweep["n_miss"].append(np.mean([float(r["n_miss"]) for r in rows]))
                oks = [r["status"] == "ok" for r in rows]
                per_sweep["availability"].append(np.mean(oks))
                ok += sum(oks)
                if has_integrity:
                    hmi += sum(int(r["hmi"]) for r in rows)
                    mis += sum(int(r["misleading"]) for r in rows)
                frames += len(rows)
                for i, c in enumerate(("t_fe_ms", "t_match_ms", "t_lm_ms")):
                    t_sum[i] += sum(float(r[c]) for r in rows)
                if est == "mvrp":
                    env = envelopes.setdefault(cond, {}).setdefault(det, {})
                    for r, p in zip(rows, pos):
                        env.setdefault(int(r["frame"]), []).append(p)
            cells = [cond, det, est, str(len(sweeps)), str(frames)]
            stats = {}
            for m in metrics:
                v = per_sweep[m]
                mean = float(np.mean(v))
                sd = float(np.std(v, ddof=1)) if len(v) > 1 else 0.0
                lo, hi = bootstrap_ci(v, rng)
                stats[m] = (mean, lo, hi)
                cells += [g(mean), g(sd), g(lo), g(hi)]
            pct = {}
            for i, a in enumerate(AXES + ["pos"]):
                q = np.percentile(pooled[i], [50, 95, 99])
                pct[a] = q
                cells += [g(q[0]), g(q[1]), g(q[2]), g(float(np.max(pooled[i])))]
            if has_integrity:
                hub, mub = clopper_pearson_upper(hmi, ok), clopper_pearson_upper(mis, ok)
                cells += [str(ok), str(hmi), g(hub), str(mis), g(mub)]
                integ = f"{hmi} ({hub:.2g}) | {mis} ({mub:.2g})"
            else:
                cells += [str(ok), "", "", "", ""]
                integ = "– | –"
            cells += [str(prompt), str(wrong_sweeps)]
            lines.append(cells)
            timing_lines.append([cond, det, est, str(frames)] +
                                [g(s / max(frames, 1)) for s in t_sum])

            def ci(m, digits=3):
                mean, lo, hi = stats[m]
                return f"{mean:.{digits}f} [{lo:.{digits}f}, {hi:.{digits}f}]"
            md.append(f"| {det} | {est} | {len(sweeps)} | {ci('e_y')} | {ci('e_z')} | "
                      f"{ci('e_theta')} | {pct['pos'][1]:.3f} | {pct['pos'][2]:.3f} | "
                      f"{stats['availability'][0]:.3f} | {integ} | {prompt}/{len(sweeps)} | "
                      f"{wrong_sweeps} |")
    with sweeplib.staged(TOOL, os.path.join(d, "merged"), True) as staging:
        write_atomic(os.path.join(staging, "merged.csv"), csv_text(lines))
        write_atomic(os.path.join(staging, "merged.md"), "\n".join(md) + "\n")
        write_atomic(os.path.join(staging, "timings.csv"), csv_text(timing_lines))
        plot(staging, tasks, order, groups, envelopes)
    print(f"{TOOL}: merged {len(tasks)} sweeps into {os.path.join(d, 'merged')}", file=sys.stderr)


def plot(out, tasks, order, groups, envelopes):
    import numpy as np
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    for n, cond in enumerate(order):
        f, ax = plt.subplots(figsize=(8, 4))
        for det, env in sorted(envelopes.get(cond, {}).items()):
            frames = sorted(env)
            q = np.array([np.percentile(env[k], [5, 50, 95]) for k in frames])
            line, = ax.plot(frames, q[:, 1], label=det, linewidth=1.2)
            ax.fill_between(frames, q[:, 0], q[:, 2], color=line.get_color(), alpha=0.15)
        ax.set_yscale("log")
        ax.set_xlabel("frame")
        ax.set_ylabel("position error (m)")
        ax.set_title(f"Error envelope: median and 5–95 % over sweeps\n{cond}", fontsize=9)
        ax.legend(fontsize=7, ncol=2)
        ax.grid(alpha=0.3)
        f.tight_layout()
        f.savefig(os.path.join(out, f"envelope_{n}.png"), dpi=100)
        plt.close(f)
        f, ax = plt.subplots(figsize=(6, 4))
        for det, env in sorted(envelopes.get(cond, {}).items()):
            v = np.sort(np.concatenate([np.asarray(x) for x in env.values()]))
            ax.plot(np.maximum(v, 1e-6), np.arange(1, len(v) + 1) / len(v), label=det)
        ax.set_xscale("log")
        ax.set_xlabel("position error (m)")
        ax.set_ylabel("share of frames")
        ax.set_title(f"CDF of position error (mvrp)\n{cond}", fontsize=9)
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
        f.tight_layout()
        f.savefig(os.path.join(out, f"cdf_{n}.png"), dpi=100)
        plt.close(f)
    # The metric against each varied setting (mean position error over the sweeps at each value).
    settings = {t["condition"]: dict(kv.split("=", 1) for kv in json.loads(t["settings"]))
                for t in tasks}
    keys = sorted({k for s in settings.values() for k in s
                   if len({settings[c].get(k) for c in settings}) > 1})
    for key in keys:
        f, ax = plt.subplots(figsize=(6, 4))
        values = sorted({s[key] for s in settings.values() if key in s},
                        key=lambda v: (float(v) if _is_number(v) else math.inf, v))
        dets = sorted({det for c in order for det, est in groups[c] if est == "mvrp"})
        for det in dets:
            ys = []
            for v in values:
                errs = [np.mean([np.sqrt(sum(e ** 2 for e in abs_errors(r)[:3])) for r in rows])
                        for c in order if settings[c].get(key) == v
                        for rows in groups[c].get((det, "mvrp"), [])]
                ys.append(np.mean(errs) if errs else np.nan)
            ax.plot(range(len(values)), ys, "o-", label=det)
        ax.set_xticks(range(len(values)), values)
        ax.set_yscale("log")
        ax.set_xlabel(key)
        ax.set_ylabel("mean position error (m)")
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
        f.tight_layout()
        f.savefig(os.path.join(out, f"metric_{key.replace('/', '_')}.png"), dpi=100)
        plt.close(f)


def _is_number(v):
    try:
        float(v)
        return True
    except ValueError:
        return False


# ---------------------------------------------------------------------------------------------
# Commands


def run_preset(tool, spec, out, mvrp, force, jobs):
    """What the preset drivers (monte_carlo.py, param_sweep.py) do: the campaign `spec` in `out`,
    run locally and merged; returns the tasks (their runs are out/runs/<id>)."""
    d = os.path.abspath(out)
    tasks = plan(spec, d, os.path.abspath(mvrp), force, tool)
    if run_local(d, tasks, os.path.abspath(mvrp), jobs, False):
        n = report_failures(d, tasks)
        sweeplib.fail(tool, f"{n} of {len(tasks)} sweeps failed; run again to retry them")
    merge(d)
    return tasks


def cmd_run(args):
    d = os.path.abspath(args.dir)
    tasks = plan(load_spec(args.campaign), d, args.mvrp, args.force)
    left = run_local(d, tasks, args.mvrp, args.jobs, args.quiet)
    if left:
        n = report_failures(d, tasks)
        fail(f"{len(left)} of {len(tasks)} tasks not done ({n} failed); run again to retry them", 1)
    if not args.no_merge:
        merge(d)


def cmd_submit(args):
    d = os.path.abspath(args.dir)
    tasks = plan(load_spec(args.campaign), d, args.mvrp, args.force)
    array_id, merge_id = submit(d, tasks, args.mvrp, args)
    print(json.dumps({"array": array_id, "merge": merge_id}))


def cmd_status(args):
    d = os.path.abspath(args.dir)
    tasks = read_tasks(d)
    left = pending(d, tasks)
    n = report_failures(d, tasks)
    print(f"{len(tasks)} tasks: {len(tasks) - len(left)} done, {n} failed, "
          f"{len(left) - n} not run")
    sys.exit(0 if not left else 1)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    sub = ap.add_subparsers(dest="command", required=True)
    for name in ("run", "submit"):
        p = sub.add_parser(name)
        p.add_argument("campaign")
        p.add_argument("--dir", required=True)
        p.add_argument("--mvrp", default=sweeplib.DEFAULT_MVRP)
        p.add_argument("--force", action="store_true", help="replace a different campaign in DIR")
    run_p = sub.choices["run"]
    run_p.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    run_p.add_argument("--quiet", action="store_true")
    run_p.add_argument("--no-merge", action="store_true")
    sp = sub.choices["submit"]
    sp.add_argument("--partition")
    sp.add_argument("--time")
    sp.add_argument("--mem")
    sp.add_argument("--throttle", type=int, default=0, help="at most K array elements at once")
    sp.add_argument("--tasks-per-job", type=int, default=1)
    for name in ("status", "merge"):
        sub.add_parser(name).add_argument("dir")
    tp = sub.add_parser("task", help="run tasks by id (what the engines call)")
    tp.add_argument("dir")
    tp.add_argument("ids", nargs="*")
    tp.add_argument("--mvrp", default=sweeplib.DEFAULT_MVRP)
    tp.add_argument("--list")
    tp.add_argument("--chunk", type=int)
    tp.add_argument("--per", type=int, default=1)
    args = ap.parse_args()
    if getattr(args, "jobs", 1) < 1 or getattr(args, "tasks_per_job", 1) < 1:
        fail("--jobs and --tasks-per-job: expected at least 1")
    if hasattr(args, "mvrp"):
        args.mvrp = os.path.abspath(args.mvrp)
    {"run": cmd_run, "submit": cmd_submit, "status": cmd_status,
     "merge": lambda a: merge(os.path.abspath(a.dir)), "task": cmd_task}[args.command](args)


if __name__ == "__main__":
    sweeplib.run_main(TOOL, main)
