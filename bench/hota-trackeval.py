#!/usr/bin/env python3
"""HOTA of tracks against ground truth by TrackEval (the PyPI package of
Luiten et al.'s reference implementation), as an oracle for tools/evaluate's
own (tools/eval-measure.c): bench/mot-peers.sh runs it on every row and reports
whether the two agree.

  hota-trackeval.py TRUTH FORMAT TRACKS FRAMES

TRUTH in FORMAT scenegen or mot, TRACKS MOTChallenge text, both
frame,id,left,top,width,height,...; every truth box counts (tools/evaluate
with --min-visible 0).  The similarity is the IoU of the boxes as written.
Prints "HOTA DetA AssA LocA", each the mean over TrackEval's 19 alphas.
"""
import sys

import numpy as np
from trackeval.metrics import HOTA


def boxes(path):
    per = {}
    with open(path) as f:
        for line in f:
            field = line.strip().split(",")
            if len(field) < 6:
                continue
            per.setdefault(int(field[0]), []).append(
                (int(field[1]),) + tuple(float(v) for v in field[2:6]))
    return per


def iou(a, b):
    w = min(a[1] + a[3], b[1] + b[3]) - max(a[1], b[1])
    h = min(a[2] + a[4], b[2] + b[4]) - max(a[2], b[2])
    if w <= 0 or h <= 0 or min(a[3], a[4], b[3], b[4]) <= 0:
        return 0.0
    inter = w * h
    return inter / (a[3] * a[4] + b[3] * b[4] - inter)


def main():
    if len(sys.argv) != 5 or sys.argv[2] not in ("scenegen", "mot"):
        sys.exit("usage: hota-trackeval.py TRUTH scenegen|mot TRACKS FRAMES")
    truth, tracks, frames = boxes(sys.argv[1]), boxes(sys.argv[3]), \
        int(sys.argv[4])
    gids = sorted({b[0] for v in truth.values() for b in v})
    tids = sorted({b[0] for v in tracks.values() for b in v})
    gi = {g: i for i, g in enumerate(gids)}
    ti = {t: i for i, t in enumerate(tids)}
    data = {"gt_ids": [], "tracker_ids": [], "similarity_scores": [],
            "num_gt_ids": len(gids), "num_tracker_ids": len(tids),
            "num_gt_dets": 0, "num_tracker_dets": 0}
    for f in range(1, frames + 1):
        g, t = truth.get(f, []), tracks.get(f, [])
        data["gt_ids"].append(np.array([gi[b[0]] for b in g], dtype=int))
        data["tracker_ids"].append(np.array([ti[b[0]] for b in t],
                                            dtype=int))
        data["similarity_scores"].append(
            np.array([[iou(a, b) for b in t] for a in g],
                     dtype=float).reshape(len(g), len(t)))
        data["num_gt_dets"] += len(g)
        data["num_tracker_dets"] += len(t)
    r = HOTA().eval_sequence(data)
    print("%.6f %.6f %.6f %.6f" % (r["HOTA"].mean(), r["DetA"].mean(),
                                   r["AssA"].mean(), r["LocA"].mean()))


if __name__ == "__main__":
    main()
