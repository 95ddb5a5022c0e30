"""Training samples: random crops of the training images seen from above at
any rotation, mirrored or not, at a random scale, with random brightness,
contrast, colour, blur, noise and JPEG quality; and their stride-4 targets."""
import math

import cv2
import numpy as np

import data

STRIDE = 4
# Scale of the net's input relative to the recommended one (data.frame_scale):
# cars come out 12-90 pixels long.
SCALE_RANGE = (0.35, 1.8)
# Sampling weight of each kind of training image.
# scenegen, the drawn vehicles of the project's synthetic clips
# (train/scenegen.py), as one kind more.
KIND_WEIGHTS = {"kit-mos": 0.2, "kit-munichstreet": 0.2, "minsk-dji0005": 0.2,
                "minsk-dji0013": 0.2, "minsk-photo": 0.2, "scenegen": 0.2}
# Crops centred near a vehicle; of the others, on an image with hard
# negatives (train/mine.py: where an earlier model fired with no vehicle),
# this share is centred near one of them instead of anywhere.
VEHICLE_SHARE = 0.7
HARD_SHARE = 0.7
# The vehicle a crop is centred near is drawn with this weight for a large
# one (label classes 1-3: truck, bus, minibus; 63 of the 1346 training
# labels) against 1 for a car (train.py --large-weight; 1: uniformly).
LARGE_CLASSES = (1, 2, 3)


