#!/bin/sh
# Trains the project's vehicle detector from scratch and exports it:
#   train/train.sh [OUT_DIR]
# Creates a virtual environment (VENV, default /work/venv-train; outside the
# repository) with train/requirements.txt, renders the synthetic frames of
# train/scenegen.py, trains on them and ../shared/data (DATA to override)
# with the fixed seed, exports models/vehicles.onnx and its check
# reference, checks it in Debian's OpenCV (python3-opencv) when present, and
# evaluates it on the held-out images of train/split.txt.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
repo=$(dirname "$here")
out=${1:-/work/train-out}
venv=${VENV:-/work/venv-train}
data=${DATA:-$repo/../shared/data}
py=${PYTHON:-/usr/bin/python3}

if [ ! -d "$data/aerial-cars-dev" ]; then
    echo "train.sh: no training data at $data (set DATA)" >&2
    exit 1
fi
if [ ! -x "$venv/bin/python" ]; then
    "$py" -m venv "$venv"
fi
"$venv/bin/pip" install --quiet -r "$here/requirements.txt"
mkdir -p "$out"
# The synthetic frames: tools/scenegen of a build of this checkout (SCENEGEN
# to give one), libtrack and tools only.
scenegen=${SCENEGEN:-}
if [ -z "$scenegen" ]; then
    b=$out/build-tools
    if [ ! -f "$b/build.ninja" ]; then
        meson setup "$b" "$repo" -Dtools=enabled -Dgst=disabled \
            -Dbench=disabled -Dtests=disabled -Dopencv=disabled \
            -Dusb=disabled >/dev/null
    fi
    ninja -C "$b" tools/scenegen >/dev/null
    scenegen=$b/tools/scenegen
fi
rm -rf "$out/scenegen"
"$venv/bin/python" "$here/scenegen.py" --scenegen "$scenegen" \
    --out "$out/scenegen"
/usr/bin/time -v "$venv/bin/python" "$here/train.py" --data "$data" \
    --synthetic "$out/scenegen" --out "$out/vehicles.pt" 2>&1 |
    tee "$out/train.log"
"$venv/bin/python" "$here/export.py" "$out/vehicles.pt" "$repo/models/vehicles.onnx"
if /usr/bin/python3 -c 'import cv2' 2>/dev/null; then
    m=$repo/models/vehicles.onnx
    /usr/bin/python3 "$here/check-onnx.py" "$m"
    # The confidence is chosen on the training images, then the held-out
    # figures are measured at it.
    /usr/bin/python3 "$here/evaluate.py" --data "$data" --which train \
        --json "$out/eval-train.json" "$m"
    /usr/bin/python3 "$here/card.py" threshold "$repo/models/vehicles.json" "$out/eval-train.json"
    /usr/bin/python3 "$here/evaluate.py" --data "$data" --json "$out/eval-heldout.json" "$m"
    /usr/bin/python3 "$here/evaluate.py" --data "$data" --scale native \
        --json "$out/eval-heldout-native.json" "$m"
    /usr/bin/python3 "$here/card.py" figures "$repo/models/vehicles.json" \
        "$out/eval-heldout.json" "$out/eval-heldout-native.json"
else
    echo "train.sh: python3-opencv not installed: ONNX check and evaluation skipped" >&2
fi
