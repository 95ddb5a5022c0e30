#!/usr/bin/python3
"""Measures the ONNX vehicle detector through OpenCV's DNN module (Debian's
OpenCV 4.6, as the element runs it) on the held-out images of train/split.txt,
fed as the element is told to (models/vehicles.json "recommended"): each
frame scaled by data.frame_scale(), cut into tiles of the net's input size
that overlap, each tile placed in the input centred on a black pad, the
detections mapped back and merged by greedy NMS over the whole frame.

A detection matches a label when its centre is inside the label box, one to
one, greedily by confidence (of several labels, the one whose centre is
nearest).  Count accuracy per image: 1 - |detected - true| / true.

    /usr/bin/python3 train/evaluate.py models/vehicles.onnx [--which heldout|train]
        [--confidence C] [--nms-iou T] [--scale native|recommended] [--json OUT]
"""
import argparse
import json
import os
import sys
import time

import cv2
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import data  # noqa: E402

SWEEP = [round(0.05 * i, 2) for i in range(2, 19)]


class Detector:
    def __init__(self, model, overlap):
        self.net = cv2.dnn.readNetFromONNX(model)
        self.net.setPreferableBackend(cv2.dnn.DNN_BACKEND_OPENCV)
        self.net.setPreferableTarget(cv2.dnn.DNN_TARGET_CPU)
        # The input size is in the model card beside the model.
        card = os.path.splitext(model)[0] + ".json"
        with open(card) as f:
            inp = json.load(f)["input"]
        self.w, self.h = inp["width"], inp["height"]
        self.overlap = overlap
        self.seconds = 0.0
        self.inferences = 0

    def detect(self, rgb, scale, floor):
        """Boxes (x0, y0, x1, y1, frame pixels) and scores >= floor, after
        per-tile decoding, before NMS."""
        H, W = rgb.shape[:2]
        if scale != 1.0:
            sw, sh = int(round(W * scale)), int(round(H * scale))
            img = cv2.resize(rgb, (sw, sh), interpolation=cv2.INTER_AREA)
        else:
            img, sw, sh = rgb, W, H
        boxes, scores = [], []
        for (tx, ty, tw, th) in data.tiles(sw, sh, self.w, self.h, self.overlap):
            inp = np.zeros((self.h, self.w, 3), np.float32)
            px, py = (self.w - tw) // 2, (self.h - th) // 2
            inp[py:py + th, px:px + tw] = img[ty:ty + th, tx:tx + tw] / np.float32(255.0)
            blob = np.ascontiguousarray(inp.transpose(2, 0, 1)[None])
            t = time.perf_counter()
            self.net.setInput(blob)
            out = self.net.forward()[0]
            self.seconds += time.perf_counter() - t
            self.inferences += 1
            keep = out[4] >= floor
            cx, cy, bw, bh, sc = (out[i][keep] for i in range(5))
            x0 = np.clip(cx - bw / 2 - px, 0, tw) + tx
            x1 = np.clip(cx + bw / 2 - px, 0, tw) + tx
            y0 = np.clip(cy - bh / 2 - py, 0, th) + ty
            y1 = np.clip(cy + bh / 2 - py, 0, th) + ty
            ok = (x1 > x0) & (y1 > y0)
            boxes.append(np.stack([x0, y0, x1, y1], 1)[ok] / scale)
            scores.append(sc[ok])
        return np.concatenate(boxes), np.concatenate(scores)


def match(dets, scores, labels):
    """Number of detections matched, one to one, centre inside the label."""
    used = np.zeros(len(labels), bool)
    tp = 0
    for i in np.argsort(-scores, kind="stable"):
        cx = (dets[i, 0] + dets[i, 2]) / 2
        cy = (dets[i, 1] + dets[i, 3]) / 2
        inside = ((labels[:, 0] <= cx) & (cx <= labels[:, 2]) & (labels[:, 1] <= cy)
                  & (cy <= labels[:, 3]) & ~used)
        if inside.any():
            cand = np.nonzero(inside)[0]
            lc = (labels[cand, :2] + labels[cand, 2:]) / 2
            j = cand[np.argmin(((lc - [cx, cy]) ** 2).sum(1))]
            used[j] = True
            tp += 1
    return tp


