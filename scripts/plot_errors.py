#!/usr/bin/env python3
"""Error curves of a sweep, like the paper's Figures 4-9, redrawn from any sweep directory.

    MPLBACKEND=Agg /usr/bin/python3 scripts/plot_errors.py DIR [--estimator mvrp]

Reads DIR/frames.csv and writes DIR/errors_{x,y,z,psi,theta,phi}.png (one line per detector) and
DIR/errors.png (all six). Angle errors are wrapped to (-180, 180] degrees.
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COMPONENTS = [("x", "m", "Figure 4"), ("y", "m", "Figure 5"), ("z", "m", "Figure 6"),
              ("psi", "deg", "Figure 7"), ("theta", "deg", "Figure 8"), ("phi", "deg", "Figure 9")]


def wrap(d):
    return (d + 180.0) % 360.0 - 180.0


def read(path, estimator):
    series = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            if row["estimator"] != estimator:
                continue
            s = series.setdefault(row["detector"], {"frame": [], **{c: [] for c, _, _ in COMPONENTS}})
            s["frame"].append(int(row["frame"]))
            for c, _, _ in COMPONENTS:
                e = float(row[c + "_est"]) - float(row[c])
                s[c].append(wrap(e) if c in ("psi", "theta", "phi") else e)
    return series


def draw(ax, series, comp, unit):
    # One colour per base detector (tab20 has enough for every registered one); its +subpix
    # variant dashed, its +fit variant dash-dotted, the oracles dotted.
    bases = sorted({n.split("+")[0] for n in series})
    colors = plt.get_cmap("tab20" if len(bases) > 10 else "tab10")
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


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1])
    ap.add_argument("dir")
    ap.add_argument("--estimator", default="mvrp")
    args = ap.parse_args()
    path = os.path.join(args.dir, "frames.csv")
    if not os.path.isfile(path):
        sys.exit(f"plot_errors.py: {path}: no such file")
    series = read(path, args.estimator)
    if not series:
        sys.exit(f"plot_errors.py: {path}: no rows for estimator '{args.estimator}'")
    for comp, unit, fig in COMPONENTS:
        f, ax = plt.subplots(figsize=(7, 3.6))
        draw(ax, series, comp, unit)
        ax.set_title(f"Estimation error of {comp} ({args.estimator}; cf. paper {fig})")
        ax.legend(fontsize=7, ncol=2)
        f.tight_layout()
        f.savefig(os.path.join(args.dir, f"errors_{comp}.png"), dpi=110)
        plt.close(f)
    f, axes = plt.subplots(3, 2, figsize=(12, 9))
    for ax, (comp, unit, _) in zip(axes.T.flat, COMPONENTS):
        draw(ax, series, comp, unit)
    axes[0][0].legend(fontsize=7, ncol=2)
    f.suptitle(f"Pose estimation error along the trajectory ({args.estimator})")
    f.tight_layout()
    f.savefig(os.path.join(args.dir, "errors.png"), dpi=100)
    plt.close(f)


if __name__ == "__main__":
    main()
