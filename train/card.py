#!/usr/bin/python3
"""Completes the model card (models/vehicles.json) after evaluation:

    card.py threshold MODEL.json TRAIN-EVAL.json
        sets recommended.confidence to the threshold of best F1 on the
        TRAINING images (so that the held-out figures stay untuned);
    card.py figures MODEL.json HELDOUT-EVAL.json [NATIVE-EVAL.json]
        writes the held-out figures (and the label sizes per source).
"""
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import data  # noqa: E402


def label_sizes(data_dir=None):
    """Long side of the vehicles' label boxes per source, in frame pixels and
    at the recommended scale."""
    out = {}
    sizes = {}
    import cv2
    for folder, name, path, txt in data.list_images(data_dir, "all"):
        im = cv2.imread(path, cv2.IMREAD_UNCHANGED)
        h, w = im.shape[:2]
        b = data.read_labels(txt, w, h)
        k = data.kind_of(name)
        long_ = np.maximum(b[:, 2] - b[:, 0], b[:, 3] - b[:, 1])
        sizes.setdefault(k, ([], data.frame_scale(w, h), "%dx%d" % (w, h)))[0].extend(long_)
    for k, (v, s, wh) in sorted(sizes.items()):
        v = np.array(v)
        q = np.percentile(v, [5, 50, 95])
        out[k] = {"frame": wh, "vehicles": int(len(v)),
                  "long_side_px": {"min": round(float(v.min()), 1), "p5": round(float(q[0]), 1),
                                   "median": round(float(q[1]), 1), "p95": round(float(q[2]), 1),
                                   "max": round(float(v.max()), 1)},
                  "recommended_scale": s,
                  "median_in_net_px": round(float(q[1] * s), 1)}
    return out


def main():
    cmd, card_path = sys.argv[1], sys.argv[2]
    with open(card_path) as f:
        card = json.load(f)
    with open(sys.argv[3]) as f:
        ev = json.load(f)
    if cmd == "threshold":
        best = max(ev["sweep"].items(), key=lambda kv: (kv[1]["f1"], -float(kv[0])))
        card["recommended"]["confidence"] = float(best[0])
        card["recommended"]["confidence_chosen"] = (
            "best F1 on the training images (%.3f at %s), not on the held-out ones"
            % (best[1]["f1"], best[0]))
    elif cmd == "figures":
        keep = ("confidence", "nms_iou", "tile_overlap", "scale", "opencv", "all",
                "per_source", "inference_ms")
        card["heldout"] = {k: ev[k] for k in keep}
        card["heldout"]["images"] = [r["image"] for r in ev["per_image"]]
        card["heldout"]["rule"] = ("a detection matches a label when its centre is inside "
                                   "the label box, one to one, greedy by confidence; count "
                                   "accuracy 1 - |detected - true| / true per image, averaged")
        if len(sys.argv) > 4:
            with open(sys.argv[4]) as f:
                nat = json.load(f)
            card["heldout_native_scale"] = {k: nat[k] for k in ("all", "per_source")}
        card["vehicle_size_px"]["per_source_labels"] = label_sizes()
    else:
        sys.exit("card.py: unknown command %s" % cmd)
    with open(card_path, "w") as f:
        json.dump(card, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
