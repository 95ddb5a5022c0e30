#!/usr/bin/python3
"""Checks that an ONNX model exported by train/export.py loads in OpenCV's DNN
module (Debian's OpenCV 4.6 is the one the element uses) and gives the
framework's output, within 1e-4, on the deterministic inputs of
checkinputs.py.  The reference is MODEL-check.npz beside the model (written
at export, from PyTorch).

    /usr/bin/python3 train/check-onnx.py models/vehicles.onnx

Exit status 0 when every compared value agrees, 1 when one does not, 2 when
the model or its reference cannot be read.
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import checkinputs  # noqa: E402

TOL = 1e-4


def main():
    if len(sys.argv) != 2:
        print("usage: check-onnx.py MODEL.onnx", file=sys.stderr)
        return 2
    import cv2
    model = sys.argv[1]
    refpath = os.path.splitext(model)[0] + "-check.npz"
    try:
        net = cv2.dnn.readNetFromONNX(model)
        ref = np.load(refpath)
    except (cv2.error, OSError) as e:
        print("cannot read %s or %s: %s" % (model, refpath, e), file=sys.stderr)
        return 2
    net.setPreferableBackend(cv2.dnn.DNN_BACKEND_OPENCV)
    net.setPreferableTarget(cv2.dnn.DNN_TARGET_CPU)
    # The input size is the one declared in the graph; the reference names it.
    n_cells = None
    ok = True
    print("OpenCV", cv2.__version__)
    h, w = (int(v) for v in ref["input_hw"])
    for k, x in enumerate(checkinputs.inputs(h, w)):
        net.setInput(x)
        y = net.forward()
        if y.ndim != 3 or y.shape[0] != 1 or y.shape[1] != 5:
            print("output shape %s, expected [1, 5, N]" % (y.shape,))
            return 1
        y = y[0]
        n_cells = y.shape[1]
        idx = ref["idx%d" % k]
        got = y[:, idx]
        want = ref["val%d" % k]
        # cx, cy, w, h are pixels (up to ~1000): compare them relative to
        # their size as well, scores absolutely.
        err_score = np.abs(got[4] - want[4]).max()
        err_box = (np.abs(got[:4] - want[:4]) / np.maximum(1.0, np.abs(want[:4]))).max()
        sums = y.astype(np.float64).sum(axis=1)
        err_sum = (np.abs(sums - ref["sum%d" % k]) / np.maximum(1.0, np.abs(ref["sum%d" % k]))).max()
        good = err_score <= TOL and err_box <= TOL and err_sum <= TOL
        ok = ok and good
        print("input %d: %d cells compared, max |score diff| %.2e, max box diff "
              "(relative) %.2e, row sums (relative) %.2e, best score %.4f: %s"
              % (k, len(idx), err_score, err_box, err_sum, float(want[4].max()),
                 "ok" if good else "MISMATCH"))
    print("output [1, 5, %d]: %s" % (n_cells, "ok" if ok else "MISMATCH"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
