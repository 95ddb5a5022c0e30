#!/usr/bin/env python3
"""HOTA of tracks against ground truth by TrackEval (the PyPI package of
Luiten et al.'s reference implementation), as an oracle for tools/evaluate's
own (tools/eval-measure.c): bench/mot-peers.sh runs it on every row and reports
whether the two agree.

  hota-trackeval.py TRUTH FORMAT TRACKS FRAMES [WxH]

TRUTH in FORMAT scenegen or mot, TRACKS MOTChallenge text, both
frame,id,left,top,width,height,...; every truth box counts (tools/evaluate
with --min-visible 0), or with WxH those whose centre (scenegen's cx, cy;
the box's for mot) is inside the W x H view (tools/evaluate --view WxH).
The others are ignored as MOTChallenge's distractors are, done here as
TrackEval's MotChallenge2DBox preprocessing does it: per frame, every truth
box matched to the tracks by scipy's linear_sum_assignment on the IoU
(pairs with IoU >= 0.5), the tracks matched to an ignored one dropped, then
the ignored truth.  The similarity is the IoU of the boxes as written.
Prints "HOTA DetA AssA LocA", each the mean over TrackEval's 19 alphas.
"""
import sys

import numpy as np
from scipy.optimize import linear_sum_assignment
from trackeval.metrics import HOTA


def boxes(path, scenegen=False):
    """frame -> [(id, left, top, width, height, cx, cy)]."""
    per = {}
    with open(path) as f:
        for line in f:
            field = line.strip().split(",")
            if len(field) < 6:
                continue
            b = tuple(float(v) for v in field[2:6])
            if scenegen:
                c = (float(field[7]), float(field[8]))
            else:
                c = (b[0] + b[2] / 2, b[1] + b[3] / 2)
            per.setdefault(int(field[0]), []).append((int(field[1]),) + b + c)
    return per


def in_view(b, view):
    """Whether truth box b's centre is in the view (pixel i centred on i)."""
    return (view is None or (-0.5 <= b[5] < view[0] - 0.5 and
                             -0.5 <= b[6] < view[1] - 0.5))


def drop_ignored(g, t, view):
    """The truth and tracks of a frame with the ignored truth, and the
    tracks matched to it, dropped."""
    counted = [in_view(b, view) for b in g]
    if all(counted) or not t:
        return [b for b, c in zip(g, counted) if c], t
    sim = np.array([[iou(a, b) for b in t] for a in g], dtype=float)
    score = np.where(sim >= 0.5 - np.finfo("float").eps, sim, 0)
    rows, cols = linear_sum_assignment(-score)
    drop = {c for r, c in zip(rows, cols)
            if score[r, c] > np.finfo("float").eps and not counted[r]}
    return ([b for b, c in zip(g, counted) if c],
            [b for k, b in enumerate(t) if k not in drop])


def iou(a, b):
    w = min(a[1] + a[3], b[1] + b[3]) - max(a[1], b[1])
    h = min(a[2] + a[4], b[2] + b[4]) - max(a[2], b[2])
    if w <= 0 or h <= 0 or min(a[3], a[4], b[3], b[4]) <= 0:
        return 0.0
    inter = w * h
    return inter / (a[3] * a[4] + b[3] * b[4] - inter)


def main():
    if len(sys.argv) not in (5, 6) or sys.argv[2] not in ("scenegen", "mot"):
        sys.exit("usage: hota-trackeval.py TRUTH scenegen|mot TRACKS FRAMES "
                 "[WxH]")
    truth = boxes(sys.argv[1], sys.argv[2] == "scenegen")
    tracks, frames = boxes(sys.argv[3]), int(sys.argv[4])
    view = (tuple(int(v) for v in sys.argv[5].split("x"))
            if len(sys.argv) == 6 else None)
    for f in range(1, frames + 1):
        truth[f], tracks[f] = drop_ignored(truth.get(f, []),
                                           tracks.get(f, []), view)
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
