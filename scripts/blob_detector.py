#!/usr/bin/env python3
"""A detector from outside the harness, for `mvrp estimate` (README, "Bring your own detector"):
OpenCV's SimpleBlobDetector finds the bright beacon lights on the V channel (max of R, G, B, the
image every built-in detector sees) of each frame that `mvrp render --all` wrote, and writes one
line per point: frame,u,v,score (score = the blob's diameter in pixels).

    /usr/bin/python3 scripts/blob_detector.py FRAMES_DIR --out points.csv

Pixels: OpenCV's convention (integer = pixel centre), the harness's.
"""
import argparse
import glob
import os
import re
import sys

import cv2


def blob_detector():
    p = cv2.SimpleBlobDetector_Params()
    p.filterByColor, p.blobColor = True, 255  # bright blobs on the darker hull and sky
    p.minThreshold, p.maxThreshold, p.thresholdStep = 120, 250, 10
    p.minRepeatability = 2
    p.filterByArea, p.minArea, p.maxArea = True, 2, 2000
    p.filterByCircularity = p.filterByConvexity = p.filterByInertia = False
    p.minDistBetweenBlobs = 3
    return cv2.SimpleBlobDetector_create(p)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("frames", help="directory of frame_NNNN.png")
    ap.add_argument("--out", required=True, help="points CSV to write")
    a = ap.parse_args()
    paths = sorted(glob.glob(os.path.join(a.frames, "frame_[0-9][0-9][0-9][0-9].png")))
    if not paths:
        sys.exit(f"blob_detector.py: {a.frames}: no frame_NNNN.png files")
    det = blob_detector()
    lines = ["frame,u,v,score"]
    for path in paths:
        frame = int(re.search(r"frame_(\d+)\.png$", path).group(1))
        image = cv2.imread(path, cv2.IMREAD_COLOR)
        if image is None:
            sys.exit(f"blob_detector.py: {path}: cannot read the image")
        v = image.max(axis=2)
        for k in det.detect(v):
            lines.append(f"{frame},{k.pt[0]:.4f},{k.pt[1]:.4f},{k.size:.3f}")
    tmp = a.out + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(tmp, a.out)
    print(f"blob_detector.py: {len(lines) - 1} points in {len(paths)} frames -> {a.out}",
          file=sys.stderr)


if __name__ == "__main__":
    main()
