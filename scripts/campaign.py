#!/usr/bin/env python3
"""Campaigns: many `mvrp sweep` runs (scenes x seeds x a grid of settings), run locally by GNU
parallel or on a cluster as SLURM job arrays, merged into statistics with confidence intervals.

    /usr/bin/python3 scripts/campaign.py run CAMPAIGN.yaml --dir DIR [--jobs N] [--force]
    /usr/bin/python3 scripts/campaign.py submit CAMPAIGN.yaml --dir DIR [--partition P]
        [--time T] [--mem M] [--throttle K] [--tasks-per-job N] [--wait]
    /usr/bin/python3 scripts/campaign.py status DIR
    /usr/bin/python3 scripts/campaign.py merge DIR
    /usr/bin/python3 scripts/campaign.py plan [DIR] --target-risk R [--confidence C]
        [--condition C] [--detector D] [--estimator E]

A campaign file (YAML; paths relative to it):

    scenes: [../scenes/paper.yaml, ../scenes/noisy_sensor.yaml]
    seeds: [1, 2, 3]              # or {from: 1, count: 50}
    grid: {estimator.t1_px: [5, 8]}   # optional: every combination, as `mvrp sweep --set`
    set: {render.sensor.noise_sigma: 2}   # optional: the same for every task
    detectors: harris,susan,fast  # or all
    frames: "0:70:5"              # optional, as `mvrp sweep --frames`

Planning (done by run and submit) writes DIR/tasks.csv, one row per sweep (id, scene, seed,
settings); every task is one idempotent `mvrp sweep` into DIR/runs/<id>/, which appears only when
complete (its done marker is the sweep's own .mvrp-result). Running again runs only the tasks that
are not done, so a killed or failed campaign resumes where it stopped and a finished one is a
no-op; a failed task leaves DIR/failed/<id>.txt with its error line. The merge (DIR/merged/) is a
function of the runs alone, so the same campaign merges to the same bytes on any engine;
timings, which differ from run to run, are kept apart in DIR/merged/timings.csv. The merge counts
what was measured: sweeps of a condition that gave the same frames.csv count once, and the HMI
and misleading bounds are given per `ok` frame, per independent trial (the effective sample size
of the correlated frames) and per sweep (docs/campaigns.md). `plan --target-risk R` says how many
independent trials, and from a merged DIR how many sweeps, a zero-event bound at R needs.

Every input is checked before anything is written: the campaign file (a regular file of at most
MAX_FILE_BYTES, its YAML within MAX_YAML_NODES and MAX_YAML_DEPTH, at most MAX_TASKS tasks counted
before any is made, seeds within what `mvrp sweep --seed` takes) and the options; a refusal is one
line naming the file and key, exit status 2 (docs/campaigns.md "Limits"). A condition is named by
its scene's file name, or where two scene files share one by the shortest end of the path that
tells them apart (scene_names).
"""
import argparse
import collections
import contextlib
import csv
import io
import itertools
import json
import math
import os
import shutil
import stat
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sweeplib  # noqa: E402

TOOL = "campaign.py"
SELF = os.path.abspath(__file__)
PY = "/usr/bin/python3"
SPEC_KEYS = {"scenes", "seeds", "grid", "set", "detectors", "frames", "name", "conditions",
             "points"}
AXES = ["x", "y", "z", "psi", "theta", "phi"]
TASK_FIELDS = ["id", "condition", "scene", "seed", "settings", "detectors", "frames", "points"]
# The limits of a campaign (docs/campaigns.md "Limits"). Beyond them a campaign file is refused
# with one line before anything is planned, so that no file can hang planning or take unbounded
# time or memory.
MAX_FILE_BYTES = 256 << 10  # the campaign file (PyYAML reads dense YAML at about 100 KB/s)
MAX_YAML_NODES = 200_000  # its lists, maps and values, an alias counted at every use
MAX_YAML_DEPTH = 32  # lists and maps within each other
MAX_TASKS = 100_000  # sweeps in one campaign (ids 00000 to 99999)
MAX_SEED = 10 ** 18 - 1  # the largest `mvrp sweep --seed` takes (18 digits)
MAX_SETTINGS_BYTES = 32 << 10  # one task's settings (JSON): its `--set`s, a field of tasks.csv
MAX_TASKS_CSV_BYTES = 128 << 20  # DIR/tasks.csv


def one_line(text):
    """text with every character that would end, break or hide a line escaped (\\n, \\x00, ...)."""
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


def fail(message, status=2, tool=TOOL):
    print(f"{tool}: {one_line(message)}", file=sys.stderr)
    sys.exit(status)


def show(v, limit=80):
    """A value of the campaign file as a message shows it (strings without quotes), shortened."""
    s = v if isinstance(v, str) else "true" if v is True else "false" if v is False else \
        "null" if v is None else repr(v)
    return s if len(s) <= limit else s[:limit] + "..."


def describe(v):
    """show(v) and what it is: "1e9 (a string)"."""
    kind = ("a boolean" if isinstance(v, bool) else "an integer" if isinstance(v, int) else
            "a number with a fraction or an exponent" if isinstance(v, float) else
            "a string" if isinstance(v, str) else "a list" if isinstance(v, list) else
            "a map" if isinstance(v, dict) else "null" if v is None else type(v).__name__)
    return f"{show(v)} ({kind})"


def is_int(v):
    return isinstance(v, int) and not isinstance(v, bool)


# ---------------------------------------------------------------------------------------------
# The campaign file and the task table


def yaml_value(v):
    """A --set VALUE as YAML (flow style, one line)."""
    import yaml
    return yaml.safe_dump(v, default_flow_style=True, width=1 << 20).strip().removesuffix("\n...")


def file_kind(mode):
    return ("a directory" if stat.S_ISDIR(mode) else "a FIFO" if stat.S_ISFIFO(mode) else
            "a character device" if stat.S_ISCHR(mode) else
            "a block device" if stat.S_ISBLK(mode) else
            "a socket" if stat.S_ISSOCK(mode) else "not a file")


