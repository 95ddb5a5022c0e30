"""Images, labels, the held-out split and the scale rule of the vehicle detector.

Needs only numpy and OpenCV (any 4.x), so that the evaluation can run with
Debian's OpenCV 4.6, the runtime the GStreamer element uses.
"""
import os

import cv2
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_DATA = os.path.normpath(os.path.join(HERE, "..", "..", "shared", "data"))
FOLDERS = ("aerial-cars-dev", "minsk-dji0005")

# Files of jekhor/aerial-cars-dataset kept for independent evaluation or under
# a licence that does not allow use: never read, whatever is in the folders.
# MOS155-MOS179 (and the MunichStreet02- crops of them), DJI-00760-*,
# DJI_0762-*, harlem-*.
FORBIDDEN_PREFIXES = ("MOS155", "MOS156", "MOS157", "MOS158", "MOS159", "MOS16",
                      "MOS17", "DJI-00760-", "DJI_0762-", "harlem-")

# Label classes: 0 car, 1 truck, 2 bus, 3 minibus, 4 cyclist.  Classes 0-3
# are the one output class "vehicle"; cyclists (4) are no target in training
# and no label in the evaluation (these files have none).
VEHICLE_CLASSES = (0, 1, 2, 3)


def forbidden(name):
    base = os.path.basename(name)
    if base.startswith("MunichStreet02-"):
        base = base[len("MunichStreet02-"):]
    return base.startswith(FORBIDDEN_PREFIXES)


def kind_of(name):
    """The kind of source an image is, from its file name."""
    if name.startswith("scenegen-"):
        return "scenegen"
    if name.startswith("MunichStreet"):
        return "kit-munichstreet"
    if name.startswith("MOS"):
        return "kit-mos"
    if name.startswith("DJI_0005-"):
        return "minsk-dji0005"
    if name.startswith("DJI_0013-"):
        return "minsk-dji0013"
    return "minsk-photo"


def frame_scale(width, height):
    """The recommended scale (net pixels per frame pixel) for a frame of this
    size, for footage like this project's data: frames of 1.5 megapixels or
    more (1920x1080 video, 4000x2250 photographs of the drone over Minsk) are
    scaled by 1/2, smaller ones (the KIT aerial images) kept at native
    resolution.  Either way cars come out about 25-50 pixels long, the middle
    of the range the net was trained on (12-90)."""
    return 0.5 if width * height >= 1500000 else 1.0


def read_split(path=None):
    path = path or os.path.join(HERE, "split.txt")
    held = set()
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            folder, name = line.split(":", 1)
            held.add((folder, name))
    return held


def is_held_out(held, folder, name):
    return (folder, "*") in held or (folder, name) in held


def read_labels(txt, width, height, classes=False):
    """Boxes of vehicles as an array of rows x0, y0, x1, y1 in pixels; with
    classes, also their label classes (an int array)."""
    boxes, cls = [], []
    with open(txt) as f:
        for line in f:
            p = line.split()
            if len(p) != 5:
                continue
            c = int(p[0])
            if c not in VEHICLE_CLASSES:
                continue
            cx, cy, w, h = (float(v) for v in p[1:])
            boxes.append(((cx - w / 2) * width, (cy - h / 2) * height,
                          (cx + w / 2) * width, (cy + h / 2) * height))
            cls.append(c)
    boxes = np.array(boxes, np.float32).reshape(-1, 4)
    if classes:
        return boxes, np.array(cls, np.int64)
    return boxes


def list_images(data_dir=None, which="train", split=None, synthetic=None):
    """(folder, name, image path, label path) of the training or held-out
    images, sorted, the forbidden files never listed; with synthetic (a
    folder of train/scenegen.py), its images too, all of them training
    images."""
    data_dir = data_dir or DEFAULT_DATA
    held = read_split(split)
    out = []
    folders = [(f, os.path.join(data_dir, f)) for f in FOLDERS]
    if synthetic and which in ("train", "all"):
        folders.append(("scenegen", synthetic))
    for folder, d in folders:
        if not os.path.isdir(d):
            continue
        for name in sorted(os.listdir(d)):
            stem, ext = os.path.splitext(name)
            if ext.lower() not in (".png", ".jpg", ".jpeg"):
                continue
            if forbidden(name):
                continue
            txt = os.path.join(d, stem + ".txt")
            if not os.path.exists(txt):
                continue
            h = is_held_out(held, folder, name)
            if (which == "train" and not h) or (which == "heldout" and h) or which == "all":
                out.append((folder, name, os.path.join(d, name), txt))
    return out


def load_rgb(path):
    im = cv2.imread(path, cv2.IMREAD_COLOR)
    if im is None:
        raise IOError("cannot read image %s" % path)
    return cv2.cvtColor(im, cv2.COLOR_BGR2RGB)


# ---- the element's side: tiles, letterbox, NMS (as libtrack/lt-detect.h) ----

def tiles(fw, fh, tw, th, overlap):
    """The grid of lt_detect_tiles(): fewest tiles of at most tw x th that
    overlap by at least `overlap`, evenly spaced, the last flush with the
    edge."""
    def axis(f, t):
        if f <= t:
            return [(0, f)]
        n = 1 + -(-(f - t) // (t - overlap))
        return [((i * (f - t)) // (n - 1), t) for i in range(n)]
    return [(x, y, w, h) for (y, h) in axis(fh, th) for (x, w) in axis(fw, tw)]


def iou_ios(a, b):
    """IoU and intersection over the smaller box of box a against rows b
    (x0, y0, x1, y1)."""
    ix = np.clip(np.minimum(a[2], b[:, 2]) - np.maximum(a[0], b[:, 0]), 0, None)
    iy = np.clip(np.minimum(a[3], b[:, 3]) - np.maximum(a[1], b[:, 1]), 0, None)
    inter = ix * iy
    aa = (a[2] - a[0]) * (a[3] - a[1])
    ab = (b[:, 2] - b[:, 0]) * (b[:, 3] - b[:, 1])
    return inter / np.maximum(aa + ab - inter, 1e-9), inter / np.maximum(np.minimum(aa, ab), 1e-9)


def nms(boxes, scores, iou_thr, ios_thr=1.0):
    """Greedy class-agnostic NMS as lt_detect_nms(); indices kept, best first."""
    order = np.argsort(-scores, kind="stable")
    keep = []
    for i in order:
        if keep:
            iou, ios = iou_ios(boxes[i], boxes[keep])
            if (iou > iou_thr).any() or (ios_thr < 1.0 and (ios > ios_thr).any()):
                continue
        keep.append(i)
    return np.array(keep, np.int64)
