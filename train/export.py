"""Exports a trained VehicleNet to ONNX (fixed input size, decoding in the
graph, YOLOv8 layout) and writes the reference outputs that check-onnx.py
compares OpenCV's result against.

    python train/export.py CHECKPOINT.pt models/vehicles.onnx
    python train/export.py A.pt B.pt models/vehicles.onnx   (an ensemble)

Given several checkpoints the graph is an ensemble: every member runs on the
input and the output is the mean of theirs (model.Exported).
"""
import argparse
import json
import os
import sys

import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import checkinputs  # noqa: E402
from model import Exported, VehicleNet  # noqa: E402


def fold_bn(net):
    """Folds every BatchNorm into the conv before it (eval mode), so the graph
    has no BatchNormalization nodes."""
    def fold(seq):
        mods = list(seq)
        out = []
        i = 0
        while i < len(mods):
            m = mods[i]
            if (isinstance(m, (torch.nn.Conv2d, torch.nn.ConvTranspose2d))
                    and i + 1 < len(mods) and isinstance(mods[i + 1], torch.nn.BatchNorm2d)):
                bn = mods[i + 1]
                s = bn.weight / torch.sqrt(bn.running_var + bn.eps)
                b = bn.bias - bn.running_mean * s
                w = m.weight.detach().clone()
                if isinstance(m, torch.nn.Conv2d):
                    w = w * s.reshape(-1, 1, 1, 1)
                else:   # ConvTranspose weight is [in, out / groups, kh, kw]
                    w = w * s.reshape(1, -1, 1, 1)
                if m.bias is not None:
                    b = b + m.bias * s
                m.weight = torch.nn.Parameter(w)
                m.bias = torch.nn.Parameter(b.detach())
                out.append(m)
                i += 2
            else:
                out.append(m)
                i += 1
        return torch.nn.Sequential(*out)

    for name, child in list(net.named_children()):
        if isinstance(child, torch.nn.Sequential):
            fold_bn(child)
            setattr(net, name, fold(child))
        else:
            fold_bn(child)
    return net


def load(path, raw=False):
    """The net of a checkpoint: its model (the moving average of the weights
    when trained with --ema), or with raw the last step's weights."""
    ck = torch.load(path, map_location="cpu", weights_only=False)
    if raw:
        if "model_raw" not in ck:
            sys.exit("%s: no model_raw (not trained with --ema)" % path)
        ck = dict(ck, model=ck["model_raw"],
                  info=dict(ck.get("info", {}), ema=0.0))
    net = VehicleNet(**ck.get("arch", {}))
    net.load_state_dict(ck["model"])
    net.eval()
    return net, ck


def export(nets, out, height, width):
    """nets: one net, or a list of them for an ensemble."""
    if not isinstance(nets, (list, tuple)):
        nets = [nets]
    folded = [fold_bn(n).eval() for n in nets]
    model = Exported(folded if len(folded) > 1 else folded[0], height, width).eval()
    x = torch.zeros(1, 3, height, width)
    torch.onnx.export(model, (x,), out, dynamo=False, opset_version=12,
                      do_constant_folding=True, input_names=["images"],
                      output_names=["output0"])
    return model


def write_reference(model, onnx_path, height, width):
    """Outputs of the framework on the check inputs, sampled (the whole
    tensors would be megabytes): the 200 highest scores and 1000 fixed
    cells of each, all five rows, plus row sums."""
    ref = {"input_hw": np.array([height, width])}
    for k, x in enumerate(checkinputs.inputs(height, width)):
        with torch.no_grad():
            y = model(torch.from_numpy(x)).numpy()[0]
        idx = checkinputs.sample_cells(y[4], k)
        ref["idx%d" % k] = idx
        ref["val%d" % k] = y[:, idx]
        ref["sum%d" % k] = y.astype(np.float64).sum(axis=1)
    path = os.path.splitext(onnx_path)[0] + "-check.npz"
    np.savez_compressed(path, **ref)
    return path