def read_campaign(where):
    """The campaign file's bytes. It must be a regular file of at most MAX_FILE_BYTES, checked
    before it is opened, so a FIFO, a device or a directory is refused, never read (and the open
    does not block)."""
    def refuse(mode):
        fail(f"{where}: {file_kind(mode)}, not a regular file: expected a campaign file (YAML)")

    def too_big(size=None):
        fail(f"{where}: {f'{size} bytes, ' if size else ''}more than the {MAX_FILE_BYTES} bytes "
             f"({MAX_FILE_BYTES >> 10} KiB) a campaign file may have")
    try:
        st = os.stat(where)
        if not stat.S_ISREG(st.st_mode):
            refuse(st.st_mode)
        if st.st_size > MAX_FILE_BYTES:
            too_big(st.st_size)
        fd = os.open(where, os.O_RDONLY | os.O_NONBLOCK | os.O_NOCTTY | os.O_CLOEXEC)
        with os.fdopen(fd, "rb") as f:
            mode = os.fstat(f.fileno()).st_mode
            if not stat.S_ISREG(mode):  # replaced since the stat
                refuse(mode)
            data = f.read(MAX_FILE_BYTES + 1)
    except OSError as e:
        fail(f"{where}: cannot read the campaign file ({e.strerror or e})")
    except ValueError as e:  # a NUL in the path
        fail(f"{where}: cannot read the campaign file ({e})")
    if len(data) > MAX_FILE_BYTES:  # grew since the stat
        too_big()
    return data


def check_yaml_size(where, root):
    """Refuses a composed YAML document (its node graph, where an alias is the node it names)
    that would expand to more than MAX_YAML_NODES nodes, nests deeper than MAX_YAML_DEPTH, or
    holds an alias within the node it names: sizes are counted per node once (memoised), so an
    exponential "billion laughs" of nested aliases is refused before anything is built."""
    import yaml
    memo, active = {}, set()

    def deep():
        fail(f"{where}: nested too deeply (more than {MAX_YAML_DEPTH} levels of lists and maps)")

    def walk(node, depth):
        if depth > MAX_YAML_DEPTH:
            deep()
        key = id(node)
        if key in memo:
            size, height = memo[key]
            if depth + height > MAX_YAML_DEPTH:
                deep()
            return size, height
        if key in active:
            fail(f"{where}: an alias within the list or map it names (a recursive value)")
        if isinstance(node, yaml.ScalarNode):
            memo[key] = (1, 0)
            return 1, 0
        active.add(key)
        children = node.value if isinstance(node, yaml.SequenceNode) else \
            [n for kv in node.value for n in kv]
        size, height = 1, 0
        for c in children:
            s, h = walk(c, depth + 1)
            size, height = size + s, max(height, h + 1)
            if size > MAX_YAML_NODES:
                fail(f"{where}: more than {MAX_YAML_NODES} values (aliases counted at every "
                     "use), more than a campaign file may hold")
        active.discard(key)
        memo[key] = (size, height)
        return size, height
    walk(root, 1)


PLAIN = (str, int, float, bool, type(None))


def check_plain(where, data):
    """Refuses values other than strings, numbers, booleans, null, lists and maps (YAML's
    timestamps, !!binary, !!set, !!omap, !!pairs): settings are passed on as YAML text and the
    campaign as JSON."""
    stack = [(data, "")]
    while stack:
        v, at = stack.pop()
        if isinstance(v, list):
            stack += [(x, f"{at}[{i}]") for i, x in enumerate(v)]
            continue
        if isinstance(v, dict):
            stack += [(k, at or "the document") for k in v if not isinstance(k, PLAIN)]
            stack += [(x, f"{at}.{k}" if at else str(k)) for k, x in v.items()]
            continue
        if not isinstance(v, PLAIN):
            kind = {"date": "a timestamp", "datetime": "a timestamp", "bytes": "binary data",
                    "set": "a set", "tuple": "an ordered map or pairs"}.get(type(v).__name__,
                                                                          type(v).__name__)
            fail(f"{where}: {at or 'the document'}: {kind} ({show(str(v))}): expected strings, "
                 "numbers, true/false, null, lists and maps")


def first_repeat(items):
    """The first item that appears twice, or None."""
    seen = set()
    for x in items:
        if x in seen:
            return x
        seen.add(x)
    return None


def parse_yaml(where, data):
    """The campaign file's YAML (safe), within the limits above; one line for any error."""
    import yaml
    try:
        loader = yaml.SafeLoader(data)
        try:
            node = loader.get_single_node()
            if node is None:
                return None
            check_yaml_size(where, node)
            spec = loader.construct_document(node)
        finally:
            loader.dispose()
    except yaml.reader.ReaderError as e:
        fail(f"{where}: byte {e.position}: {str(e).splitlines()[0]} (expected UTF-8 text)")
    except yaml.MarkedYAMLError as e:
        mark = e.problem_mark or e.context_mark
        pos = f":{mark.line + 1}:{mark.column + 1}" if mark else ""
        fail(f"{where}{pos}: malformed YAML: {e.problem or e.context}")
    except yaml.YAMLError as e:
        fail(f"{where}: malformed YAML: {e}")
    except RecursionError:
        fail(f"{where}: nested too deeply (more than {MAX_YAML_DEPTH} levels of lists and maps)")
    except (ValueError, TypeError, OverflowError) as e:  # 2020-13-45; an int of 5000 digits
        text = str(e) if "integer string conversion" not in str(e) else \
            f"an integer of more than {sys.get_int_max_str_digits()} digits"
        fail(f"{where}: malformed YAML: {text}")
    except MemoryError:
        raise
    except Exception as e:  # PyYAML's own slips: `!!int ""` is an IndexError
        fail(f"{where}: malformed YAML: a value that cannot be read ({type(e).__name__}: {e})")
    check_plain(where, spec)
    return spec


def name_of(at, v, default):
    """A condition's or campaign's name: a string (or a number)."""
    if v is None and default is not None:
        return default
    if isinstance(v, (str, int, float)) and not isinstance(v, bool):
        return str(v)
    fail(f"{at}: name: expected a string, got {describe(v)}")


def settings_map(at, m):
    """grid, set, conditions[i].set: a map from setting names (strings) to values."""
    if not m:  # absent, null or empty
        return {}
    if not isinstance(m, dict):
        fail(f"{at}: expected a map KEY: VALUE, got {describe(m)}")
    for k in m:
        if not isinstance(k, str):
            fail(f"{at}: {show(k)}: expected a setting name (a string such as estimator.t1_px)")
    return m


def check_task_count(where, units, unit, grid, n_seeds, tool=TOOL):
    """Refuses a campaign of more than MAX_TASKS tasks, counted (units x the grid's lists x
    seeds) before any of them is made."""
    n = units * math.prod(len(v) for v in grid.values()) * n_seeds
    if n <= MAX_TASKS:
        return

    def plural(k, word):
        return f"{k} {word}{'s' * (k != 1)}"
    parts = [plural(units, unit)] + [f"{plural(len(v), 'value')} of {show(k)}"
                                     for k, v in grid.items()] + [plural(n_seeds, "seed")]
    fail(f"{where}: {n} tasks ({' x '.join(parts)}), more than the {MAX_TASKS} a campaign may "
         "hold", tool=tool)


