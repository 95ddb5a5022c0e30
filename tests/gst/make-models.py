#!/usr/bin/python3
# Writes the small ONNX models that test-vehicledetect runs, into OUTDIR:
# nets whose output is a known constant tensor (so the decoded boxes are
# known exactly), one whose class scores are the mean R, G and B of its
# input (so the letterbox's pixels and channel order are checked), and one
# with an output shape no detector has.  Needs python3-onnx (Debian).
# Usage: make-models.py OUTDIR
import os
import sys

import numpy as np
import onnx
from onnx import TensorProto, helper, numpy_helper

H = W = 64


def save(path, nodes, inits, out_shape, in_shape=(1, 3, H, W)):
    graph = helper.make_graph(
        nodes, "m",
        [helper.make_tensor_value_info("images", TensorProto.FLOAT,
                                       list(in_shape))],
        [helper.make_tensor_value_info("output", TensorProto.FLOAT,
                                       list(out_shape))], inits)
    model = helper.make_model(graph,
                              opset_imports=[helper.make_opsetid("", 12)])
    model.ir_version = 7
    onnx.checker.check_model(model)
    onnx.save(model, path)


def constant(path, const, in_shape=(1, 3, H, W)):
    """A net whose output is const (3 dims): a convolution of the input
    with zero weights, as large as const, plus const (OpenCV needs the
    output tied to the input)."""
    ch, n = const.shape[1], int(np.prod(const.shape)) // const.shape[1]
    h, w = in_shape[2], in_shape[3]
    inits = [
        numpy_helper.from_array(np.zeros((ch, 3, h, w - n + 1), np.float32),
                                "zero"),
        numpy_helper.from_array(np.array(const.shape, np.int64), "shape"),
        numpy_helper.from_array(const.astype(np.float32), "const"),
    ]
    nodes = [
        helper.make_node("Conv", ["images", "zero"], ["conv"],
                         kernel_shape=[h, w - n + 1]),
        helper.make_node("Reshape", ["conv", "shape"], ["flat"]),
        helper.make_node("Add", ["flat", "const"], ["output"]),
    ]
    save(path, nodes, inits, const.shape, in_shape)


def main():
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)

    # YOLOv8, [1, 4 + 3, 4]: one column per candidate.
    v8 = np.array([
        # cx, cy, w, h, class 0, 1, 2
        [32, 32, 16, 8, 0.9, 0.1, 0.2],
        [16, 40, 8, 8, 0.1, 0.8, 0.3],
        [40, 20, 12, 6, 0.1, 0.1, 0.1],
        [48, 20, 10, 6, 0.2, 0.3, 0.6],
    ], np.float32).T[None]
    constant(os.path.join(out, "v8.onnx"), v8)

    # YOLOv5, [1, 3, 5 + 2]: one row per candidate, objectness 5th.
    v5 = np.array([
        [32, 32, 16, 8, 0.8, 0.5, 1.0],
        [20, 44, 12, 12, 0.5, 0.9, 0.1],
        [40, 20, 8, 8, 0.1, 0.9, 0.9],
    ], np.float32)[None]
    constant(os.path.join(out, "v5.onnx"), v5)

    # One box 60 x 40 at the centre of every tile.
    constant(os.path.join(out, "tile.onnx"),
             np.array([[32, 32, 60, 40, 0.9]], np.float32).T[None])

    # An output in neither layout, [1, 2, 3, 4].
    inits = [
        numpy_helper.from_array(np.zeros((24, 3, H, W), np.float32), "zero"),
        numpy_helper.from_array(np.array([1, 2, 3, 4], np.int64), "shape"),
    ]
    nodes = [
        helper.make_node("Conv", ["images", "zero"], ["conv"],
                         kernel_shape=[H, W]),
        helper.make_node("Reshape", ["conv", "shape"], ["output"]),
    ]
    save(os.path.join(out, "shape4.onnx"), nodes, inits, (1, 2, 3, 4))

    # YOLOv8, [1, 4 + 3, 1]: a fixed box whose class scores are the mean
    # R, G and B of the input (the letterbox's pixels and order).
    inits = [
        numpy_helper.from_array(np.array([1, 3, 1], np.int64), "shape"),
        numpy_helper.from_array(np.array([0, 4, 0, 0, 0, 0], np.int64),
                                "pads"),
        numpy_helper.from_array(
            np.array([32, 32, 16, 8, 0, 0, 0], np.float32).reshape(1, 7, 1),
            "box"),
    ]
    nodes = [
        helper.make_node("GlobalAveragePool", ["images"], ["mean"]),
        helper.make_node("Reshape", ["mean", "shape"], ["rgb"]),
        helper.make_node("Pad", ["rgb", "pads"], ["padded"]),
        helper.make_node("Add", ["padded", "box"], ["output"]),
    ]
    save(os.path.join(out, "mean.onnx"), nodes, inits, (1, 7, 1))
    # The same with an input size that is not fixed (H x W named, not
    # given).
    save(os.path.join(out, "dynamic.onnx"), nodes, inits, (1, 7, 1),
         (1, 3, "height", "width"))


main()
