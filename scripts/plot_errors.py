#!/usr/bin/env python3
"""Error curves of a sweep, like the paper's Figures 4-9, redrawn from any sweep directory.

    MPLBACKEND=Agg /usr/bin/python3 scripts/plot_errors.py DIR [--estimator mvrp]

Reads DIR/frames.csv and writes DIR/errors_{x,y,z,psi,theta,phi}.png (one line per detector) and
DIR/errors.png (all six). Angle errors are wrapped to (-180, 180] degrees. Each plot is written
under a temporary name and renamed, so a failure (disk full) or a signal never leaves a truncated
PNG; a failure prints one line and exits 1, SIGINT/SIGTERM end it without a traceback.

Also the Stanford diagrams of the integrity check (estimator/integrity.h): true position error
against the position protection level, log-log, one point per frame with a covariance, coloured by
status, with the alert limit (DIR/scene.json's estimator.alert_limit_m, else 2 m) as lines and the
count in each region: DIR/stanford_<detector>.png (beside it the NEES of the `ok` frames against
the chi2(6) density) and DIR/stanford.png (every detector).

And the status timeline DIR/timeline.png: one strip per detector, each frame coloured by its
status, the frames whose estimate came from acquisition (estimator/acquisition.h) ticked.

Speed (a sweep's plots cost at most half its own time, docs/sweep.md): matplotlib is imported once
(Agg, no pyplot), frames.csv is read once, every plot is its own Figure, closed after saving, and
the plots are drawn by --jobs worker processes (default: the usable cores, at most 4) forked after
the reading; the log axes are given only the ticks inside their limits (those outside are never
drawn, so the PNGs are the same bytes). A signal to this process ends its workers first and
removes their temporary files; a failing worker ends the others.
"""
import argparse
import contextlib
import csv
import gc
import json
import math
import os
import signal
import sys

import matplotlib

matplotlib.use("Agg")
from matplotlib import colormaps  # noqa: E402
from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402
from matplotlib.ticker import FixedLocator  # noqa: E402

COMPONENTS = [("x", "m", "Figure 4"), ("y", "m", "Figure 5"), ("z", "m", "Figure 6"),
              ("psi", "deg", "Figure 7"), ("theta", "deg", "Figure 8"), ("phi", "deg", "Figure 9")]


def wrap(d):
    return (d + 180.0) % 360.0 - 180.0


def read_rows(path, estimator):
    """The rows of frames.csv for the estimator, read once."""
    with open(path, newline="") as f:
        return [row for row in csv.DictReader(f) if row["estimator"] == estimator]


def new_figure(**kw):
    """A figure outside pyplot (no global state): Agg canvas, freed when dropped."""
    fig = Figure(**kw)
    FigureCanvasAgg(fig)
    return fig


def log_ticks_in_view(ax):
    """Gives each log axis only the ticks of its locators that lie inside the limits (with a margin:
    matplotlib still picks the ones to draw): the ones outside are never drawn, but matplotlib
    would make, place and label a Tick for each on every layout and draw pass."""
    for axis, lim in ((ax.xaxis, ax.get_xlim()), (ax.yaxis, ax.get_ylim())):
        if axis.get_scale() != "log":
            continue
        lo, hi = min(lim) * (1 - 1e-6), max(lim) * (1 + 1e-6)
        axis.set_major_locator(FixedLocator([v for v in axis.get_major_locator()() if lo <= v <= hi]))
        axis.set_minor_locator(FixedLocator([v for v in axis.get_minor_locator()() if lo <= v <= hi]))


def read(rows):
    series = {}
    for row in rows:
        s = series.setdefault(row["detector"], {"frame": [], **{c: [] for c, _, _ in COMPONENTS}})
        s["frame"].append(int(row["frame"]))
        for c, _, _ in COMPONENTS:
            if not row[c + "_est"]:  # no estimate at all (no prior, nothing acquired yet)
                s[c].append(float("nan"))
                continue
            e = float(row[c + "_est"]) - float(row[c])
            s[c].append(wrap(e) if c in ("psi", "theta", "phi") else e)
    return series