def load_spec(path):
    where = path
    spec = parse_yaml(where, read_campaign(where))
    if not isinstance(spec, dict):
        fail(f"{where}: expected a map with scenes, seeds, ...")
    for k in spec:
        if k not in SPEC_KEYS:
            fail(f"{where}: {show(k)}: unknown key (expected one of "
                 f"{', '.join(sorted(SPEC_KEYS))})")
    base = os.path.dirname(os.path.abspath(path))
    conditions = load_conditions(where, base, spec.get("conditions"))
    if conditions and ("scenes" in spec or "grid" in spec):
        fail(f"{where}: conditions: expected either conditions or scenes (with grid), not both")
    scenes = spec.get("scenes") if not conditions else [c["scene"] for c in conditions]
    if not isinstance(scenes, list) or not scenes or not all(isinstance(s, str) for s in scenes):
        fail(f"{where}: scenes: expected a non-empty list of scene files")
    scenes = [os.path.normpath(os.path.join(base, s)) for s in scenes]
    twice = None if conditions else first_repeat(scenes)
    if twice is not None:
        fail(f"{where}: scenes: {show(twice, 300)}: appears twice")
    seeds = spec.get("seeds", [1])
    if isinstance(seeds, dict):
        if set(seeds) != {"from", "count"}:
            fail(f"{where}: seeds: expected a list of seeds or {{from: N, count: M}} (M >= 1)")
        for k in ("from", "count"):
            if not is_int(seeds[k]):
                fail(f"{where}: seeds: {k}: expected an integer, got {describe(seeds[k])}")
        first, count = seeds["from"], seeds["count"]
        if count < 1 or first < 0:
            fail(f"{where}: seeds: expected {{from: N, count: M}} with N >= 0 and M >= 1")
        if first + count - 1 > MAX_SEED:
            fail(f"{where}: seeds: from {first}, count {count}: the last seed is beyond "
                 f"{MAX_SEED}, the largest `mvrp sweep --seed` takes")
        n_seeds = count
    elif isinstance(seeds, list) and seeds:
        for s in seeds:
            if not is_int(s) or not 0 <= s <= MAX_SEED:
                fail(f"{where}: seeds: {describe(s)}: expected integers from 0 to {MAX_SEED} "
                     "(what `mvrp sweep --seed` takes)")
        if len(set(seeds)) != len(seeds):
            fail(f"{where}: seeds: a seed appears twice")
        n_seeds = len(seeds)
    else:
        fail(f"{where}: seeds: expected a non-empty list of non-negative integers or "
             "{from: N, count: M}")
    grid = settings_map(f"{where}: grid", spec.get("grid"))
    fixed = settings_map(f"{where}: set", spec.get("set"))
    for k, vs in grid.items():
        if not isinstance(vs, list) or not vs:
            fail(f"{where}: grid.{show(k)}: expected a non-empty list of values")
    check_task_count(where, len(conditions or scenes), "condition" if conditions else "scene",
                     grid, n_seeds)
    for s in scenes:
        if not os.path.isfile(s):
            fail(f"{where}: scenes: {show(s, 300)}: no such regular file")
    if isinstance(seeds, dict):
        seeds = list(range(seeds["from"], seeds["from"] + seeds["count"]))
    detectors = spec.get("detectors", "harris,susan,fast")
    frames = spec.get("frames", "")
    if not isinstance(detectors, str) or not isinstance(frames, (str, int)) or \
            isinstance(frames, bool):
        fail(f"{where}: detectors and frames: expected strings (as `mvrp sweep` takes them)")
    points = spec.get("points", False)
    if not isinstance(points, bool):
        fail(f"{where}: points: expected true or false (points.csv in every sweep)")
    return {"name": name_of(where, spec.get("name"), os.path.splitext(os.path.basename(path))[0]),
            "scenes": scenes, "seeds": seeds, "grid": grid, "set": fixed,
            "detectors": detectors, "frames": str(frames), "conditions": conditions,
            "points": points}


def load_conditions(where, base, conditions):
    """`conditions:` [{name: N, scene: FILE, set: {KEY: VALUE}}, ...]: each its own condition (a
    scene with its settings), in place of scenes x grid. [] when absent."""
    if conditions is None:
        return []
    if not isinstance(conditions, list) or not conditions:
        fail(f"{where}: conditions: expected a non-empty list of {{name, scene, set}} maps")
    out, names = [], set()
    for i, c in enumerate(conditions):
        at = f"{where}: conditions[{i}]"
        if not isinstance(c, dict) or "scene" not in c or not set(c) <= {"name", "scene", "set"}:
            fail(f"{at}: expected a map with scene (and name, set)")
        if not isinstance(c["scene"], str):
            fail(f"{at}: scene: expected a scene file")
        settings = settings_map(f"{at}: set", c.get("set"))
        name = name_of(at, c.get("name"), os.path.splitext(os.path.basename(c["scene"]))[0])
        if name in names:
            fail(f"{at}: name: {show(name)} names two conditions")
        names.add(name)
        out.append({"name": name, "scene": c["scene"],
                    "set": [f"{k}={yaml_value(v)}" for k, v in settings.items()]})
    return out


def scene_names(scenes):
    """The condition name of each scene (distinct paths): its file name without the extension
    or, where two scenes share that, the shortest end of its path that tells it from each of the
    others ('a/paper' and 'b/paper'; 'paper.yaml' and 'paper.yml' as the last resort)."""
    def stem(s):
        return os.path.splitext(os.path.basename(s))[0]

    def ends(s, k, ext):
        parts = (s if ext else os.path.splitext(s)[0]).split("/")
        return "/".join(parts[-k:])
    groups = {}
    for s in dict.fromkeys(scenes):
        groups.setdefault(stem(s), []).append(s)
    names = {}
    for st, group in groups.items():
        if len(group) == 1:
            names[group[0]] = st
            continue
        left = set(group)
        for ext in (False, True):
            for k in range(1, max(s.count("/") for s in group) + 2):
                if not left:
                    break
                counts = collections.Counter(ends(s, k, ext) for s in group)
                for s in [s for s in group if s in left and counts[ends(s, k, ext)] == 1]:
                    names[s] = ends(s, k, ext)
                    left.discard(s)
    return [names[s] for s in scenes]


