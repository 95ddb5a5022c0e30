"""Deterministic inputs for comparing the ONNX model in OpenCV with the
framework's output (export.py writes the reference, check-onnx.py compares).
Plain numpy with integer hashing, so the same bits come out anywhere."""
import numpy as np


def hash01(n, seed):
    """n pseudo-random numbers in [0, 1) from a counter hash (exact on any
    machine and numpy version)."""
    m = np.uint64(0xFFFFFFFF)
    x = (np.arange(n, dtype=np.uint64) * np.uint64(2654435761) + np.uint64(seed)) & m
    for _ in range(3):
        x = ((x ^ (x >> np.uint64(16))) * np.uint64(0x45D9F3B)) & m
    x = x ^ (x >> np.uint64(16))
    return (x & np.uint64(0xFFFFFF)).astype(np.float64) / float(1 << 24)


def scene(height, width):
    """Grey ground with painted, white, dark and grey car-sized boxes (with a
    darker window band), so that the check also covers high scores."""
    img = np.empty((3, height, width), np.float64)
    noise = hash01(height * width, 7).reshape(height, width)
    for c, g in enumerate((0.42, 0.43, 0.45)):
        img[c] = g + 0.06 * (noise - 0.5)
    r = hash01(6 * 400, 11).reshape(400, 6)
    colours = ((0.9, 0.9, 0.9), (0.1, 0.1, 0.12), (0.6, 0.1, 0.1), (0.55, 0.55, 0.58),
               (0.1, 0.2, 0.6))
    for k in range(400):
        long_, short = 16 + int(r[k, 2] * 40), 9 + int(r[k, 3] * 14)
        w, h = (long_, short) if r[k, 4] < 0.5 else (short, long_)
        x0 = int(r[k, 0] * (width - w))
        y0 = int(r[k, 1] * (height - h))
        col = colours[int(r[k, 5] * len(colours)) % len(colours)]
        for c in range(3):
            img[c, y0:y0 + h, x0:x0 + w] = col[c]
            if w > h:
                img[c, y0 + 2:y0 + h - 2, x0 + w // 4:x0 + w // 3] = col[c] * 0.4
            else:
                img[c, y0 + h // 4:y0 + h // 3, x0 + 2:x0 + w - 2] = col[c] * 0.4
    return img


def inputs(height, width):
    """Three 1x3xHxW float32 inputs in [0, 1]: a scene, noise, a gradient."""
    a = scene(height, width)
    b = hash01(3 * height * width, 3).reshape(3, height, width)
    yy, xx = np.mgrid[0:height, 0:width].astype(np.float64)
    c = np.stack([xx / width, yy / height, 0.5 + 0.5 * np.sin(xx / 17.0 + yy / 23.0)])
    return [v[None].astype(np.float32) for v in (a, b, c)]


def sample_cells(score, k):
    """Cells compared: the 200 best-scoring and 1000 fixed ones."""
    n = score.shape[0]
    top = np.argsort(-score, kind="stable")[:200]
    fixed = (hash01(1000, 100 + k) * n).astype(np.int64)
    return np.concatenate([top, fixed])
