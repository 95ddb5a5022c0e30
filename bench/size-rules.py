#!/usr/bin/python3
"""How many labelled vehicles of the real footage fit vehicleextract's size
bounds: the default size-rule=vehicle (from 1/64 of the frame's shorter side
to W/3 x H/3) and the paper's (W/10 x H/10 to W/3 x H/3).  A box outside the
bounds is one the size filter drops, whatever the saturation says.

Reads the labels (YOLO style "class cx cy w h", normalised) of
../shared/data/minsk-dji0005 and ../shared/data/aerial-cars-dev (the
development set only; the files kept for independent evaluation are not
there) and the image sizes from the PNG / JPEG headers.  Prints a Markdown
table.  Skips (exit 77) with a message when the data are absent.

Usage: bench/size-rules.py [DATA_DIR]   (default ../shared/data)
"""
import glob
import os
import struct
import sys


def image_size(path):
    """(width, height) from a PNG's IHDR or a JPEG's first SOF marker."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] == b"\x89PNG\r\n\x1a\n":
        return struct.unpack(">II", data[16:24])
    i = 2
    while i + 9 < len(data):
        if data[i] != 0xFF:
            i += 1
            continue
        marker = data[i + 1]
        if marker in (0xC0, 0xC1, 0xC2, 0xC3):
            h, w = struct.unpack(">HH", data[i + 5:i + 9])
            return w, h
        if marker in (0xD8, 0x01) or 0xD0 <= marker <= 0xD7:
            i += 2
            continue
        i += 2 + struct.unpack(">H", data[i + 2:i + 4])[0]
    raise ValueError("%s: no image size found" % path)


def bounds(rule, w, h):
    """(min_w, min_h, max_w, max_h) as lt_extract_vehicle_bounds and the
    paper's rule resolve them for a w x h frame."""
    if rule == "vehicle":
        lo = (min(w, h) + 63) // 64
        return lo, lo, w // 3, h // 3
    return (w + 9) // 10, (h + 9) // 10, w // 3, h // 3


def main(argv):
    top = argv[1] if len(argv) > 1 else os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "..", "shared",
        "data")
    sets = ["minsk-dji0005", "aerial-cars-dev"]
    if not all(os.path.isdir(os.path.join(top, s)) for s in sets):
        print("SKIP: no %s under %s" % (" or ".join(sets), top))
        return 77
    print("| data | frame sizes | labelled boxes | inside size-rule=vehicle "
          "| inside size-rule=paper |")
    print("|---|---|---:|---:|---:|")
    for s in sets:
        n = 0
        inside = {"vehicle": 0, "paper": 0}
        sizes = set()
        for label in sorted(glob.glob(os.path.join(top, s, "*.txt"))):
            if os.path.basename(label) == "classes.txt":
                continue
            stem = label[:-4]
            image = next((stem + e for e in (".jpg", ".JPG", ".png")
                          if os.path.exists(stem + e)), None)
            if not image:
                continue
            w, h = image_size(image)
            sizes.add("%dx%d" % (w, h))
            with open(label) as f:
                for line in f:
                    v = line.split()
                    if len(v) != 5:
                        continue
                    bw, bh = float(v[3]) * w, float(v[4]) * h
                    n += 1
                    for rule in inside:
                        b = bounds(rule, w, h)
                        if b[0] <= bw <= b[2] and b[1] <= bh <= b[3]:
                            inside[rule] += 1
        print("| %s | %s | %d | %d (%.1f%%) | %d (%.1f%%) |" % (
            s, ", ".join(sorted(sizes)), n, inside["vehicle"],
            100.0 * inside["vehicle"] / max(n, 1), inside["paper"],
            100.0 * inside["paper"] / max(n, 1)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