def make_tasks(spec, where=None, tool=TOOL):
    """One task per scene x grid combination x seed, in that order (ids 00000, 00001, ...), or per
    condition x seed. Within the limits above, counted before anything is made."""
    where = where or str(spec.get("name", "campaign"))
    conditions = spec.get("conditions") or []
    check_task_count(where, len(conditions or spec["scenes"]),
                     "condition" if conditions else "scene", spec["grid"], len(spec["seeds"]),
                     tool)
    keys = list(spec["grid"])
    fixed = [f"{k}={yaml_value(v)}" for k, v in spec["set"].items()]
    varied = []  # per key, its `KEY=VALUE`s
    for k in keys:
        texts = [f"{k}={yaml_value(v)}" for v in spec["grid"][k]]
        twice = first_repeat(texts)
        if twice is not None:
            fail(f"{where}: grid.{show(k)}: {show(twice[len(k) + 1:])}: appears twice", tool=tool)
        varied.append(texts)
    tasks = []
    points = "1" if spec.get("points") else "0"
    seeds = [str(s) for s in spec["seeds"]]
    seeds_len = sum(len(s) for s in seeds)
    row = len(spec["detectors"]) + len(spec["frames"]) + 40  # and the id, quotes, commas
    names, size = set(), 0

    def add(condition, scene, settings):
        nonlocal size
        if condition in names:
            fail(f"{where}: {show(condition)}: names two conditions", tool=tool)
        names.add(condition)
        settings = json.dumps(settings)
        if len(settings) > MAX_SETTINGS_BYTES:
            fail(f"{where}: {show(condition)}: {len(settings)} bytes of settings, more than the "
                 f"{MAX_SETTINGS_BYTES} of one task", tool=tool)
        size += len(seeds) * (len(condition) + len(scene) + len(settings) + row) + seeds_len
        if size > MAX_TASKS_CSV_BYTES:
            fail(f"{where}: more than {MAX_TASKS_CSV_BYTES >> 20} MiB of tasks.csv, more than a "
                 "campaign may hold", tool=tool)
        for seed in seeds:
            tasks.append({"id": f"{len(tasks):05d}", "condition": condition, "scene": scene,
                          "seed": seed, "settings": settings, "detectors": spec["detectors"],
                          "frames": spec["frames"], "points": points})
    for c, scene in zip(conditions, spec["scenes"]):
        add(c["name"], scene, fixed + c["set"])
    if conditions:
        return tasks
    for scene, name in zip(spec["scenes"], scene_names(spec["scenes"])):
        for combo in itertools.product(*varied):
            add(" ".join([name, *combo]), scene, fixed + list(combo))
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


def plan(spec, d, mvrp, force, tool=TOOL, where=None):
    """Writes (or checks) DIR/tasks.csv for a campaign (load_spec's dict; `where` its file);
    returns the tasks. Every setting is checked with `mvrp scene` first, so a typo fails before
    anything runs or is written. The same campaign in DIR is resumed; a different one is replaced
    only with force."""
    tasks = make_tasks(spec, where, tool)
    text = tasks_csv(tasks)
    sweeplib.check_mvrp(tool, mvrp)
    checked = set()
    for t in tasks:
        key = (t["scene"], t["settings"])
        if key not in checked:
            scene = sweeplib.check_settings(tool, mvrp, t["scene"], json.loads(t["settings"]))
            checked.add(key)
            sources = seed_sources(scene)
            if len(spec["seeds"]) > 1 and "render.sensor.noise_sigma" not in dict(sources):
                print(f"{tool}: {t['condition']}: {seed_note(sources)}; the merge counts "
                      "identical sweeps once", file=sys.stderr)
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
    if t.get("points") == "1":
        cmd += ["--points-csv"]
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


def trials_needed(risk, conf=0.95):
    """The fewest independent trials n with (1 - risk)^n <= 1 - conf: with zero events, the
    one-sided Clopper-Pearson upper bound at conf is then at most `risk` (about 3/risk at 95 %)."""
    if not 0 < risk < 1:
        raise ValueError("risk: expected 0 < risk < 1")
    n = max(1, math.ceil(math.log(1 - conf) / math.log1p(-risk)))
    while n > 1 and (1 - risk) ** (n - 1) <= 1 - conf:  # the float log may overshoot by one
        n -= 1
    while (1 - risk) ** n > 1 - conf:
        n += 1
    return n


# ---------------------------------------------------------------------------------------------
# Counting what was measured: seeds that change nothing, identical sweeps, correlated frames


def is_timing(column):
    """The timing columns of frames.csv (t_fe_ms, t_match_ms, t_lm_ms, t_acq_ms, any later
    t_*_ms): measurements, not results (tests/sim/frames_csv.h WithoutTimings)."""
    return column.startswith("t_") and column.endswith("_ms")


def seed_sources(scene):
    """What the seed of `mvrp sweep --seed` drives in a resolved scene (scene.json, `mvrp scene`):
    a list of (key, text). The seed replaces the master, sensor and prior seeds; of the scene's
    options only the sensor's read noise and the prior's noise draw from them (strobes and
    flicker have fixed phases, a turbulent flight is a recorded CSV, acquisition's sampler has a
    fixed seed). Empty: every seed gives the same sweep."""
    out = []
    sigma = ((scene.get("render") or {}).get("sensor") or {}).get("noise_sigma", 0) or 0
    if sigma > 0:
        out.append(("render.sensor.noise_sigma", f"the sensor noise ({g(sigma)} DN) of every frame"))
    prior = scene.get("prior") or {}
    if prior.get("source", "truth_noise") == "truth_noise" and any(
            v > 0 for v in prior.get("sigma", [0])):
        out.append(("prior", "the GPS/INS prior of the first frame"))
    return out


def seed_note(sources):
    if not sources:
        return "the seed drives nothing: every seed gives the same sweep"
    if [k for k, _ in sources] == ["prior"]:
        return ("the seed drives only the GPS/INS prior of the first frame (no random source "
                "beyond it): sweeps may converge to the same frames")
    return "the seed drives " + " and ".join(t for _, t in sources)


def _last_unit(text):
    """The value of one unit in the last printed digit of a decimal number ("1.25" -> 0.01,
    "3e-05" -> 1e-05), or None when the cell is not one (an integer, a count or a flag, is
    compared as text)."""
    try:
        float(text)
    except ValueError:
        return None
    if not any(c in text for c in ".eE"):
        return None
    mant, _, exp = text.lower().partition("e")
    decimals = len(mant.partition(".")[2])
    return 10.0 ** ((int(exp) if exp else 0) - decimals)


