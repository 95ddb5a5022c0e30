#!/usr/bin/env python3
"""ByteTrack (the supervision package's) fed the detections that
bench/mot-detections wrote, frame by frame, its tracks written as
MOTChallenge text for tools/evaluate (bench/mot-peers.sh runs it, in the
venv of bench/requirements-peers.txt).

  bytetrack-peer.py --detections DETS.txt --frames N --out TRACKS.txt
                    [--frame-rate 30] [--activation 0.25] [--lost 30]
                    [--match 0.8] [--min-frames 1]

DETS.txt: frame,-1,left,top,width,height,confidence,... one detection a
line, frames 1..N (a frame without a line has no detection; the tracker is
still stepped on it).  TRACKS.txt: frame,id,left,top,width,height,conf,
-1,-1,-1 for every detection ByteTrack gives an id on that frame (its box
is the detection's).  The options are ByteTrack's own, with its defaults:
track_activation_threshold, lost_track_buffer, minimum_matching_threshold,
frame_rate and minimum_consecutive_frames.
"""
import argparse
import sys

import numpy as np
import supervision as sv


def read_detections(path, frames):
    per_frame = [[] for _ in range(frames + 1)]
    with open(path) as f:
        for lineno, line in enumerate(f, 1):
            line = line.strip()
            if not line:
                continue
            field = line.split(",")
            try:
                frame = int(field[0])
                left, top, w, h, conf = (float(v) for v in field[2:7])
            except (ValueError, IndexError):
                sys.exit(f"bytetrack-peer: {path}:{lineno}: expected "
                         "frame,-1,left,top,width,height,confidence")
            if not 1 <= frame <= frames:
                sys.exit(f"bytetrack-peer: {path}:{lineno}: frame {frame} "
                         f"outside 1..{frames}")
            if not all(np.isfinite([left, top, w, h, conf])) or w <= 0 or \
                    h <= 0:
                print(f"bytetrack-peer: {path}:{lineno}: bad box ignored",
                      file=sys.stderr)
                continue
            per_frame[frame].append((left, top, left + w, top + h, conf))
    return per_frame


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--detections", required=True)
    ap.add_argument("--frames", type=int, required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--frame-rate", type=int, default=30)
    ap.add_argument("--activation", type=float, default=0.25)
    ap.add_argument("--lost", type=int, default=30)
    ap.add_argument("--match", type=float, default=0.8)
    ap.add_argument("--min-frames", type=int, default=1)
    a = ap.parse_args()
    if a.frames < 1:
        sys.exit("bytetrack-peer: --frames must be >= 1")
    per_frame = read_detections(a.detections, a.frames)
    tracker = sv.ByteTrack(track_activation_threshold=a.activation,
                           lost_track_buffer=a.lost,
                           minimum_matching_threshold=a.match,
                           frame_rate=a.frame_rate,
                           minimum_consecutive_frames=a.min_frames)
    n_out = 0
    with open(a.out, "w") as out:
        for frame in range(1, a.frames + 1):
            d = per_frame[frame]
            if d:
                arr = np.array(d, dtype=np.float64)
                dets = sv.Detections(xyxy=arr[:, :4], confidence=arr[:, 4],
                                     class_id=np.zeros(len(d), dtype=int))
            else:
                dets = sv.Detections.empty()
            tracked = tracker.update_with_detections(dets)
            if len(tracked) == 0:
                continue
            for box, tid, conf in zip(tracked.xyxy, tracked.tracker_id,
                                      tracked.confidence):
                x0, y0, x1, y1 = (float(v) for v in box)
                out.write(f"{frame},{int(tid)},{x0:.2f},{y0:.2f},"
                          f"{x1 - x0:.2f},{y1 - y0:.2f},{float(conf):.4f},"
                          "-1,-1,-1\n")
                n_out += 1
    print(f"bytetrack-peer: supervision {sv.__version__}, {a.frames} "
          f"frames, {sum(len(d) for d in per_frame)} detections in, "
          f"{n_out} tracked boxes out")


if __name__ == "__main__":
    main()
