#!/usr/bin/env python3
"""A mutation fuzzer of campaign files (scripts/campaign.py), the Python counterpart of the
libFuzzer targets beside it (scripts/fuzz.sh runs it as the target fuzz_campaign).

    /usr/bin/python3 tests/fuzz/fuzz_campaign.py [SECONDS] [--runs N] [--seed S]
        [--artifact-prefix PREFIX]
    /usr/bin/python3 tests/fuzz/fuzz_campaign.py --input FILE...   # rerun reproducers

Deterministic for a seed: each input is a seed of tests/fuzz/corpus/fuzz_campaign/ (the seeds
first, unchanged) with one to four mutations (bit flips, bytes and YAML tokens of a dictionary
inserted or put in place, ranges deleted or repeated, numbers replaced, lines repeated, splices of
two inputs); a mutant with an outcome not seen before (the refusal's message, its numbers aside,
or a successful plan) joins the corpus. Each input is written as a campaign file at the corpus's
depth in a work directory whose scenes/ and assets/ are the repository's (so the seeds' scene
paths, ../../../../scenes/paper.yaml, resolve) and goes through what planning does before it runs
`mvrp scene`: campaign.load_spec, make_tasks (with its task-count bound), tasks.csv's text and
campaign.json's. It must either succeed, silently, within the limits (at most MAX_TASKS tasks), or
exit with status 2 and exactly one line on stderr that starts with `campaign.py: FILE`. Anything
else fails the run: another exception (a traceback), another exit status or stderr, an input
taking more than 5 s, or the process's peak RSS above 1 GiB (its address space is limited to
3 GiB, so a blow-up is a MemoryError, not the machine's swap). The failing input is written to
PREFIX<sha1> (default build-fuzz/artifacts/fuzz_campaign-) and the run stops, exit status 1.
SECONDS defaults to MVRP_FUZZ_SECONDS (30); with --runs alone the run is N inputs, untimed.
The last line is the summary scripts/fuzz.sh prints.
"""
import argparse
import contextlib
import hashlib
import io
import json
import os
import random
import re
import resource
import shutil
import signal
import sys
import tempfile
import time
import traceback

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
NAME = "fuzz_campaign"
CORPUS = os.path.join(HERE, "corpus", NAME)
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import campaign  # noqa: E402

TIME_LIMIT_S = 5
RSS_LIMIT_KB = 1 << 20  # 1 GiB
ADDRESS_SPACE = 3 << 30
MAX_INPUT = 64 << 10
MAX_CORPUS = 2000

TOKENS = [
    b"scenes: ", b"seeds: ", b"grid: ", b"set: ", b"detectors: ", b"frames: ", b"name: ",
    b"conditions: ", b"points: ", b"from: ", b"count: ", b"scene: ", b"estimator.t1_px: ",
    b"render.sensor.noise_sigma: ", b"prior.sigma: ", b"../../../../scenes/paper.yaml",
    b"../../../../scenes/night.yaml", b"../fuzz_scene/paper.yaml", b"/dev/zero", b"/tmp",
    b"../../../../scenes", b"../../../../scenes/campaigns/../paper.yaml",
    b"&a ", b"*a", b"&b ", b"*b", b"<<: ", b"<<: *a", b"!!binary ", b"!!set ", b"!!omap ",
    b"!!pairs ", b"!!python/object:os.system ", b"!!int ", b"!!str ", b"!!float ", b"!!map ",
    b"!!seq ", b"!!null ", b"!!bool ", b"!!timestamp ", b"!<tag:yaml.org,2002:str> ", b"---\n",
    b"...\n", b"? ", b"- ", b"{", b"}", b"[", b"]", b", ", b": ", b"|\n  ", b">-\n  ", b"'",
    b'"', b"#", b"%YAML 1.1\n", b"%TAG ! tag:x,2002:\n", b"~", b"null", b"true", b"false",
    b"yes", b"on", b"2020-01-01", b"2020-13-45", b"2001-12-14t21:59:43.10-05:00", b".inf",
    b"-.inf", b".nan", b"0x1F", b"0o17", b"0b101", b"1_000", b"190:20:30", b"1e9", b"1.0e+9",
    b"-1", b"0", b"100000", b"100001", b"999999999999999999", b"1000000000000000000",
    b"99999999999999999999999999", b"\xef\xbb\xbf", b"\xff\xfe", b"\x00", b"\t", b"\r\n",
    b"\xe2\x80\xa8", b"\xc2\x85", b"\x1b[2J", b"\\n", b"\\x00", b"\xc3\x28", b"\xed\xa0\x80",
    b"all", b"harris,susan,fast", b'"0:70:35"', b"0:70:5", b"\n  ", b"\n- ", b"\n",
]
NUMBERS = [b"0", b"1", b"-1", b"2", b"7", b"100000", b"100001", b"65536", b"1e9", b"1.0e+9",
           b"999999999999999999", b"1000000000000000000", b"4294967296", b"true", b".nan",
           b"1" * 5000, b"0x7fffffffffffffff", b"3.5", b"1_000_000"]