class Image:
    def __init__(self, folder, name, path, txt):
        rgb = data.load_rgb(path)
        self.name = name
        self.kind = data.kind_of(name)
        h, w = rgb.shape[:2]
        self.boxes, self.classes = data.read_labels(txt, w, h, classes=True)
        self.base_scale = data.frame_scale(w, h)
        # Pyramid by area averaging, so that strong downscaling does not alias.
        self.levels = [rgb]
        while min(self.levels[-1].shape[:2]) > 200:
            p = self.levels[-1]
            self.levels.append(cv2.resize(p, (p.shape[1] // 2, p.shape[0] // 2),
                                          interpolation=cv2.INTER_AREA))


def load_training_images(data_dir=None, split=None, synthetic=None):
    return [Image(*t) for t in data.list_images(data_dir, "train", split,
                                                 synthetic)]


def load_hard_negatives(path):
    """Image name -> array of hard negatives' centres (cx, cy), from a file of
    train/mine.py."""
    import json
    with open(path) as f:
        j = json.load(f)
    return {n: np.array([v[:2] for v in rows], np.float64).reshape(-1, 2)
            for n, rows in j["images"].items()}


class Sampler:
    def __init__(self, images, size, seed, hard=None, large_weight=1.0):
        self.images = images
        self.hard = hard or {}
        # Per image, the cumulative weights of its vehicles (None: uniform).
        self.box_cdf = {}
        if large_weight != 1.0:
            for im in images:
                wt = np.where(np.isin(im.classes, LARGE_CLASSES), large_weight, 1.0)
                if len(wt) and (wt != 1.0).any():
                    self.box_cdf[im.name] = np.cumsum(wt) / wt.sum()
        self.size = size
        self.rng = np.random.default_rng(seed)
        kinds = sorted({im.kind for im in images})
        self.by_kind = {k: [im for im in images if im.kind == k] for k in kinds}
        wts = np.array([KIND_WEIGHTS.get(k, 0.2) for k in kinds], np.float64)
        self.kinds = kinds
        self.kind_p = wts / wts.sum()

    def _geometry(self, im):
        r = self.rng
        lo, hi = (math.log(v) for v in SCALE_RANGE)
        if r.random() < 0.5:
            ls = r.uniform(lo, hi)
        else:
            ls = r.uniform(math.log(0.7), math.log(1.4))
        s = im.base_scale * math.exp(ls)
        theta = r.uniform(0, 2 * math.pi)
        flip = r.random() < 0.5
        h, w = im.levels[0].shape[:2]
        hard = self.hard.get(im.name)
        j = self.size / 2 / s
        if len(im.boxes) and r.random() < VEHICLE_SHARE:
            cdf = self.box_cdf.get(im.name)
            if cdf is None:
                b = im.boxes[r.integers(len(im.boxes))]
            else:
                b = im.boxes[min(int(np.searchsorted(cdf, r.random(), side="right")),
                                 len(cdf) - 1)]
            c = np.array([(b[0] + b[2]) / 2 + r.uniform(-j, j),
                          (b[1] + b[3]) / 2 + r.uniform(-j, j)])
        elif hard is not None and len(hard) and r.random() < HARD_SHARE:
            p = hard[r.integers(len(hard))]
            c = np.array([p[0] + r.uniform(-j, j), p[1] + r.uniform(-j, j)])
        else:
            c = np.array([r.uniform(0, w), r.uniform(0, h)])
        return s, theta, flip, c

    def sample(self):
        r = self.rng
        kind = self.kinds[r.choice(len(self.kinds), p=self.kind_p)]
        group = self.by_kind[kind]
        im = group[r.integers(len(group))]
        s, theta, flip, c = self._geometry(im)
        S = self.size
        # Pyramid level whose scale is the smallest still >= s.
        lvl = 0
        while lvl + 1 < len(im.levels) and 0.5 ** (lvl + 1) >= s:
            lvl += 1
        ls = 0.5 ** lvl
        # Frame point p (level-0 pixels) -> out = s * R * F * (p - c) + S/2.
        cs, sn = math.cos(theta), math.sin(theta)
        A = s * np.array([[cs, -sn], [sn, cs]])
        if flip:
            A = A @ np.array([[-1.0, 0.0], [0.0, 1.0]])
        t = np.array([S / 2, S / 2]) - A @ c
        # For the pyramid level: p0 = (p_level + 0.5) / ls - 0.5.
        Al = A / ls
        tl = t + A @ (np.array([0.5, 0.5]) / ls - 0.5)
        M = np.hstack([Al, tl[:, None]])
        border = 0 if r.random() < 0.5 else int(r.integers(0, 256))
        img = cv2.warpAffine(im.levels[lvl], M, (S, S), flags=cv2.INTER_LINEAR,
                             borderMode=cv2.BORDER_CONSTANT,
                             borderValue=(border, border, border))
        boxes = self._boxes(im.boxes, A, t)
        img = self._photometric(img)
        return img, boxes

    def _boxes(self, boxes, A, t):
        """Centres mapped exactly; sizes as the box of the ellipse inscribed
        in the label box, turned (the label box's own corners would make a
        car at 45 degrees far too big)."""
        if not len(boxes):
            return np.zeros((0, 4), np.float32)
        cx = (boxes[:, 0] + boxes[:, 2]) / 2
        cy = (boxes[:, 1] + boxes[:, 3]) / 2
        w = boxes[:, 2] - boxes[:, 0]
        h = boxes[:, 3] - boxes[:, 1]
        # Boxes are in continuous coordinates (pixel i spans [i, i + 1)),
        # the warp in pixel indices.
        c = (A @ (np.stack([cx, cy]) - 0.5)) + t[:, None] + 0.5
        nw = np.sqrt((A[0, 0] * w) ** 2 + (A[0, 1] * h) ** 2)
        nh = np.sqrt((A[1, 0] * w) ** 2 + (A[1, 1] * h) ** 2)
        out = np.stack([c[0], c[1], nw, nh], 1).astype(np.float32)
        S = self.size
        keep = (out[:, 0] >= 0) & (out[:, 0] < S) & (out[:, 1] >= 0) & (out[:, 1] < S)
        return out[keep]

    def _photometric(self, img):
        r = self.rng
        x = img.astype(np.float32) / 255.0
        if r.random() < 0.8:
            x = (x - 0.5) * r.uniform(0.6, 1.4) + 0.5 + r.uniform(-0.15, 0.15)
            x = x * r.uniform(0.9, 1.1, size=3).astype(np.float32)
        if r.random() < 0.5:
            grey = x.mean(axis=2, keepdims=True)
            x = grey + (x - grey) * r.uniform(0.2, 1.4)
        x = np.clip(x, 0.0, 1.0)
        if r.random() < 0.3:
            x = x ** r.uniform(0.7, 1.4)
        if r.random() < 0.3:
            x = cv2.GaussianBlur(x, (0, 0), r.uniform(0.3, 1.3))
        if r.random() < 0.3:
            x = x + r.normal(0, r.uniform(0.005, 0.03), size=x.shape).astype(np.float32)
        u8 = np.clip(x * 255.0 + 0.5, 0, 255).astype(np.uint8)
        if r.random() < 0.5:
            ok, enc = cv2.imencode(".jpg", u8, [cv2.IMWRITE_JPEG_QUALITY, int(r.integers(30, 96))])
            u8 = cv2.imdecode(enc, cv2.IMREAD_UNCHANGED)
        return u8


def targets(boxes, size):
    """Stride-4 targets of one sample: heatmap [G, G] (1 at each vehicle's
    centre cell, a Gaussian around it), offset and log-size maps [2, G, G]
    (in cells) and their weight [G, G] (the Gaussian, where >= 0.5)."""
    G = size // STRIDE
    hm = np.zeros((G, G), np.float32)
    off = np.zeros((2, G, G), np.float32)
    lsz = np.zeros((2, G, G), np.float32)
    wt = np.zeros((G, G), np.float32)
    for cx, cy, w, h in boxes:
        gx, gy = cx / STRIDE - 0.5, cy / STRIDE - 0.5
        ix, iy = int(round(gx)), int(round(gy))
        ix, iy = min(max(ix, 0), G - 1), min(max(iy, 0), G - 1)
        sigma = max(0.5, 0.12 * math.sqrt(w * h) / STRIDE)
        rad = int(math.ceil(3 * sigma))
        x0, x1 = max(0, ix - rad), min(G, ix + rad + 1)
        y0, y1 = max(0, iy - rad), min(G, iy + rad + 1)
        xs = np.arange(x0, x1, dtype=np.float32)
        ys = np.arange(y0, y1, dtype=np.float32)
        g = np.exp(-((xs[None] - ix) ** 2 + (ys[:, None] - iy) ** 2) / (2 * sigma * sigma))
        hm[y0:y1, x0:x1] = np.maximum(hm[y0:y1, x0:x1], g)
        # Regression where this vehicle's Gaussian is the strongest and >= 0.5.
        sel = (g >= 0.5) & (g > wt[y0:y1, x0:x1])
        if not sel.any():
            continue
        wt_view = wt[y0:y1, x0:x1]
        wt_view[sel] = g[sel]
        XX = np.broadcast_to(xs[None], g.shape)
        YY = np.broadcast_to(ys[:, None], g.shape)
        off[0, y0:y1, x0:x1][sel] = (gx - XX)[sel]
        off[1, y0:y1, x0:x1][sel] = (gy - YY)[sel]
        lsz[0, y0:y1, x0:x1][sel] = math.log(max(w, 1.0) / STRIDE)
        lsz[1, y0:y1, x0:x1][sel] = math.log(max(h, 1.0) / STRIDE)
    return hm, off, lsz, wt