def summarise(rows):
    tp = sum(r["tp"] for r in rows)
    nd = sum(r["detected"] for r in rows)
    nt = sum(r["true"] for r in rows)
    p = tp / nd if nd else 0.0
    rc = tp / nt if nt else 0.0
    f1 = 2 * p * rc / (p + rc) if p + rc else 0.0
    ca = [1.0 - abs(r["detected"] - r["true"]) / r["true"] for r in rows if r["true"]]
    return {"images": len(rows), "vehicles": nt, "detected": nd, "matched": tp,
            "recall": round(rc, 4), "precision": round(p, 4), "f1": round(f1, 4),
            "count_accuracy": round(float(np.mean(ca)), 4) if ca else None}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("model")
    ap.add_argument("--data", default=None)
    ap.add_argument("--which", default="heldout", choices=("heldout", "train"))
    ap.add_argument("--confidence", type=float, default=None,
                    help="default: the model card's recommended one")
    ap.add_argument("--nms-iou", type=float, default=None)
    ap.add_argument("--overlap", type=int, default=None, help="tile overlap, net pixels")
    ap.add_argument("--scale", default="recommended", choices=("recommended", "native"))
    ap.add_argument("--json", default=None, help="write the figures here")
    ap.add_argument("--threads", type=int, default=1)
    a = ap.parse_args()
    cv2.setNumThreads(a.threads)

    card_path = os.path.splitext(a.model)[0] + ".json"
    with open(card_path) as f:
        rec = json.load(f).get("recommended", {})
    conf = a.confidence if a.confidence is not None else rec.get("confidence", 0.3)
    iou = a.nms_iou if a.nms_iou is not None else rec.get("nms_iou", 0.5)
    overlap = a.overlap if a.overlap is not None else rec.get("tile_overlap", 96)
    det = Detector(a.model, overlap)
    images = data.list_images(a.data, a.which)
    if not images:
        print("evaluate.py: no %s images under %s: skipped" % (a.which, a.data or data.DEFAULT_DATA))
        return 0
    per_thr = {t: [] for t in SWEEP + [conf]}
    rows = []
    for folder, name, path, txt in images:
        rgb = data.load_rgb(path)
        H, W = rgb.shape[:2]
        labels = data.read_labels(txt, W, H)
        scale = data.frame_scale(W, H) if a.scale == "recommended" else 1.0
        boxes, scores = det.detect(rgb, scale, min(SWEEP + [conf]))
        keep = data.nms(boxes, scores, iou)
        boxes, scores = boxes[keep], scores[keep]
        kind = data.kind_of(name)
        for t in per_thr:
            sel = scores >= t
            r = {"image": name, "kind": kind, "true": len(labels),
                 "detected": int(sel.sum()), "tp": match(boxes[sel], scores[sel], labels)}
            per_thr[t].append(r)
    rows = per_thr[conf]
    kinds = sorted({r["kind"] for r in rows})
    result = {"model": os.path.basename(a.model), "images": a.which, "scale": a.scale,
              "confidence": conf, "nms_iou": iou, "tile_overlap": overlap,
              "opencv": cv2.__version__, "all": summarise(rows),
              "per_source": {k: summarise([r for r in rows if r["kind"] == k]) for k in kinds},
              "per_image": [{k: r[k] for k in ("image", "true", "detected", "tp")} for r in rows],
              "sweep": {str(t): summarise(per_thr[t]) for t in SWEEP},
              "inference_ms": round(1000 * det.seconds / max(1, det.inferences), 1),
              "inferences": det.inferences}
    print("%s images, scale %s, confidence %.2f, nms-iou %.2f, overlap %d (OpenCV %s)"
          % (a.which, a.scale, conf, iou, overlap, cv2.__version__))
    fmt = "%-18s %6s %8s %8s %8s %8s %7s %7s"
    print(fmt % ("source", "images", "vehicles", "detected", "recall", "precis.", "F1", "count"))
    for k, s in list(result["per_source"].items()) + [("all", result["all"])]:
        print(fmt % (k, s["images"], s["vehicles"], s["detected"], "%.3f" % s["recall"],
                     "%.3f" % s["precision"], "%.3f" % s["f1"], "%.3f" % s["count_accuracy"]))
    print("sweep (all): " + " ".join("%s:%.3f" % (t, result["sweep"][str(t)]["f1"]) for t in SWEEP))
    print("inference %.1f ms a tile (%d tiles, %d thread(s))"
          % (result["inference_ms"], det.inferences, a.threads))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(result, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