def read_timeline(csv_rows):
    """Per detector: (frame, status, acquired) of every row."""
    rows = {}
    for row in csv_rows:
        rows.setdefault(row["detector"], []).append(
            (int(row["frame"]), row["status"], row.get("acquisition") == "acquired"))
    return rows


TIMELINE_COLORS = {"ok": "tab:green", "unavailable": "tab:blue", "unchecked": "tab:orange",
                   "inconsistent": "tab:red", "diverged": "tab:purple", "lost": "0.75",
                   "ambiguous": "tab:brown"}


def draw_timeline(directory, rows, estimator):
    """DIR/timeline.png: one strip per detector, each frame coloured by its status; the frames
    whose estimate came from acquisition marked with a black tick."""
    f = new_figure(figsize=(9, 0.5 + 0.45 * len(rows)))
    ax = f.subplots()
    names = list(rows)
    cells = []
    for y, name in enumerate(names):
        frames = [r[0] for r in rows[name]]
        steps = sorted({b - a for a, b in zip(frames, frames[1:]) if b > a}) or [1]
        w = steps[0]
        for frame, status, acquired in rows[name]:
            cells.append(Rectangle((frame - w / 2, y - 0.4), w, 0.8,
                                   color=TIMELINE_COLORS.get(status, "black"), linewidth=0))
            if acquired:
                ax.plot([frame, frame], [y - 0.45, y + 0.45], color="black", linewidth=0.8)
    # One collection of the cells, drawn in the same order and colours as one patch each (the
    # same pixels), without an artist per frame; no data limits (set_xlim/ylim set them).
    ax.add_collection(PatchCollection(cells, match_original=True), autolim=False)
    lo = min(r[0] for v in rows.values() for r in v)
    hi = max(r[0] for v in rows.values() for r in v)
    ax.set_xlim(lo - 1, hi + 1)
    ax.set_ylim(-0.6, len(names) - 0.4)
    ax.set_yticks(range(len(names)))
    ax.set_yticklabels(names, fontsize=7)
    ax.set_xlabel("frame")
    handles = [Rectangle((0, 0), 1, 1, color=c) for c in TIMELINE_COLORS.values()]
    handles.append(Line2D([0], [0], color="black", linewidth=0.8))
    ax.legend(handles, list(TIMELINE_COLORS) + ["acquired"], fontsize=6, ncol=8,
              loc="upper center", bbox_to_anchor=(0.5, -0.35 if len(names) < 4 else -0.15))
    ax.set_title(f"Status per frame ({estimator}); ticks: estimate from acquisition", fontsize=9)
    f.tight_layout()
    save(f, os.path.join(directory, "timeline.png"), 110)


STATUS_COLORS = {"ok": "tab:green", "unavailable": "tab:blue", "unchecked": "tab:orange",
                 "inconsistent": "tab:red", "diverged": "tab:purple"}


def read_stanford(rows):
    """Per detector: (PL, true error, status) of the rows with a protection level."""
    points = {}
    for row in rows:
        if not row.get("pl_pos_m"):
            continue
        nees = float(row["nees"]) if row.get("nees") else float("nan")
        points.setdefault(row["detector"], []).append(
            (float(row["pl_pos_m"]), float(row["pos_error_m"]), row["status"], nees))
    return points


def nees_panel(ax, pts):
    """The NEES of the `ok` frames against the chi2(6) density it has when the covariance is
    right (log-spaced bins, densities per unit NEES)."""
    vals = [p[3] for p in pts if p[2] == "ok" and p[3] == p[3] and p[3] > 0]
    if not vals:
        ax.text(0.5, 0.5, "no ok frames", ha="center", transform=ax.transAxes)
        return
    lo, hi = min(min(vals), 0.1), max(max(vals), 40.0)
    edges = [lo * (hi / lo) ** (i / 30) for i in range(31)]
    ax.hist(vals, bins=edges, density=True, color="tab:green", alpha=0.6, label="ok frames")
    xs = [lo * (hi / lo) ** (i / 200) for i in range(201)]
    ax.plot(xs, [x * x * math.exp(-x / 2) / 16 for x in xs], color="k", linewidth=1,
            label="χ²(6)")
    mean = sum(vals) / len(vals)
    ax.axvline(mean, color="tab:red", linewidth=1, label=f"mean {mean:.2f} (expected 6)")
    ax.set_xscale("log")
    ax.set_xlabel("NEES of the ok frames")
    ax.set_ylabel("density")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3, which="both")