class Hang(BaseException):
    """An input ran past TIME_LIMIT_S (raised by the interval timer, through any except)."""


def on_alarm(signum, frame):
    raise Hang()


class Failure(Exception):
    pass


def mutate(rng, data, corpus):
    for _ in range(rng.randint(1, 4)):
        op = rng.randrange(9)
        n = len(data)
        pos = rng.randint(0, n)
        if op == 0 and n:  # flip a bit
            i = rng.randrange(n)
            data = data[:i] + bytes([data[i] ^ (1 << rng.randrange(8))]) + data[i + 1:]
        elif op == 1 and n:  # a byte that means something to YAML
            i = rng.randrange(n)
            data = data[:i] + bytes([rng.choice(b"\x00\n:[]{}&*!-\"'#|>?%@` \t,\xff\x85")]) + \
                data[i + 1:]
        elif op == 2:  # insert a token
            data = data[:pos] + rng.choice(TOKENS) + data[pos:]
        elif op == 3 and n:  # a token in place of a range
            end = min(n, pos + rng.randint(1, 16))
            data = data[:pos] + rng.choice(TOKENS) + data[end:]
        elif op == 4 and n:  # delete a range
            end = min(n, pos + rng.randint(1, 64))
            data = data[:pos] + data[end:]
        elif op == 5 and n:  # repeat a range
            end = min(n, pos + rng.randint(1, 64))
            data = data[:pos] + data[pos:end] * rng.randint(2, 16) + data[pos:]
        elif op == 6:  # a number in place of a number
            spans = [m.span() for m in re.finditer(rb"-?[0-9][0-9_.e+]*", data)]
            if spans:
                a, b = rng.choice(spans)
                data = data[:a] + rng.choice(NUMBERS) + data[b:]
        elif op == 7:  # repeat or drop a line
            lines = data.split(b"\n")
            i = rng.randrange(len(lines))
            if rng.random() < 0.5:
                lines.insert(i, lines[i])
            else:
                del lines[i]
            data = b"\n".join(lines)
        else:  # splice with another input
            other = rng.choice(corpus)
            data = data[:pos] + other[rng.randint(0, len(other)):]
    return data[:MAX_INPUT]


def outcome(path, data):
    """Runs one input; returns its outcome's signature, or raises Failure."""
    with open(path, "wb") as f:
        f.write(data)
    err = io.StringIO()
    signal.setitimer(signal.ITIMER_REAL, TIME_LIMIT_S)
    try:
        with contextlib.redirect_stderr(err):
            spec = campaign.load_spec(path)
            tasks = campaign.make_tasks(spec, path)
            text = campaign.tasks_csv(tasks)
            json.dumps(spec, indent=1)
    except SystemExit as e:
        lines = err.getvalue().splitlines()
        if e.code != 2:
            raise Failure(f"exit status {e.code!r} (expected 2): {err.getvalue()!r}")
        if len(lines) != 1 or not lines[0].startswith(f"{campaign.TOOL}: {path}"):
            raise Failure(f"expected one line starting with '{campaign.TOOL}: {path}' on stderr, "
                          f"got {err.getvalue()!r}")
        message = lines[0][len(campaign.TOOL) + len(path) + 2:]
        return "refused" + re.sub(r"[0-9]+", "#", message)[:48]
    except Hang:
        raise Failure(f"took more than {TIME_LIMIT_S} s")
    except Exception:
        trace = traceback.format_exc(limit=-4).strip().replace("\n", " | ")
        raise Failure("an exception: " + trace)
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
    if err.getvalue():
        raise Failure(f"planned, but wrote to stderr: {err.getvalue()!r}")
    if not 0 < len(tasks) <= campaign.MAX_TASKS or not text.startswith("id,"):
        raise Failure(f"planned {len(tasks)} tasks (expected 1 to {campaign.MAX_TASKS})")
    return f"planned{min(len(tasks), 10)}"


