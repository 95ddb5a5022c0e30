#!/usr/bin/python3
"""The results of a run of pipelines/file-track.sh, for a person to read.

Reads templatetrack's statistics CSV (one row per frame, cumulative
counts) and tracks file (MOTChallenge text) and writes

  summary.json  frames, fps, tracks, vehicles counted, the count lines' counts
                per direction and mean speeds, the origin-destination table;
  counts.png    the vehicles in view and the cumulative count over time, and
                each count line's crossings (matplotlib; left out, with a
                warning, where matplotlib is missing);

and prints the summary as text.  The line columns (line1_pos, line1_neg,
line1_kmh, ...) are read when the CSV has them; without them "lines" is [].

Usage: summary.py STATS TRACKS OUTDIR [--input NAME] [--truth FILE]
         [--no-plot]
  --truth   scenegen's ground truth of the clip: the vehicles in it, and
            how many of them are saturated (what colour extraction finds)
Exit status: 0, or 2 (a usage error), or 1 (a file that cannot be read or
is not a statistics CSV).
"""
import csv
import json
import os
import re
import sys

SIDES = "NESW"


class Bad(Exception):
    pass


def number(text, what, kind=float):
    """The value of a CSV cell; an empty cell is None."""
    if text is None or text == "":
        return None
    try:
        return kind(text)
    except ValueError:
        raise Bad("%s: %r is not a number" % (what, text)) from None


def read_stats(path):
    """The header and the rows of the statistics CSV."""
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except OSError as e:
        raise Bad("cannot read %s: %s" % (path, e.strerror)) from None
    if not rows:
        raise Bad("%s is empty" % path)
    head = rows[0]
    for need in ("frame", "pts", "in_view", "total", "flow_per_minute"):
        if need not in head:
            raise Bad("%s has no column %s: not templatetrack's statistics"
                      % (path, need))
    out = []
    for n, row in enumerate(rows[1:], 2):
        if len(row) != len(head):
            raise Bad("%s:%d: %d fields, the header has %d"
                      % (path, n, len(row), len(head)))
        out.append(dict(zip(head, row)))
    return head, out


def line_numbers(head):
    """The count lines the header has columns for, in order."""
    found = set()
    for name in head:
        m = re.fullmatch(r"line([0-9]+)_(pos|neg|kmh)", name)
        if m:
            found.add(int(m.group(1)))
    return sorted(found)


def count_tracks(path):
    ids = set()
    try:
        with open(path) as f:
            for n, line in enumerate(f, 1):
                fields = line.strip().split(",")
                if len(fields) < 2:
                    raise Bad("%s:%d: not MOTChallenge text" % (path, n))
                ids.add(fields[1])
    except OSError as e:
        raise Bad("cannot read %s: %s" % (path, e.strerror)) from None
    return len(ids)


def count_truth(path):
    ids, saturated = set(), set()
    try:
        with open(path) as f:
            for line in f:
                t = line.strip().split(",")
                if len(t) >= 10:
                    ids.add(t[1])
                    if t[9] == "saturated":
                        saturated.add(t[1])
    except OSError as e:
        raise Bad("cannot read %s: %s" % (path, e.strerror)) from None
    return len(ids), len(saturated)


def summarize(stats, tracks, name=None):
    head, rows = read_stats(stats)
    last = rows[-1] if rows else {}
    s = {"input": name, "frames": len(rows), "fps": None,
         "duration_s": None}
    pts = [number(r["pts"], "pts") for r in rows]
    if len(rows) >= 2 and pts[0] is not None and pts[-1] is not None \
            and pts[-1] > pts[0]:
        # The frames' rate over the stream, and its length: one frame
        # interval more than last minus first.
        fps = (len(rows) - 1) / (pts[-1] - pts[0])
        s["fps"] = round(fps, 3)
        s["duration_s"] = round(pts[-1] - pts[0] + 1 / fps, 3)
    s["tracks"] = count_tracks(tracks)
    s["vehicles_counted"] = number(last.get("total"), "total", int) or 0
    s["in_view_at_end"] = number(last.get("in_view"), "in_view", int) or 0
    s["flow_per_minute"] = number(last.get("flow_per_minute"), "flow")
    lines = []
    crossings = kmh_sum = 0
    for k in line_numbers(head):
        pos = number(last.get("line%d_pos" % k), "line%d_pos" % k, int) or 0
        neg = number(last.get("line%d_neg" % k), "line%d_neg" % k, int) or 0
        kmh = number(last.get("line%d_kmh" % k), "line%d_kmh" % k)
        lines.append({"line": k, "pos": pos, "neg": neg, "total": pos + neg,
                      "mean_kmh": kmh})
        if kmh is not None and pos + neg > 0:
            crossings += pos + neg
            kmh_sum += kmh * (pos + neg)
    s["lines"] = lines
    # Over every line, each line's mean weighted by its crossings.
    s["mean_kmh"] = round(kmh_sum / crossings, 3) if crossings else None
    od = {}
    for o in SIDES:
        od[o] = {}
        for d in SIDES:
            col = "od_%s_%s" % (o, d)
            if col in head:
                od[o][d] = number(last.get(col), col, int) or 0
    s["origin_destination"] = od
    s["unknown"] = number(last.get("unknown"), "unknown", int) or 0
    return s, rows, head