def alert_limit(directory):
    try:
        with open(os.path.join(directory, "scene.json")) as f:
            return float(json.load(f)["estimator"]["alert_limit_m"])
    except (OSError, KeyError, ValueError, TypeError):
        return 2.0


def stanford(ax, pts, al, by_detector=None):
    """One Stanford diagram; by_detector: {name: pts} to colour by detector instead of status."""
    floor = 1e-4  # log axes: errors and PLs below this are drawn at it
    allpts = pts if by_detector is None else [p for v in by_detector.values() for p in v]
    hi = max([al * 3] + [max(p[0], p[1]) * 2 for p in allpts])
    lo = min([al / 30] + [max(min(p[0], p[1]), floor) / 2 for p in allpts])
    if by_detector is None:
        for status, color in STATUS_COLORS.items():
            xs = [max(p[0], floor) for p in pts if p[2] == status]
            ys = [max(p[1], floor) for p in pts if p[2] == status]
            if xs:
                ax.scatter(xs, ys, s=8, color=color, label=f"{status} ({len(xs)})", alpha=0.7)
    else:
        cmap = colormaps["tab20"]
        for i, (name, v) in enumerate(by_detector.items()):
            ax.scatter([max(p[0], floor) for p in v], [max(p[1], floor) for p in v], s=5,
                       color=cmap(i % cmap.N), label=name, alpha=0.6)
    ax.plot([lo, hi], [lo, hi], color="0.3", linewidth=0.8)
    ax.axvline(al, color="k", linestyle="--", linewidth=0.8)
    ax.axhline(al, color="k", linestyle="--", linewidth=0.8)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(lo, hi)
    ax.set_ylim(lo, hi)
    ax.set_xlabel("position protection level (m)")
    ax.set_ylabel("true position error (m)")
    ax.grid(alpha=0.3, which="both")
    # Region counts (every point; the HMI and misleading counts of the sweep are its `ok` ones).
    normal = sum(1 for p in allpts if p[1] <= p[0] <= al)
    beyond_pl = sum(1 for p in allpts if p[0] <= al and p[0] < p[1] <= al)
    beyond_al = sum(1 for p in allpts if p[0] <= al < p[1])
    unavail = sum(1 for p in allpts if p[0] > al and p[1] <= p[0])
    unavail_beyond = sum(1 for p in allpts if p[0] > al and p[1] > p[0])
    ok_hmi = sum(1 for p in allpts if p[2] == "ok" and p[1] > p[0])
    kw = dict(fontsize=7, bbox=dict(facecolor="white", alpha=0.8, lw=0))
    ax.text(al / 1.3, lo * 1.5, f"error <= PL <= AL\n{normal}", ha="right", **kw)
    ax.text(lo * 1.5, al / 1.5, f"PL < error <= AL\n{beyond_pl}", va="top", **kw)
    ax.text(lo * 1.5, al * 1.3, f"PL <= AL < error\n{beyond_al}", **kw)
    ax.text(al * 1.3, lo * 1.5, f"PL > AL\nerror <= PL\n{unavail}", **kw)
    ax.text(al * 1.3, hi / 1.5, f"PL > AL\nerror > PL\n{unavail_beyond}", va="top", **kw)
    return ok_hmi


def draw_stanford_one(directory, name, pts, al, estimator):
    f = new_figure(figsize=(11, 5))
    ax, ax2 = f.subplots(1, 2)
    hmi = stanford(ax, pts, al)
    ok = sum(1 for p in pts if p[2] == "ok")
    ax.set_title(f"Stanford diagram: {name} ({estimator}); ok {ok}, HMI {hmi}", fontsize=9)
    ax.legend(fontsize=7, loc="center left")
    nees_panel(ax2, pts)
    ax2.set_title(f"NEES: {name} ({estimator})", fontsize=9)
    log_ticks_in_view(ax)
    log_ticks_in_view(ax2)
    f.tight_layout()
    save(f, os.path.join(directory, f"stanford_{name}.png"), 100)


