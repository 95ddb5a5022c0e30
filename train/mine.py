#!/usr/bin/python3
"""Hard negatives: where a trained detector fires on the training images with
no vehicle there, so that the next training crops there more often
(augment.Sampler, HARD_SHARE).

    /usr/bin/python3 train/mine.py MODEL.onnx --synthetic DIR --out JSON
        [--data DIR] [--confidence C]

Runs MODEL through OpenCV's DNN module as train/evaluate.py does (the
recommended scale, tiles, NMS) over the training images of the kinds whose
labels are complete, by default train/scenegen.py's frames only (--kinds),
and keeps each
detection scored at least C (default: the model card's low_confidence, the
lowest score the tracker is given) whose centre is inside no label box
(grown by a quarter on each side, so that a second box on a vehicle is not
one) and, on a synthetic frame, inside no box of a vehicle that is in view
but too hidden to be a label (scenegen-...-hidden.txt).  Writes JSON: the
model's name and md5, the rule, and per image the false positives as
[cx, cy, w, h, score] in frame pixels.

Why scenegen's frames only: their labels are the generator's own, every
vehicle in view; the photographs' and KIT's are not (parked cars are often
left out), and there the detections with no label are mostly vehicles: the
eight most confident of the photographs' (DJI_0010-DJI_0031), looked at one
by one, were all parked cars without a label.  Crops made to look at those
more often would teach the net that parked cars are ground.
"""
import argparse
import hashlib
import json
import os
import sys

import cv2
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import data  # noqa: E402
import evaluate  # noqa: E402

GROW = 0.25
COMPLETE_KINDS = ("scenegen",)


def inside_any(cx, cy, boxes, grow):
    if not len(boxes):
        return False
    w = boxes[:, 2] - boxes[:, 0]
    h = boxes[:, 3] - boxes[:, 1]
    return bool(((boxes[:, 0] - grow * w <= cx) & (cx <= boxes[:, 2] + grow * w)
                 & (boxes[:, 1] - grow * h <= cy) & (cy <= boxes[:, 3] + grow * h)).any())


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("model")
    ap.add_argument("--data", default=None)
    ap.add_argument("--synthetic", default=None,
                    help="train/scenegen.py's folder, mined too")
    ap.add_argument("--confidence", type=float, default=None,
                    help="default: the model card's low_confidence")
    ap.add_argument("--kinds", nargs="+", default=list(COMPLETE_KINDS),
                    help="the kinds of image mined (data.kind_of)")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    cv2.setNumThreads(1)

    with open(os.path.splitext(a.model)[0] + ".json") as f:
        rec = json.load(f)["recommended"]
    conf = a.confidence if a.confidence is not None else rec.get("low_confidence", 0.3)
    det = evaluate.Detector(a.model, rec.get("tile_overlap", 96))
    images = [t for t in data.list_images(a.data, "train", synthetic=a.synthetic)
              if data.kind_of(t[1]) in a.kinds]
    if not images:
        sys.exit("mine.py: no training images of the kinds %s (--data %s, "
                 "--synthetic %s)" % (" ".join(a.kinds), a.data or data.DEFAULT_DATA,
                                     a.synthetic))
    with open(a.model, "rb") as f:
        md5 = hashlib.md5(f.read()).hexdigest()
    out = {}
    per_kind = {}
    for folder, name, path, txt in images:
        rgb = data.load_rgb(path)
        H, W = rgb.shape[:2]
        labels = data.read_labels(txt, W, H)
        hidden_txt = os.path.splitext(txt)[0] + "-hidden.txt"
        hidden = (data.read_labels(hidden_txt, W, H) if os.path.exists(hidden_txt)
                  else np.zeros((0, 4), np.float32))
        boxes, scores = det.detect(rgb, data.frame_scale(W, H), conf)
        keep = data.nms(boxes, scores, rec.get("nms_iou", 0.5))
        fps = []
        for i in keep:
            b = boxes[i]
            cx, cy = (b[0] + b[2]) / 2, (b[1] + b[3]) / 2
            if inside_any(cx, cy, labels, GROW) or inside_any(cx, cy, hidden, 0.0):
                continue
            fps.append([round(float(cx), 1), round(float(cy), 1),
                        round(float(b[2] - b[0]), 1), round(float(b[3] - b[1]), 1),
                        round(float(scores[i]), 3)])
        k = data.kind_of(name)
        n_img, n_fp = per_kind.get(k, (0, 0))
        per_kind[k] = (n_img + 1, n_fp + len(fps))
        if fps:
            out[name] = fps
    result = {"model": os.path.basename(a.model), "model_md5": md5,
              "kinds": sorted(a.kinds), "confidence": conf, "grow": GROW, "opencv": cv2.__version__,
              "rule": "detections of the training images scored >= confidence, "
                      "after NMS, whose centre is inside no label box grown by "
                      "'grow' of its size on each side nor inside a hidden "
                      "vehicle's box (scenegen frames)",
              "per_kind": {k: {"images": v[0], "false_positives": v[1]}
                           for k, v in sorted(per_kind.items())},
              "images": dict(sorted(out.items()))}
    # One image a line.
    text = json.dumps({k: v for k, v in result.items() if k != "images"}, indent=1)
    rows = ",\n".join("  %s: %s" % (json.dumps(n), json.dumps(v))
                       for n, v in result["images"].items())
    with open(a.out, "w") as f:
        f.write(text[:-2] + ',\n "images": {\n' + rows + "\n }\n}\n")
    for k, v in sorted(per_kind.items()):
        print("%-18s %4d images %5d false positives" % (k, v[0], v[1]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