def text(s):
    out = ["frames:           %d" % s["frames"]]
    if s["fps"] is not None:
        out.append("fps:              %g" % s["fps"])
    out += ["tracks found:     %d" % s["tracks"],
           "vehicles counted: %d (flow %.1f a minute at the end)"
           % (s["vehicles_counted"], s["flow_per_minute"] or 0.0)]
    for ln in s["lines"]:
        out.append("line %d:           %d crossings (%d +, %d -)%s"
                   % (ln["line"], ln["total"], ln["pos"], ln["neg"],
                      "" if ln["mean_kmh"] is None
                      else ", mean %.1f km/h" % ln["mean_kmh"]))
    od = ["%s->%s %d" % (o, d, n) for o, row in s["origin_destination"].items()
          for d, n in row.items() if n > 0]
    out.append("origin->destination (of the vehicles that left): %s"
               % (", ".join(od) if od else "none yet"))
    return "\n".join(out)


def plot(rows, head, path):
    """counts.png; False (and a warning) where matplotlib is missing."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from matplotlib.ticker import MaxNLocator
    except ImportError:
        print("summary.py: warning: no matplotlib (python3-matplotlib), "
              "counts.png not drawn", file=sys.stderr)
        return False
    pts = [number(r["pts"], "pts") for r in rows]
    if rows and all(p is not None for p in pts):
        x, xlabel = pts, "time (s)"
    else:
        x, xlabel = [int(r["frame"]) for r in rows], "frame"
    fig, (a, b) = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    a.step(x, [int(r["in_view"]) for r in rows], where="post")
    a.set_ylabel("vehicles in view")
    a.grid(True, alpha=0.3)
    b.step(x, [int(r["total"]) for r in rows], where="post",
           label="all vehicles")
    for k in line_numbers(head):
        for d, sign in (("pos", "+"), ("neg", "-")):
            col = "line%d_%s" % (k, d)
            if col in head:
                b.step(x, [number(r[col], col, int) or 0 for r in rows],
                       where="post", label="line %d %s" % (k, sign))
    for ax in (a, b):
        ax.yaxis.set_major_locator(MaxNLocator(integer=True))
    b.set_ylabel("cumulative count")
    b.set_xlabel(xlabel)
    b.grid(True, alpha=0.3)
    b.legend(loc="upper left", fontsize="small")
    fig.tight_layout()
    part = path + ".part"
    fig.savefig(part, format="png", dpi=100)
    plt.close(fig)
    os.replace(part, path)
    return True


def main(argv):
    args, opts = [], {"--input": None, "--truth": None}
    plot_it = True
    i = 0
    while i < len(argv):
        a = argv[i]
        if a in ("-h", "--help"):
            print(__doc__.strip())
            return 0
        if a == "--no-plot":
            plot_it = False
        elif a in opts:
            if i + 1 >= len(argv):
                print("summary.py: %s needs a value" % a, file=sys.stderr)
                return 2
            opts[a] = argv[i + 1]
            i += 1
        elif a.startswith("-"):
            print("summary.py: unknown option %s" % a, file=sys.stderr)
            return 2
        else:
            args.append(a)
        i += 1
    if len(args) != 3:
        print("usage: summary.py STATS TRACKS OUTDIR [--input NAME] "
              "[--truth FILE] [--no-plot]", file=sys.stderr)
        return 2
    stats, tracks, outdir = args
    try:
        s, rows, head = summarize(stats, tracks, opts["--input"])
        if opts["--truth"]:
            n, sat = count_truth(opts["--truth"])
            s["truth"] = {"vehicles": n, "saturated": sat}
    except Bad as e:
        print("summary.py: %s" % e, file=sys.stderr)
        return 1
    path = os.path.join(outdir, "summary.json")
    with open(path + ".part", "w") as f:
        json.dump(s, f, indent=2)
        f.write("\n")
    os.replace(path + ".part", path)
    print(text(s))
    if "truth" in s:
        print("vehicles in the clip (scenegen truth): %d, %d of them "
              "saturated (which colour extraction finds)"
              % (s["truth"]["vehicles"], s["truth"]["saturated"]))
    if plot_it:
        plot(rows, head, os.path.join(outdir, "counts.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