def draw_stanford_all(directory, points, al, estimator):
    f = new_figure(figsize=(8, 6.5))
    ax = f.subplots()
    hmi = stanford(ax, None, al, by_detector=points)
    ax.set_title(f"Stanford diagram, every detector ({estimator}); HMI among ok: {hmi}",
                 fontsize=9)
    ax.legend(fontsize=6, ncol=2, loc="center left")
    log_ticks_in_view(ax)
    f.tight_layout()
    save(f, os.path.join(directory, "stanford.png"), 100)


def draw(ax, series, comp, unit):
    # One colour per base detector (tab20 has enough for every registered one); its +subpix
    # variant dashed, its +fit variant dash-dotted, the oracles dotted.
    bases = sorted({n.split("+")[0] for n in series})
    colors = colormaps["tab20" if len(bases) > 10 else "tab10"]
    for name, s in series.items():
        base = name.split("+")[0]
        style = (":" if name.startswith("oracle") else "--" if "+subpix" in name
                 else "-." if "+fit" in name else "-")
        ax.plot(s["frame"], s[comp], style, color=colors(bases.index(base) % colors.N),
                linewidth=1.2, label=name)
    ax.axhline(0.0, color="0.6", linewidth=0.6)
    ax.set_xlabel("frame")
    ax.set_ylabel(f"error of {comp} ({unit})")
    ax.grid(alpha=0.3)


def draw_errors_one(directory, series, comp, unit, fig, estimator):
    f = new_figure(figsize=(7, 3.6))
    ax = f.subplots()
    draw(ax, series, comp, unit)
    ax.set_title(f"Estimation error of {comp} ({estimator}; cf. paper {fig})")
    ax.legend(fontsize=7, ncol=2)
    f.tight_layout()
    save(f, os.path.join(directory, f"errors_{comp}.png"), 110)


def draw_errors_all(directory, series, estimator):
    f = new_figure(figsize=(12, 9))
    axes = f.subplots(3, 2)
    for ax, (comp, unit, _) in zip(axes.T.flat, COMPONENTS):
        draw(ax, series, comp, unit)
    axes[0][0].legend(fontsize=7, ncol=2)
    f.suptitle(f"Pose estimation error along the trajectory ({estimator})")
    f.tight_layout()
    save(f, os.path.join(directory, "errors.png"), 100)


class PlotError(Exception):
    """A plot that cannot be written: its one-line message."""


def tmp_name(path, pid):
    return os.path.join(os.path.dirname(path), "." + os.path.basename(path) + f".tmp-{pid}")


def save(fig, path, dpi):
    """Writes the figure under a temporary name and renames it (never a truncated PNG)."""
    tmp = tmp_name(path, os.getpid())
    try:
        fig.savefig(tmp, dpi=dpi, format="png")
        os.replace(tmp, path)
    except OSError as e:
        with contextlib.suppress(OSError):
            os.remove(tmp)
        raise PlotError(f"plot_errors.py: {path}: cannot write ({e.strerror or e})") from None


def plan(directory, rows, estimator):
    """The plots as (file, function) pairs, the costly ones first (the workers take them in order)."""
    series = read(rows)
    points = read_stanford(rows)
    timeline = read_timeline(rows)
    jobs = []
    if timeline:
        jobs.append(("timeline.png", lambda: draw_timeline(directory, timeline, estimator)))
    jobs.append(("errors.png", lambda: draw_errors_all(directory, series, estimator)))
    if points:
        al = alert_limit(directory)
        jobs.append(("stanford.png", lambda: draw_stanford_all(directory, points, al, estimator)))
        for name, pts in points.items():
            jobs.append((f"stanford_{name}.png",
                         lambda name=name, pts=pts: draw_stanford_one(directory, name, pts, al,
                                                                      estimator)))
    for comp, unit, fig in COMPONENTS:
        jobs.append((f"errors_{comp}.png", lambda comp=comp, unit=unit, fig=fig: draw_errors_one(
            directory, series, comp, unit, fig, estimator)))
    return [(os.path.join(directory, name), fn) for name, fn in jobs]