def same_cells(a, b):
    """Two frames.csv cells the same: equal text, or decimal numbers within one unit of their last
    printed digit (the same value rounded after a float difference in the 7th digit)."""
    if a == b:
        return True
    ua, ub = _last_unit(a), _last_unit(b)
    if ua is None or ub is None:
        return False
    return abs(float(a) - float(b)) <= 1.5 * max(ua, ub)


def same_chain(ra, rb):
    """Two sweeps' rows of one detector and estimator the same (timing columns aside)."""
    if len(ra) != len(rb):
        return False
    for x, y in zip(ra, rb):
        if x.keys() != y.keys():
            return False
        for k, v in x.items():
            if not is_timing(k) and not same_cells(v, y[k]):
                return False
    return True


def distinct_classes(chains):
    """chains: per sweep, its rows. Returns per sweep the index of the first sweep it is the same
    as (itself when it is the first of its kind): greedy in sweep order, so deterministic."""
    reps, cls = [], []
    for i, rows in enumerate(chains):
        for r in reps:
            if same_chain(chains[r], rows):
                cls.append(r)
                break
        else:
            reps.append(i)
            cls.append(i)
    return cls


def integrated_time(x):
    """The integrated autocorrelation time tau = 1 + 2 sum_k rho_k of a series, by Geyer's initial
    positive sequence: the sums Gamma_m = rho_2m + rho_2m+1 of the sample autocorrelation are
    added while positive and made non-increasing, tau = -1 + 2 sum Gamma_m. Clamped to [1, n]: a
    series no more correlated than white noise counts n trials, a constant one (or one that never
    decorrelates) one. n_eff = n / tau, the block length of the block bootstrap ceil(tau)."""
    import numpy as np
    v = np.asarray(x, dtype=float)
    n = len(v)
    if n < 2:
        return 1.0
    v = v - v.mean()
    c0 = float(v @ v) / n
    if c0 <= 1e-300 * n or not np.isfinite(c0):
        return float(n)
    m = 1 << (2 * n - 1).bit_length()
    f = np.fft.rfft(v, m)
    acf = np.fft.irfft(f * np.conj(f), m)[:n] / n / c0
    tau, prev = -1.0, math.inf
    for k in range(0, n - 1, 2):
        gamma = float(acf[k] + acf[k + 1])
        if gamma <= 0:
            break
        prev = min(prev, gamma)
        tau += 2 * prev
    return float(min(max(tau, 1.0), n))


def neff_bound(k, n, n_eff, conf=0.95):
    """The Clopper-Pearson upper bound per independent trial: n' = floor(n_eff) trials and the
    events scaled with them, k' = min(n', ceil(k n' / n)) (rounded up: never fewer events per
    trial than measured). Returns (k', n', bound)."""
    nn = int(math.floor(n_eff + 1e-9))
    kk = min(nn, math.ceil(k * nn / n - 1e-9)) if n else 0
    return kk, nn, clopper_pearson_upper(kk, nn, conf)