def work_dir():
    """A directory where an input at tests/fuzz/corpus/fuzz_campaign/ sees the repository's
    scenes, assets and the other corpora."""
    work = tempfile.mkdtemp(prefix="fuzz_campaign_")
    here = os.path.join(work, "tests", "fuzz", "corpus", NAME)
    os.makedirs(here)
    for top in ("scenes", "assets"):
        os.symlink(os.path.join(ROOT, top), os.path.join(work, top))
    for sib in os.listdir(os.path.dirname(CORPUS)):
        if sib != NAME:
            os.symlink(os.path.join(os.path.dirname(CORPUS), sib),
                       os.path.join(work, "tests", "fuzz", "corpus", sib))
    return work, os.path.join(here, "input.yaml")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("seconds", nargs="?", type=float)
    ap.add_argument("--runs", type=int)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--artifact-prefix",
                    default=os.path.join(ROOT, "build-fuzz", "artifacts", NAME + "-"))
    ap.add_argument("--input", nargs="+", help="run these files once each (reproducers)")
    args = ap.parse_args()
    seconds = args.seconds
    if seconds is None and args.runs is None:
        seconds = float(os.environ.get("MVRP_FUZZ_SECONDS", "30"))
    resource.setrlimit(resource.RLIMIT_AS, (ADDRESS_SPACE, ADDRESS_SPACE))
    signal.signal(signal.SIGALRM, on_alarm)
    work, path = work_dir()
    try:
        if args.input:
            bad = 0
            for f in args.input:
                with open(f, "rb") as fh:
                    data = fh.read()
                try:
                    print(f"{f}: {outcome(path, data)}")
                except Failure as e:
                    print(f"{f}: FAILED: {e}")
                    bad += 1
            sys.exit(1 if bad else 0)
        seeds = [os.path.join(CORPUS, n) for n in sorted(os.listdir(CORPUS))]
        corpus = []
        for s in seeds:
            with open(s, "rb") as f:
                corpus.append(f.read())
        rng = random.Random(args.seed)
        seen, runs, start = set(), 0, time.time()
        status = "ok"
        while True:
            if args.runs is not None and runs >= args.runs:
                break
            if seconds is not None and time.time() - start >= seconds:
                break
            data = corpus[runs] if runs < len(seeds) else mutate(rng, rng.choice(corpus), corpus)
            runs += 1
            try:
                sig = outcome(path, data)
                rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
                if rss > RSS_LIMIT_KB:
                    raise Failure(f"peak RSS {rss >> 10} MiB, more than {RSS_LIMIT_KB >> 10} MiB")
            except (Failure, MemoryError) as e:
                os.makedirs(os.path.dirname(args.artifact_prefix) or ".", exist_ok=True)
                artifact = args.artifact_prefix + hashlib.sha1(data).hexdigest()
                with open(artifact, "wb") as f:
                    f.write(data)
                why = e if isinstance(e, Failure) else "a MemoryError"
                print(f"fuzz: {NAME}: input {runs} failed: {why}", file=sys.stderr)
                print(f"fuzz: {NAME}: reproducer {artifact} ({len(data)} bytes); rerun it with "
                      f"/usr/bin/python3 tests/fuzz/{NAME}.py --input {artifact}", file=sys.stderr)
                status = "FAILED"
                break
            if sig not in seen:
                seen.add(sig)
                if runs > len(seeds) and len(corpus) < MAX_CORPUS:
                    corpus.append(data)
        el = time.time() - start
        print(f"fuzz: {NAME}: {runs} execs in {el:.0f} s = {runs / max(el, 1e-9):.0f} execs/s, "
              f"outcomes: {len(seen)}, corpus {len(corpus)} files, {status}")
        sys.exit(0 if status == "ok" else 1)
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