class Pool:
    """Forked workers (matplotlib and the rows already loaded, shared copy-on-write) that take the
    plots in order from a pipe. A signal to this process (SIGINT, SIGTERM) or a failing worker
    ends them all and removes their temporary files before this process goes."""

    def __init__(self, jobs, n):
        self.jobs, self.pids, self.main = jobs, [], os.getpid()
        r, w = os.pipe()
        os.write(w, b"".join(i.to_bytes(2, "little") for i in range(len(jobs))))
        os.close(w)  # the workers see the end of the pipe once every plot is taken
        for sig in (signal.SIGINT, signal.SIGTERM):
            signal.signal(sig, self.on_signal)
        sys.stdout.flush()
        sys.stderr.flush()
        for _ in range(n):
            pid = os.fork()
            if pid == 0:
                self.work(r)  # never returns
            self.pids.append(pid)
        os.close(r)

    def work(self, r):
        status = 1
        try:
            for sig in (signal.SIGINT, signal.SIGTERM):
                signal.signal(sig, signal.SIG_DFL)
            with contextlib.suppress(Exception):  # Linux: die with this process even on SIGKILL
                import ctypes
                ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
            if os.getppid() != self.main:
                os._exit(1)
            while True:
                b = os.read(r, 2)
                if len(b) < 2:
                    break
                self.jobs[int.from_bytes(b, "little")][1]()
            status = 0
        except PlotError as e:
            sys.stderr.write(f"{e}\n")
        except BaseException:  # noqa: BLE001 - a worker reports and exits, never returns
            import traceback
            traceback.print_exc()
        finally:
            with contextlib.suppress(BaseException):
                sys.stderr.flush()
            os._exit(status)

    def stop(self):
        for pid in self.pids:
            with contextlib.suppress(OSError):
                os.kill(pid, signal.SIGKILL)
        for pid in self.pids:
            with contextlib.suppress(ChildProcessError):
                os.waitpid(pid, 0)
        for path, _ in self.jobs:
            for pid in self.pids:
                with contextlib.suppress(OSError):
                    os.remove(tmp_name(path, pid))
        self.pids = []

    def on_signal(self, sig, _frame):
        if os.getpid() == self.main:
            self.stop()
        signal.signal(sig, signal.SIG_DFL)
        os.kill(os.getpid(), sig)

    def wait(self):
        """True when every worker drew its plots; at the first failure the others are ended."""
        while self.pids:
            pid, status = os.wait()
            if pid not in self.pids:
                continue
            self.pids.remove(pid)
            if status != 0:
                self.stop()
                return False
        return True


def default_jobs():
    try:
        cores = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        cores = os.cpu_count() or 1
    return max(1, min(4, cores))


def main():
    signal.signal(signal.SIGINT, signal.SIG_DFL)  # die quietly, like any other tool
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("dir")
    ap.add_argument("--estimator", default="mvrp")
    ap.add_argument("--jobs", type=int, default=0,
                    help="worker processes (default: the usable cores, at most 4; 1: none)")
    args = ap.parse_args()
    if args.jobs < 0:
        ap.error("--jobs: expected 0 (default) or more")
    path = os.path.join(args.dir, "frames.csv")
    if not os.path.isfile(path):
        sys.exit(f"plot_errors.py: {path}: no such file")
    rows = read_rows(path, args.estimator)
    if not rows:
        sys.exit(f"plot_errors.py: {path}: no rows for estimator '{args.estimator}'")
    jobs = plan(args.dir, rows, args.estimator)
    n = min(len(jobs), args.jobs or default_jobs())
    # matplotlib, numpy and the rows live to the end: out of the collector's sight (cheaper
    # collections while drawing, and pages the forked workers keep sharing)
    gc.freeze()
    gc.set_threshold(10000, 50, 100)
    if n <= 1 or len(jobs) >= 1 << 15:  # the pipe holds 64 KiB of 2-byte plot numbers
        try:
            for _, fn in jobs:
                fn()
        except PlotError as e:
            sys.exit(str(e))
        return
    if not Pool(jobs, n).wait():
        sys.exit(1)


if __name__ == "__main__":
    main()