def block_bootstrap_mean(sweeps, blocks, rng, b=2000):
    """95 % interval of the mean over sweeps of each sweep's per-frame mean (a rate when the values
    are 0/1), resampling the sweeps with replacement and, within each, moving blocks of
    `blocks[i]` consecutive frames (from the series' autocorrelation)."""
    import numpy as np
    reps = []
    for v, L in zip(sweeps, blocks):
        v = np.asarray(v, dtype=float)
        n = len(v)
        L = int(min(max(L, 1), n))
        nb = -(-n // L)
        starts = rng.integers(0, n - L + 1, size=(b, nb))
        idx = (starts[:, :, None] + np.arange(L)).reshape(b, nb * L)[:, :n]
        reps.append(v[idx].mean(axis=1))
    reps = np.array(reps)  # sweeps x b
    s = len(sweeps)
    pick = rng.integers(0, s, size=(b, s)) if s > 1 else np.zeros((b, 1), dtype=int)
    means = reps[pick, np.arange(b)[:, None]].mean(axis=1)
    return float(np.percentile(means, 2.5)), float(np.percentile(means, 97.5))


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


def read_scene(path):
    """The resolved scene a sweep ran (its scene.json), or {} when it has none."""
    try:
        with open(os.path.join(path, "scene.json")) as f:
            return json.load(f)
    except (OSError, ValueError):
        return {}


def chain_stats(rows):
    """One sweep's chain (one detector and estimator): its rows with an estimate, their |error|
    per axis and position error, and tau of the position error series (frames in order)."""
    import numpy as np
    rows = [r for r in rows if r["x_est"]]  # rows without any estimate have no error
    if not rows:
        return None
    errs = np.array([abs_errors(r) for r in rows])
    pos = np.sqrt((errs[:, :3] ** 2).sum(axis=1))
    return rows, errs, pos, integrated_time(pos)


def load_campaign(d, tasks):
    """condition -> {"sweeps": [task], "chains": (detector, estimator) -> [rows per sweep],
    "distinct": (detector, estimator) -> [sweep index per sweep: the first sweep it equals],
    "whole": [the first sweep each sweep equals in every chain], "sources": seed_sources}."""
    conds, order = {}, []
    for t in tasks:
        c = conds.get(t["condition"])
        if c is None:
            run0 = os.path.join(d, "runs", t["id"])
            c = conds[t["condition"]] = {"sweeps": [], "chains": {},
                                         "sources": seed_sources(read_scene(run0))}
            order.append(t["condition"])
        i = len(c["sweeps"])
        c["sweeps"].append(t)
        for key, rows in read_run(os.path.join(d, "runs", t["id"])).items():
            c["chains"].setdefault(key, {})[i] = rows
    for c in conds.values():
        n = len(c["sweeps"])
        c["chains"] = {k: [v.get(i, []) for i in range(n)] for k, v in c["chains"].items()}
        c["distinct"] = {k: distinct_classes(v) for k, v in c["chains"].items()}
        sig = [tuple(c["distinct"][k][i] for k in sorted(c["distinct"])) for i in range(n)]
        c["whole"] = [sig.index(s) for s in sig]
    return conds, order


def duplicate_note(c):
    """One sentence on the sweeps of a condition that gave the same frames.csv, or ""."""
    n = len(c["sweeps"])
    distinct = sorted(set(c["whole"]))
    if len(distinct) == n:
        return ""
    if len(distinct) == 1:
        return (f"all {n} sweeps give the same frames.csv (timing columns aside, numbers to the "
                "last printed digit): counted once")
    dup = n - len(distinct)
    return (f"{dup} of {n} sweeps repeat the frames.csv of an earlier one (timing columns aside, "
            f"numbers to the last printed digit): {len(distinct)} distinct sweeps counted")


def merge(d, quiet=False):
    """DIR/merged/: merged.csv and merged.md (per condition, detector and estimator), timings.csv,
    envelope_<n>.png, cdf_<n>.png and metric_<key>.png. Counts and intervals use each chain's
    distinct sweeps only (a sweep whose rows equal an earlier one's counts once); the HMI and
    misleading bounds are given per `ok` frame, per independent trial (the frames' effective
    sample size) and per sweep. Returns load_campaign's conditions and their order."""
    import numpy as np
    tasks = read_tasks(d)
    missing = [t for t in tasks if not is_done(d, t["id"])]
    if missing:
        report_failures(d, tasks)
        fail(f"{d}: {len(missing)} of {len(tasks)} tasks not done "
             f"({', '.join(t['id'] for t in missing[:10])}{' ...' if len(missing) > 10 else ''}); "
             "run or submit the campaign again to complete them", 1)
    conds, order = load_campaign(d, tasks)
    rng = np.random.default_rng(20261214)
    metrics = [f"e_{a}" for a in AXES] + ["e_pos", "n_miss", "availability"]
    header = ["condition", "detector", "estimator", "sweeps", "frames"]
    for m in metrics:
        header += [f"{m}_mean", f"{m}_sd", f"{m}_ci_lo", f"{m}_ci_hi"]
    for a in AXES + ["pos"]:
        header += [f"{a}_p50", f"{a}_p95", f"{a}_p99", f"{a}_max"]
    header += ["ok", "hmi", "hmi_ub95", "misleading", "misleading_ub95", "first_fix_prompt",
               "sweeps_wrong_ok", "sweeps_run", "seed_drives", "tau_mean", "block_max", "n_eff",
               "hmi_eff", "hmi_ub95_eff", "misleading_eff", "misleading_ub95_eff",
               "sweeps_with_ok", "sweeps_hmi", "hmi_ub95_sweep", "misleading_ub95_sweep"]
    lines = [header]
    timing_lines = [["condition", "detector", "estimator", "frames", "t_fe_ms_mean",
                     "t_match_ms_mean", "t_lm_ms_mean"]]
    with open(os.path.join(d, "campaign.json")) as f:
        name = json.load(f).get("name", "")
    n_distinct = sum(len(set(conds[c]["whole"])) for c in order)
    md = [f"# Campaign {name}: {len(tasks)} sweeps, {n_distinct} distinct\n",
          "Counts and intervals use each condition's distinct sweeps: a sweep whose frames.csv "
          "rows of a detector and estimator equal an earlier sweep's (timing columns aside, "
          "numbers to one unit of their last printed digit) counts once. Mean over sweeps of "
          "each sweep's mean |error| (m, deg), with its bootstrap 95 % interval (sweeps "
          "resampled); p95 and p99 of the per-frame position error (m); availability = share of "
          "`ok` frames, its interval from a block bootstrap (sweeps resampled, and within each "
          "moving blocks of ceil(τ) consecutive frames).\n",
          "Integrity: HMI and misleading as k/n (one-sided 95 % Clopper–Pearson upper bound on "
          "the rate), n being the sample size the bound counts: per `ok` frame (n = `ok` "
          "frames, each frame taken as an independent trial); per independent trial (n = "
          "n_eff = Σ over the sweeps of their `ok` frames / τ, rounded down, τ the integrated "
          "autocorrelation time of the sweep's position error series (Geyer's initial positive "
          "sequence), k scaled to k·n/`ok` rounded up); per sweep (n = sweeps with an `ok` "
          "frame, k = those with an HMI, or a misleading, `ok` frame). The two estimators are "
          "separate rows, never pooled.\n"]
    envelopes, distinct_groups = {}, {}
    for cond in order:
        c = conds[cond]
        note = seed_note(c["sources"])
        dup = duplicate_note(c)
        if dup and not quiet:
            print(f"{TOOL}: {cond}: {dup} ({note})", file=sys.stderr)
        md += [f"\n## {cond}\n", f"{note[0].upper()}{note[1:]}." + (f" {dup[0].upper()}{dup[1:]}."
                                                                    if dup else "") + "\n",
               "| detector | estimator | sweeps | e_y (m) | e_z (m) | e_θ (°) | pos p95 | pos p99 | "
               "availability | first fix ≤ 1 frame late |",
               "|---|---|---|---|---|---|---|---|---|---|"]
        integ_md = ["", "| detector | estimator | `ok` frames | τ (frames) | HMI per `ok` frame | "
                    "HMI per independent trial | HMI per sweep | misleading per `ok` frame | "
                    "misleading per independent trial | misleading per sweep |",
                    "|---|---|---|---|---|---|---|---|---|---|"]
        any_integrity = False
        for (det, est), chains in sorted(c["chains"].items()):
            cls = c["distinct"][(det, est)]
            sweeps = [rows for i, rows in enumerate(chains) if cls[i] == i]
            distinct_groups.setdefault(cond, {})[(det, est)] = sweeps
            per_sweep = {m: [] for m in metrics}
            pooled = [[] for _ in range(7)]
            ok = hmi = mis = 0
            frames = 0
            t_sum = [0.0, 0.0, 0.0]
            has_integrity = "hmi" in (chains[0][0] if chains and chains[0] else {})
            prompt = wrong_sweeps = 0
            taus, n_eff, oks_series, blocks = [], 0.0, [], []
            sweeps_ok = sweeps_hmi = 0
            for rows in sweeps:
                # Acquisition: the first ok within one frame of the first frame with four visible
                # beacons (frames counted as rows); a sweep with any misleading ok is a wrong lock.
                four = next((i for i, r in enumerate(rows) if int(r["n_visible"]) >= 4), None)
                first = next((i for i, r in enumerate(rows) if r["status"] == "ok"), None)
                prompt += four is not None and first is not None and first <= four + 1
                wrong_sweeps += any(r.get("misleading") == "1" for r in rows)
                st = chain_stats(rows)
                if st is None:
                    continue
                rows, errs, pos, tau = st
                for i, a in enumerate(AXES):
                    per_sweep[f"e_{a}"].append(errs[:, i].mean())
                    pooled[i].extend(errs[:, i])
                pooled[6].extend(pos)
                per_sweep["e_pos"].append(pos.mean())
                per_sweep["n_miss"].append(np.mean([float(r["n_miss"]) for r in rows]))
                oks = [r["status"] == "ok" for r in rows]
                per_sweep["availability"].append(np.mean(oks))
                oks_series.append(oks)
                blocks.append(math.ceil(tau - 1e-9))
                taus.append(tau)
                n_eff += sum(oks) / tau
                ok += sum(oks)
                sweeps_ok += any(oks)
                if has_integrity:
                    h = sum(int(r["hmi"]) for r in rows)
                    hmi += h
                    sweeps_hmi += h > 0
                    mis += sum(int(r["misleading"]) for r in rows)
                frames += len(rows)
                if est == "mvrp":
                    env = envelopes.setdefault(cond, {}).setdefault(det, {})
                    for r, p in zip(rows, pos):
                        env.setdefault(int(r["frame"]), []).append(p)
            for i, rows in enumerate(chains):  # timings: every sweep run (measurements)
                for r in rows:
                    if r["x_est"]:
                        for j, col in enumerate(("t_fe_ms", "t_match_ms", "t_lm_ms")):
                            t_sum[j] += float(r[col])
            t_frames = sum(1 for rows in chains for r in rows if r["x_est"])
            cells = [cond, det, est, str(len(sweeps)), str(frames)]
            stats = {}
            for m in metrics:
                v = per_sweep[m]
                if not v:
                    v = [math.nan]
                mean = float(np.mean(v))
                sd = float(np.std(v, ddof=1)) if len(v) > 1 else 0.0
                if m == "availability" and oks_series:
                    lo, hi = block_bootstrap_mean(oks_series, blocks, rng)
                else:
                    lo, hi = bootstrap_ci(v, rng)
                stats[m] = (mean, lo, hi)
                cells += [g(mean), g(sd), g(lo), g(hi)]
            pct = {}
            for i, a in enumerate(AXES + ["pos"]):
                q = np.percentile(pooled[i], [50, 95, 99]) if pooled[i] else [math.nan] * 3
                pct[a] = q
                cells += [g(q[0]), g(q[1]), g(q[2]),
                          g(float(np.max(pooled[i])) if pooled[i] else math.nan)]
            tau_mean = float(np.mean(taus)) if taus else math.nan
            sources = ";".join(k for k, _ in c["sources"]) or "none"
            extra = [str(len(chains)), sources, g(tau_mean), str(max(blocks, default=0)),
                     g(n_eff)]
            if has_integrity:
                any_integrity = True
                hub, mub = clopper_pearson_upper(hmi, ok), clopper_pearson_upper(mis, ok)
                hk, hn, hub_e = neff_bound(hmi, ok, n_eff)
                mk, mn, mub_e = neff_bound(mis, ok, n_eff)
                hub_s = clopper_pearson_upper(sweeps_hmi, sweeps_ok)
                mub_s = clopper_pearson_upper(wrong_sweeps, sweeps_ok)
                cells += [str(ok), str(hmi), g(hub), str(mis), g(mub)]
                extra += [str(hk), g(hub_e), str(mk), g(mub_e), str(sweeps_ok), str(sweeps_hmi),
                          g(hub_s), g(mub_s)]
                integ_md.append(
                    f"| {det} | {est} | {ok} | {tau_mean:.1f} | {hmi}/{ok} ({hub:.2g}) | "
                    f"{hk}/{hn} ({hub_e:.2g}) | {sweeps_hmi}/{sweeps_ok} ({hub_s:.2g}) | "
                    f"{mis}/{ok} ({mub:.2g}) | {mk}/{mn} ({mub_e:.2g}) | "
                    f"{wrong_sweeps}/{sweeps_ok} ({mub_s:.2g}) |")
            else:
                cells += [str(ok), "", "", "", ""]
                extra += [""] * 8
            cells += [str(prompt), str(wrong_sweeps)] + extra
            lines.append(cells)
            timing_lines.append([cond, det, est, str(t_frames)] +
                                [g(s / max(t_frames, 1)) for s in t_sum])

            def ci(m, digits=3):
                mean, lo, hi = stats[m]
                return f"{mean:.{digits}f} [{lo:.{digits}f}, {hi:.{digits}f}]"
            shown = f"{len(sweeps)}" if len(sweeps) == len(chains) else \
                f"{len(sweeps)} of {len(chains)}"
            md.append(f"| {det} | {est} | {shown} | {ci('e_y')} | {ci('e_z')} | "
                      f"{ci('e_theta')} | {pct['pos'][1]:.3f} | {pct['pos'][2]:.3f} | "
                      f"{ci('availability')} | {prompt}/{len(sweeps)} |")
        if any_integrity:
            md += integ_md
    with sweeplib.staged(TOOL, os.path.join(d, "merged"), True) as staging:
        write_atomic(os.path.join(staging, "merged.csv"), csv_text(lines))
        write_atomic(os.path.join(staging, "merged.md"), "\n".join(md) + "\n")
        write_atomic(os.path.join(staging, "timings.csv"), csv_text(timing_lines))
        plot(staging, tasks, order, distinct_groups, envelopes)
    print(f"{TOOL}: merged {len(tasks)} sweeps ({n_distinct} distinct) into "
          f"{os.path.join(d, 'merged')}", file=sys.stderr)
    return conds, order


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
                errs = [np.mean([np.sqrt(sum(e ** 2 for e in abs_errors(r)[:3])) for r in rows
                                 if r["x_est"]])  # rows without an estimate have no error
                        for c in order if settings[c].get(key) == v
                        for rows in groups[c].get((det, "mvrp"), [])
                        if any(r["x_est"] for r in rows)]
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
    tasks = plan(load_spec(args.campaign), d, args.mvrp, args.force, where=args.campaign)
    left = run_local(d, tasks, args.mvrp, args.jobs, args.quiet)
    if left:
        n = report_failures(d, tasks)
        fail(f"{len(left)} of {len(tasks)} tasks not done ({n} failed); run again to retry them", 1)
    if not args.no_merge:
        merge(d)


def cmd_submit(args):
    d = os.path.abspath(args.dir)
    tasks = plan(load_spec(args.campaign), d, args.mvrp, args.force, where=args.campaign)
    array_id, merge_id = submit(d, tasks, args.mvrp, args)
    print(json.dumps({"array": array_id, "merge": merge_id}))


def budget_rows(d):
    """merged.csv of a merged campaign directory, as dicts."""
    path = os.path.join(d, "merged", "merged.csv")
    if not os.path.isfile(path):
        fail(f"{d}: no merged/merged.csv (`campaign.py merge {d}` writes it)")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if rows and "n_eff" not in rows[0]:
        fail(f"{path}: merged before effective sample sizes were counted; merge it again")
    return rows


def cmd_plan(args):
    """The trial budget: how many independent trials a zero-event bound at the target risk needs
    and, from a merged campaign's effective sample sizes, how many sweeps of each condition."""
    risk, conf = args.target_risk, args.confidence
    if not 0 < risk < 1 or not 0 < conf < 1:
        fail("--target-risk and --confidence: expected values in (0, 1)")
    need = trials_needed(risk, conf)
    out = [f"target risk {risk:g} at {100 * conf:g} % confidence: {need} independent trials with "
           f"zero events (the fewest n with (1 - {risk:g})^n <= {1 - conf:g}: the one-sided "
           "Clopper–Pearson upper bound with 0 events)"]
    if args.dir:
        d = os.path.abspath(args.dir)
        rows = [r for r in budget_rows(d)
                if (not args.condition or r["condition"] in args.condition)
                and (not args.detector or r["detector"] in args.detector)
                and (not args.estimator or r["estimator"] == args.estimator)]
        if not rows:
            fail(f"{d}: no merged row matches --condition, --detector and --estimator")
        out += ["", f"From {os.path.join(d, 'merged', 'merged.csv')}: independent trials (n_eff "
                "of the `ok` frames) per distinct sweep, and the sweeps of each condition the "
                "bound needs (each estimator on its own; per `ok` frame: what counting every `ok` "
                "frame as a trial would claim).", "",
                "| condition | detector | estimator | sweeps (distinct/run) | ok frames per sweep | "
                "n_eff per sweep | sweeps needed (per independent trial) | "
                "sweeps needed (per ok frame) | note |", "|---|---|---|---|---|---|---|---|---|"]
        worst = {}
        for r in rows:
            s, run = int(r["sweeps"]), int(r["sweeps_run"])
            ok, n_eff = float(r["ok"] or 0), float(r["n_eff"] or 0)
            note = ""
            if r["seed_drives"] == "none" or (s == 1 and run > 1):
                note = ("seeds add nothing (every seed gives the same sweep): vary the scene or "
                        "settings")
                sweeps_eff = sweeps_ok = "–" if n_eff <= 0 else (
                    "1" if n_eff >= need else "never")
            elif n_eff <= 0:
                note = "no `ok` frame: no bound from this row"
                sweeps_eff = sweeps_ok = "–"
            else:
                sweeps_eff = str(math.ceil(need * s / n_eff - 1e-9))
                sweeps_ok = str(math.ceil(need * s / ok - 1e-9))
                if r["seed_drives"] == "prior":
                    note = "the seed drives only the prior"
                cur = worst.get(r["condition"])
                if cur is None or int(sweeps_eff) > cur[0]:
                    worst[r["condition"]] = (int(sweeps_eff), r["detector"], r["estimator"])
            out.append(f"| {r['condition']} | {r['detector']} | {r['estimator']} | {s}/{run} | "
                       f"{ok / max(s, 1):.1f} | {n_eff / max(s, 1):.2f} | {sweeps_eff} | "
                       f"{sweeps_ok} | {note} |")
        if worst:
            total = sum(v[0] for v in worst.values())
            out += ["", f"Every row above within the target: {total} sweeps in all "
                    f"({len(worst)} condition{'s' * (len(worst) > 1)}; seeds: {{from: 1, count: N}}"
                    " with N per condition: " + ", ".join(f"{c} {v[0]} ({v[1]}, {v[2]})"
                                                          for c, v in sorted(worst.items())) +
                    f"). A bound per sweep (an approach with no HMI frame) needs {need} distinct "
                    "sweeps per condition."]
    print("\n".join(out))


def cmd_status(args):
    d = os.path.abspath(args.dir)
    tasks = read_tasks(d)
    left = pending(d, tasks)
    n = report_failures(d, tasks)
    print(f"{len(tasks)} tasks: {len(tasks) - len(left)} done, {n} failed, "
          f"{len(left) - n} not run")
    sys.exit(0 if not left else 1)


class Parser(argparse.ArgumentParser):
    """argparse whose errors are one line (and exit status 2), not the usage and the error."""

    def error(self, message):
        sub = self.prog.removeprefix(TOOL).strip()
        fail(f"{sub + ': ' if sub else ''}{message} (see {self.prog} --help)")


def check_counts(args):
    """The numeric options' ranges, before anything is read or written."""
    for name, least, what in (("jobs", 1, "at least 1"), ("tasks_per_job", 1, "at least 1"),
                              ("throttle", 0, "0 (no throttle) or more"),
                              ("per", 1, "at least 1"), ("chunk", 0, "0 or more")):
        v = getattr(args, name, None)
        if v is not None and v < least:
            fail(f"--{name.replace('_', '-')}: expected {what}, got {v}")


def main():
    ap = Parser(description=__doc__.split("\n")[1])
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
    pp = sub.add_parser("plan", help="the trial budget of a zero-event bound at a target risk")
    pp.add_argument("dir", nargs="?", help="a merged campaign: its effective sample sizes")
    pp.add_argument("--target-risk", type=float, required=True)
    pp.add_argument("--confidence", type=float, default=0.95)
    pp.add_argument("--condition", action="append", help="only this condition (repeatable)")
    pp.add_argument("--detector", action="append", help="only this detector (repeatable)")
    pp.add_argument("--estimator", choices=["mvrp", "solvepnp"])
    tp = sub.add_parser("task", help="run tasks by id (what the engines call)")
    tp.add_argument("dir")
    tp.add_argument("ids", nargs="*")
    tp.add_argument("--mvrp", default=sweeplib.DEFAULT_MVRP)
    tp.add_argument("--list")
    tp.add_argument("--chunk", type=int)
    tp.add_argument("--per", type=int, default=1)
    args = ap.parse_args()
    check_counts(args)
    if hasattr(args, "mvrp"):
        args.mvrp = os.path.abspath(args.mvrp)
    {"run": cmd_run, "submit": cmd_submit, "status": cmd_status,
     "merge": lambda a: merge(os.path.abspath(a.dir)), "task": cmd_task,
     "plan": cmd_plan}[args.command](args)


if __name__ == "__main__":
    sweeplib.run_main(TOOL, main)
