"""Synthetic training images: frames of tools/scenegen's traffic with their
vehicles as labels, so that the detector also knows the drawn vehicles of the
project's own test clips (grey, white and black ones included, which the
paper's colour method cannot see).

    python3 train/scenegen.py --scenegen BUILD/tools/scenegen --out DIR

Writes DIR/scenegen-sSEED-PALETTE-fFRAME.png and a .txt beside each in the
layout of the real labels ("class cx cy w h", normalised; class 0, a
vehicle).  The clips use seeds SEEDS (never 1, the seed of every clip the
project measures on: scripts/main.sh, bench/traffic-tracking.sh,
bench/mot-peers.sh), both palettes, and varied camera motion, vehicle
scale, noise and lighting; every STEP-th frame is kept.  A vehicle is a
label when at least MIN_VISIBLE of it is in view and not under a tree; the
others in view (less visible, or under a tree) go to a sidecar
scenegen-...-hidden.txt in the same layout, which no training reads as
labels: train/mine.py does not take a detection of one for a false
positive.
"""
import argparse
import os
import subprocess
import sys

import cv2
import numpy as np

SEEDS = tuple(range(101, 113))
STEP = 15
FRAMES = 150
MIN_VISIBLE = 0.3


def variant(seed):
    """scenegen options of the clip of this seed: sizes, motion, looks."""
    k = seed - SEEDS[0]
    size = ((640, 480), (960, 540), (800, 600))[k % 3]
    opts = ["--width", str(size[0]), "--height", str(size[1]),
            "--frames", str(FRAMES), "--seed", str(seed), "--scenario", "traffic",
            "--vehicle-scale", ("0.8", "1.0", "1.25", "1.5")[k % 4],
            "--noise", ("0", "2", "4")[k % 3],
            "--drift", ("8", "20", "40")[(k // 2) % 3],
            "--rotation", ("1", "0.5", "2")[(k // 3) % 3]]
    return size, opts


def read_truth(path):
    """frame -> list of (left, top, width, height, visible)."""
    out = {}
    with open(path) as f:
        for line in f:
            v = line.strip().split(",")
            if len(v) < 7:
                continue
            out.setdefault(int(v[0]), []).append(tuple(float(x) for x in v[2:7]))
    return out


def write_labels(path_txt, path_hidden, boxes, w, h):
    lab, hidden = [], []
    for left, top, bw, bh, vis in boxes:
        # scenegen's pixel i spans [i - 0.5, i + 0.5]; the labels' [i, i + 1).
        x0, y0 = left + 0.5, top + 0.5
        row = "%.6f %.6f %.6f %.6f" % ((x0 + bw / 2) / w, (y0 + bh / 2) / h,
                                       bw / w, bh / h)
        (lab if vis >= MIN_VISIBLE else hidden).append("0 " + row)
    with open(path_txt, "w") as f:
        f.write("".join(r + "\n" for r in lab))
    with open(path_hidden, "w") as f:
        f.write("".join(r + "\n" for r in hidden))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scenegen", required=True, help="tools/scenegen of a build")
    ap.add_argument("--out", required=True, help="folder for the images")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    n = 0
    for seed in SEEDS:
        for palette in ("mixed", "saturated"):
            (w, h), opts = variant(seed)
            video = os.path.join(a.out, "clip.rgb")
            truth = os.path.join(a.out, "clip-truth.txt")
            subprocess.run([a.scenegen] + opts + ["--palette", palette,
                                                  "--video", video, "--truth", truth],
                           check=True, stdout=subprocess.DEVNULL)
            boxes = read_truth(truth)
            raw = np.fromfile(video, np.uint8).reshape(FRAMES, h, w, 3)
            for f in range(STEP, FRAMES + 1, STEP):
                stem = os.path.join(a.out, "scenegen-s%d-%s-f%03d" % (seed, palette, f))
                cv2.imwrite(stem + ".png", cv2.cvtColor(raw[f - 1], cv2.COLOR_RGB2BGR))
                write_labels(stem + ".txt", stem + "-hidden.txt", boxes.get(f, []),
                             w, h)
                n += 1
            os.remove(video)
            os.remove(truth)
    print("scenegen.py: %d images in %s" % (n, a.out), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