def train_args(info, synthetic):
    """train.py's arguments that made a checkpoint, from its info."""
    arch = info.get("arch", {})
    hard = info.get("hard_negatives")
    return ("--steps %s --batch %s --size %s --lr %s --seed %s --threads %s "
            "--workers %s --width %s %s %s" % (
                tuple(info.get(k) for k in ("steps", "batch", "size", "lr", "seed",
                                            "threads", "workers"))
                + tuple(arch.get(k) for k in ("c4", "c8", "c16")))
            + (" --synthetic OUT/scenegen" if synthetic else "")
            + (" --hard-negatives train/%s" % hard["file"] if hard else "")
            + (" --large-weight %g" % info["large_weight"]
               if info.get("large_weight", 1.0) != 1.0 else "")
            + (" --ema %g" % info["ema"] if info.get("ema") else ""))


def card(cks, onnx_path, height, width):
    """The model card beside the model: the contract the element codes
    against, the rule for feeding frames, and how the model was made.
    card.py adds the confidence chosen on the training images and the
    held-out figures.  cks: the checkpoints of the members, one for a
    single net."""
    ck = cks[0]
    info = ck.get("info", {})
    arch = info.get("arch", {})
    # Trained on train/scenegen.py's frames too (their names say so).
    synthetic = any(n.startswith("scenegen-")
                    for n in info.get("training_images") or [])
    hard = info.get("hard_negatives")
    scenegen = ("python train/scenegen.py --scenegen BUILD/tools/scenegen "
                "--out OUT/scenegen, then " if synthetic else "")
    if len(cks) == 1:
        command = ("train/train.sh, which runs %spython train/train.py %s "
                   "--out OUT/vehicles.pt, then train/export.py OUT/vehicles.pt "
                   "models/vehicles.onnx" % (scenegen, train_args(info, synthetic)))
    else:
        # train.sh makes one member; an ensemble's are trained one by one.
        command = ("%s%s, then train/export.py %s "
                   "models/vehicles.onnx" % (
                       scenegen,
                       ", ".join("python train/train.py %s --out OUT/vehicles-%d.pt"
                                 % (train_args(c.get("info", {}), synthetic), k + 1)
                                 for k, c in enumerate(cks)),
                       " ".join("OUT/vehicles-%d.pt" % (k + 1) for k in range(len(cks)))))
    out = {
        "name": "libtrack vehicles",
        "file": os.path.basename(onnx_path),
        "licence": "CC-BY-SA 4.0 (see LICENSE.md)",
        "input": {"name": "images", "shape": [1, 3, height, width], "width": width,
                  "height": height, "format": "float32 NCHW, RGB, pixel / 255 in [0, 1]",
                  "fixed": True},
        "output": {"name": "output0", "shape": [1, 5, (height // 4) * (width // 4)],
                   "layout": "yolov8",
                   "rows": ["cx", "cy", "w", "h", "vehicle"],
                   "units": "cx, cy, w, h in input pixels; vehicle score in [0, 1], "
                            "sigmoid applied in the graph; one candidate per cell of "
                            "a stride-4 grid (raster order), so NMS is needed"},
        "classes": ["vehicle"],
        "label_classes_trained": {"0 car": "vehicle", "1 truck": "vehicle",
                                  "2 bus": "vehicle", "3 minibus": "vehicle",
                                  "4 cyclist": "not a target (none in these labels)"},
        "vehicle_size_px": {
            "trained": "cars 12-90 px long in net input (buses and trucks up to "
                       "about 3x that); best at 25-50 px",
            "per_source_labels": {}},
        "recommended": {
            "scale": "net pixels per frame pixel: 0.5 for frames of 1.5 megapixels "
                     "or more (1920x1080 video and 4000x2250 photographs of a drone "
                     "at about 100 m), 1.0 (native) for smaller frames such as the "
                     "KIT aerial images; in general a scale that makes cars 25-50 px "
                     "long",
            "tiling": "after scaling, tiles of at most %dx%d frame pixels overlapping "
                      "by tile_overlap (lt_detect_tiles), each put in the input at "
                      "scale 1 centred on a black (0) pad (lt_letterbox_fit, "
                      "allow_upscale 0); detections mapped back and merged by NMS "
                      "over the frame" % (width, height),
            "tile_overlap": 96,
            "confidence": 0.3,
            "low_confidence": 0.3,
            "low_confidence_chosen": "vehicledetect's low-confidence band, "
                                     "for templatetrack's second pass: 0.3 "
                                     "and 0.4 measured with bench/mot-peers.sh, "
                                     "mean MOTA over its five sequences 0.905 "
                                     "and 0.904 (scenegen traffic and the "
                                     "hover sequences over held-out "
                                     "photographs); chosen on those "
                                     "sequences, so the figures there are "
                                     "not independent of it",
            "nms_iou": 0.5,
            "nms_ios": 1.0},
        "training": {
            "command": command,
            "seed": info.get("seed"),
            "steps": info.get("steps"), "batch": info.get("batch"),
            "crop": info.get("size"), "threads": info.get("threads"),
            "workers": info.get("workers"), "arch": arch,
            "hard_negatives": hard,
            "large_weight": info.get("large_weight", 1.0),
            "ema": info.get("ema", 0.0),
            "wall_seconds": info.get("wall_s"), "cpu_seconds": info.get("cpu_s"),
            "framework": "PyTorch %s, ONNX opset 12 (TorchScript exporter)"
                         % info.get("torch"),
            "split": "train/split.txt",
            "images": sorted(info.get("training_images") or []),
            "shipped": "this model is the one trained without the held-out images"},
    }
    if len(cks) > 1:
        t = out["training"]
        t["ensemble"] = {
            "rule": "the graph runs every member on the input and writes the "
                    "mean of their decoded outputs (cx, cy, w, h, score), cell "
                    "by cell; the cost is the members' together",
            "members": [{"seed": i.get("seed"),
                         "hard_negatives": i.get("hard_negatives"),
                         "large_weight": i.get("large_weight", 1.0),
                         "ema": i.get("ema", 0.0),
                         "wall_seconds": i.get("wall_s"),
                         "cpu_seconds": i.get("cpu_s")}
                        for i in (c.get("info", {}) for c in cks)]}
        t["seed"] = [m["seed"] for m in t["ensemble"]["members"]]
        for k in ("wall_seconds", "cpu_seconds"):
            t[k] = round(sum(m[k] or 0 for m in t["ensemble"]["members"]), 1)
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("checkpoints", nargs="+", metavar="checkpoint",
                    help="one checkpoint, or several for an ensemble (the "
                         "mean of their outputs)")
    ap.add_argument("out")
    ap.add_argument("--width", type=int, default=960)
    ap.add_argument("--height", type=int, default=544)
    ap.add_argument("--raw", action="store_true",
                    help="export the last step's weights of a checkpoint "
                         "trained with --ema, not their moving average")
    a = ap.parse_args()
    torch.set_num_threads(2)
    members = [load(p, a.raw) for p in a.checkpoints]
    # One card describes them all: checked before anything is written.
    names = [sorted(c.get("info", {}).get("training_images") or [])
             for _, c in members]
    if any(n != names[0] for n in names):
        sys.exit("the members were trained on different images")
    model = export([n for n, _ in members], a.out, a.height, a.width)
    print("wrote", a.out, os.path.getsize(a.out), "bytes")
    cpath = os.path.splitext(a.out)[0] + ".json"
    with open(cpath, "w") as f:
        json.dump(card([c for _, c in members], a.out, a.height, a.width), f, indent=1)
        f.write("\n")
    print("wrote", cpath)
    print("wrote", write_reference(model, a.out, a.height, a.width))


if __name__ == "__main__":
    main()
