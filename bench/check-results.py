#!/usr/bin/env python3
"""README.md's headline figures against what one bench/run measured.

    bench/check-results.py [--readme README.md] [--factor F] RESULTS.md

RESULTS.md is the file bench/run writes (BUILD/bench-results.md): every
step's output followed by its line "bench/run: STEP took N s[, FAILED ...]",
which is how this script cuts it into steps.  README.md's table under
"## Measured results" is read row by row; ROWS below says, for each row
(keyed by its first cell, exactly), which figures its second cell holds
(a regular expression with one group a figure), which step's output
measures each and how (a parser: a function of the step's text), and
whether the figure is deterministic or a timing.

- A deterministic figure (an accuracy, a MOT score, bit-exactness) must
  equal the documented one at the precision the README prints it with
  (the measured value rounded to the documented number of decimals): else
  FAIL.
- A timing (milliseconds, frames a second, a speed-up or a cost ratio)
  depends on the machine: its measured / documented ratio is printed and
  flagged, not failed, when it is beyond FACTOR either way (default 2).
- A figure whose step did not run (skipped for want of data, a model or an
  element) is "not measured"; a figure whose step ran but whose output the
  parser cannot find is a FAIL (the output's format changed).
- A README row without an entry in ROWS, an entry without a README row, or
  a second cell the entry's pattern no longer matches are FAILs: update
  ROWS with the README.

Prints one Markdown table, then a summary line.  Exit status 0 if nothing
failed, 1 if something did, 2 on a usage error or an unreadable file.
Python 3 standard library only.
"""

import argparse
import decimal
import re
import sys

DETERMINISTIC = "deterministic"
TIMING = "timing"

STEP_LINE = re.compile(
    r"^bench/run: (\S+) took \d+ s(, FAILED \(exit status \d+\))?\s*$")


# ---- the results, cut into steps and tables ----

def read_steps(text):
    """{step: (its text, True if it succeeded)}: the lines between one
    step's "took" line and the one before."""
    steps = {}
    chunk = []
    for line in text.splitlines():
        m = STEP_LINE.match(line)
        if m:
            steps[m.group(1)] = ("\n".join(chunk), m.group(2) is None)
            chunk = []
        else:
            chunk.append(line)
    return steps


def cells(line):
    """The cells of one Markdown table line, bold marks removed."""
    line = line.strip()
    if line.startswith("|"):
        line = line[1:]
    if line.endswith("|"):
        line = line[:-1]
    return [c.strip().replace("**", "") for c in line.split("|")]


def tables(text):
    """Every Markdown table of TEXT as (header cells, [row cells]), with
    the line just before the table (its context, e.g. an input's name)."""
    out = []
    lines = text.splitlines()
    i = 0
    context = ""
    while i < len(lines):
        if (lines[i].startswith("|") and i + 1 < len(lines)
                and re.match(r"^\|[-:| ]+\|\s*$", lines[i + 1])):
            header = cells(lines[i])
            rows = []
            i += 2
            while i < len(lines) and lines[i].startswith("|"):
                rows.append(cells(lines[i]))
                i += 1
            out.append((header, rows, context))
            continue
        if lines[i].strip():
            context = lines[i]
        i += 1
    return out


def table_with(text, *columns):
    """The first table whose header has every one of COLUMNS."""
    for header, rows, _ in tables(text):
        if all(c in header for c in columns):
            return header, rows
    return None, None


def cell(header, row, column, nth=0):
    """ROW's cell under the NTH (from 0) header cell named COLUMN."""
    idx = [i for i, h in enumerate(header) if h == column]
    if len(idx) <= nth or idx[nth] >= len(row):
        return None
    return row[idx[nth]]


def number(s):
    """The first number in S ("13.4x", "163 / 164", "0.930"), or None."""
    if s is None:
        return None
    m = re.search(r"-?\d+(?:\.\d+)?", s)
    return m.group(0) if m else None


def find_row(text, columns, match, want, nth=0):
    """The cell under WANT of the row of the first table with COLUMNS whose
    cells under each key of MATCH equal (or, for a callable, satisfy) its
    value; None if there is none."""
    header, rows = table_with(text, *(list(columns) + list(match) + [want]))
    if header is None:
        return None
    for row in rows:
        ok = True
        for col, val in match.items():
            got = cell(header, row, col)
            if got is None or not (val(got) if callable(val) else got == val):
                ok = False
                break
        if ok:
            return number(cell(header, row, want, nth))
    return None


# ---- the parsers: each takes a step's text and gives a number (string) ----

def sad_speedup(frame):
    return lambda t: find_row(t, ["N_search"], {"frame": frame,
                                                "kernel set": "avx2"},
                              "matchTemplate / search")


def sad_bit_exact(text, ok):
    """bench-sad exits 1 with "bench-sad: SET WxH found ..." when a kernel
    set's match differs from the C reference's."""
    if not ok or re.search(r"^bench-sad: .* found", text, re.M):
        return "not bit-exact"
    if find_row(text, ["N_search"], {"kernel set": "c"}, "search us") is None:
        return None
    return "bit-exact"


def pipeline_one_target(column):
    return lambda t: find_row(t, ["on vehicles"], {"resolution": "640x480",
                                                   "targets": "1"}, column)


def detector_f1(nth):
    return lambda t: find_row(t, ["detect found"], {"": "overall"}, "F1", nth)


def detector_fps(t):
    return find_row(t, ["frames/s"], {"frame": "960x540",
                                      "detector": "vehicledetect interval=4"},
                    "frames/s")


def mot(sequence, column, peer=False):
    tracker = ((lambda s: s.startswith("ByteTrack")) if peer else
               (lambda s: s.startswith("templatetrack")))
    return lambda t: find_row(t, ["HOTA"], {"sequence": sequence,
                                            "tracker": tracker}, column)


def traffic(extraction, column):
    return lambda t: find_row(t, ["paints"], {"paints": "saturated",
                                              "extraction": extraction},
                              column)


KCF_LINE = re.compile(r"^KCF / (.*) cost: (-?[\d.]+)x in the element", re.M)
INPUT_LINE = re.compile(r"^(.+?): first truth box", re.M)


def kcf_ratios(text):
    """[(input, templatetrack setting, KCF's cost / its in the element)]
    from bench/peers.sh's lines, each input named by the line above its
    table."""
    marks = sorted([(m.start(), "input", m.group(1))
                    for m in INPUT_LINE.finditer(text)] +
                   [(m.start(), "kcf", m.group(1), m.group(2))
                    for m in KCF_LINE.finditer(text)])
    out = []
    current = ""
    for mark in marks:
        if mark[1] == "input":
            current = mark[2]
        else:
            out.append((current, mark[2], float(mark[3])))
    return out


def kcf(which, extreme):
    """The least or greatest KCF ratio over the inputs and settings that
    WHICH selects: "default" (the default templatetrack on the synthetic
    inputs), "truck4" (every setting on uav123-truck4), "all"."""
    def select(text):
        r = kcf_ratios(text)
        if which == "default":
            r = [x for x in r if "uav123" not in x[0]
                 and x[1].startswith("templatetrack (default template, "
                                     "search-mode predictive")]
        elif which == "truck4":
            r = [x for x in r if "uav123" in x[0]]
        if not r:
            return None
        return "%.1f" % extreme(x[2] for x in r)
    return select


# ---- what README's rows hold and where each figure is measured ----

class Figure:
    def __init__(self, name, kind, step, parse, with_status=False):
        self.name, self.kind, self.step = name, kind, step
        self.parse, self.with_status = parse, with_status


class Row:
    """README row FIRST (its first cell), its second cell matched by
    PATTERN, whose groups are FIGURES in order; or, with NOT_MEASURED, a
    row bench/run does not measure (said so in the table, not a fail)."""
    def __init__(self, first, pattern=None, figures=(), not_measured=None):
        self.first, self.pattern = first, pattern
        self.figures, self.not_measured = list(figures), not_measured


D, T = DETERMINISTIC, TIMING
N = r"(-?\d+(?:\.\d+)?)"

ROWS = [
    Row("SAD search, one target, against `cv::matchTemplate` (AVX2)",
        N + r"x at 640x480, " + N + r"x at 1280x720, (bit-exact) with",
        [Figure("speed-up at 640x480", T, "bench-sad",
                sad_speedup("640x480")),
         Figure("speed-up at 1280x720", T, "bench-sad",
                sad_speedup("1280x720")),
         Figure("every kernel set's match", D, "bench-sad", sad_bit_exact,
                with_status=True)]),
    Row("whole pipeline, 640x480, one target, one core",
        N + r" ms a frame: " + N + r" streams",
        [Figure("ms a frame above the baseline", T, "bench-pipeline",
                pipeline_one_target("ms/frame above baseline")),
         Figure("640x480 30 fps streams a core (by fps)", T,
                "bench-pipeline",
                pipeline_one_target(
                    "640x480 30 fps streams/core (by fps / by CPU)"))]),
    Row("learned detector against the paper's colour method, held-out "
        "images",
        r"F1 " + N + r" against " + N,
        [Figure("vehicledetect F1", D, "detect-eval", detector_f1(0)),
         Figure("vehicleextract F1", D, "detect-eval", detector_f1(1))]),
    Row("`vehicledetect interval=4 ! templatetrack`, 960x540, one core",
        N + r" frames a second",
        [Figure("frames a second", T, "detect-eval", detector_fps)]),
    Row("tracking by detection on real hover sequences (MOTA / IDF1; "
        "ByteTrack IDF1 on the same detections)",
        r",\s*".join([N + r" / " + N + r" \(" + N + r"\)"] * 3),
        [Figure("%s %s" % (seq, what), D, "mot-peers-vehicledetect",
                mot("hover-" + seq, col, peer))
         for seq in ("DJI_0005-0018", "DJI_0013-0036", "MOS81")
         for what, col, peer in (("MOTA", "MOTA", False),
                                 ("IDF1", "IDF1", False),
                                 ("ByteTrack IDF1", "IDF1", True))]),
    Row("scenegen traffic with vehicledetect, default (mixed) paints; "
        "saturated paints (MOTA / count accuracy)",
        N + r" / " + N + r"; " + N + r" / " + N,
        [Figure("%s %s" % (palette, what), D, "mot-peers-vehicledetect",
                mot("traffic-" + palette, col, False))
         for palette in ("mixed", "saturated")
         for what, col in (("MOTA", "MOTA"),
                           ("count accuracy", "count accuracy"))]),
    Row("the same, a vehicle counted while its centre is in view, "
        "tools/hover's rule (`evaluate --view`; MOTA / count accuracy, "
        "ByteTrack's MOTA on the same detections in brackets; aims 0.9 / "
        "0.95)",
        N + r" / " + N + r" \(" + N + r"\); " + N + r" / " + N + r" \(" +
        N + r"\)",
        [Figure("%s centre in view %s" % (palette, what), D,
                "mot-peers-vehicledetect",
                mot("traffic-%s, centre in view" % palette, col, peer))
         for palette in ("mixed", "saturated")
         for what, col, peer in (("MOTA", "MOTA", False),
                                 ("count accuracy", "count accuracy", False),
                                 ("ByteTrack MOTA", "MOTA", True))]),
    Row("scenegen traffic, saturated paints (MOTA / count accuracy; aims "
        "0.9 / 0.95): vehicleextract min-width=16 min-height=16; "
        "metres-per-pixel=0.084375",
        N + r" / " + N + r"; " + N + r" / " + N,
        [Figure("min-width=16 min-height=16 MOTA", D, "traffic-tracking",
                traffic("min-width=16 min-height=16", "MOTA")),
         Figure("min-width=16 min-height=16 count accuracy", D,
                "traffic-tracking",
                traffic("min-width=16 min-height=16", "count accuracy")),
         Figure("metres-per-pixel=0.084375 MOTA", D, "traffic-tracking",
                traffic("metres-per-pixel=0.084375", "MOTA")),
         Figure("metres-per-pixel=0.084375 count accuracy", D,
                "traffic-tracking",
                traffic("metres-per-pixel=0.084375", "count accuracy"))]),
    Row("vehicleextract's default sizes on cars W/27 long (MOTA: default / "
        "16-pixel minimum / paper's rule)",
        not_measured="scenegen --vehicle-scale 0.45 is not a bench/run "
                     "step (docs/results.md, issue 12 section)"),
    Row("cvtracker KCF's cost / templatetrack's, one target",
        N + r"-" + N + r"x by input and setting.*?synthetic inputs: " + N +
        r"-" + N + r"x in the element.*?uav123-truck4: " + N + r"-" + N +
        r"x",
        [Figure("least, every input and setting", T, "peers",
                kcf("all", min)),
         Figure("greatest, every input and setting", T, "peers",
                kcf("all", max)),
         Figure("least, default, synthetic inputs", T, "peers",
                kcf("default", min)),
         Figure("greatest, default, synthetic inputs", T, "peers",
                kcf("default", max)),
         Figure("least, uav123-truck4", T, "peers", kcf("truck4", min)),
         Figure("greatest, uav123-truck4", T, "peers", kcf("truck4", max))]),
]


# ---- README's headline table ----

def readme_rows(text):
    """{first cell: second cell} of the table under "## Measured results"."""
    m = re.search(r"^## Measured results\s*$(.*?)(?=^## |\Z)", text,
                  re.M | re.S)
    if not m:
        return None
    for header, rows, _ in tables(m.group(1)):
        return {r[0]: r[1] for r in rows if len(r) >= 2}
    return None


# ---- the comparison ----

def decimals(s):
    return len(s.split(".")[1]) if "." in s else 0


def same_at_precision(documented, measured):
    """MEASURED rounded to DOCUMENTED's decimals equals it."""
    try:
        q = decimal.Decimal(1).scaleb(-decimals(documented))
        m = decimal.Decimal(measured).quantize(q, decimal.ROUND_HALF_UP)
        return m == decimal.Decimal(documented), str(m)
    except decimal.InvalidOperation:
        return documented == measured, measured


def check(readme, results, factor):
    """[(row, figure, kind, documented, measured, ratio, verdict)] and
    whether anything failed."""
    doc = readme_rows(readme)
    steps = read_steps(results)
    out = []
    failed = False
    if doc is None:
        return [("README.md", "-", "-", "-", "-", "-",
                 "FAIL: no table under \"## Measured results\"")], True
    known = {r.first for r in ROWS}
    for first in doc:
        if first not in known:
            out.append((first, "-", "-", doc[first][:40], "-", "-",
                        "FAIL: no entry in bench/check-results.py's ROWS"))
            failed = True
    for row in ROWS:
        if row.first not in doc:
            out.append((row.first, "-", "-", "-", "-", "-",
                        "FAIL: not in README's table (ROWS is stale)"))
            failed = True
            continue
        if row.not_measured:
            out.append((row.first, "-", "-", doc[row.first], "-", "-",
                        "not measured: " + row.not_measured))
            continue
        m = re.search(row.pattern, doc[row.first])
        if not m:
            out.append((row.first, "-", "-", doc[row.first], "-", "-",
                        "FAIL: the cell does not match ROWS' pattern"))
            failed = True
            continue
        for fig, documented in zip(row.figures, m.groups()):
            line = [row.first, fig.name, fig.kind, documented]
            if fig.step not in steps:
                out.append(tuple(line + ["-", "-", "not measured: no step "
                                         + fig.step + " in the results"]))
                continue
            text, ok = steps[fig.step]
            measured = (fig.parse(text, ok) if fig.with_status
                        else fig.parse(text))
            if measured is None:
                out.append(tuple(line + ["-", "-", "FAIL: not found in "
                                         "step " + fig.step + "'s output"]))
                failed = True
                continue
            if fig.kind == DETERMINISTIC:
                same, shown = same_at_precision(documented, measured)
                verdict = "ok" if same else "FAIL: documented %s, " \
                    "measured %s" % (documented, shown)
                failed |= not same
                out.append(tuple(line + [measured, "-", verdict]))
                continue
            d, v = float(documented), float(measured)
            if d == 0 or v == 0 or (d < 0) != (v < 0):
                ratio, verdict = "-", "flagged: cannot take a ratio"
            else:
                r = v / d
                ratio = "%.2f" % r
                verdict = ("ok (within %gx)" % factor
                           if 1 / factor <= r <= factor else
                           "flagged: beyond %gx" % factor)
            out.append(tuple(line + [measured, ratio, verdict]))
    return out, failed


def main(argv):
    ap = argparse.ArgumentParser(
        description="README.md's headline figures against bench/run's "
                    "results.")
    ap.add_argument("results", help="BUILD/bench-results.md")
    ap.add_argument("--readme", default=None,
                    help="README.md (default: the one beside bench/)")
    ap.add_argument("--factor", type=float, default=2.0,
                    help="timings flagged beyond this factor (default 2)")
    args = ap.parse_args(argv)
    if args.factor <= 1:
        ap.error("--factor must be above 1")
    readme = args.readme
    if readme is None:
        import os
        readme = os.path.join(os.path.dirname(os.path.abspath(__file__)),
                              os.pardir, "README.md")
    try:
        with open(readme, encoding="utf-8") as f:
            readme_text = f.read()
        with open(args.results, encoding="utf-8") as f:
            results_text = f.read()
    except OSError as e:
        print("check-results: %s" % e, file=sys.stderr)
        return 2
    out, failed = check(readme_text, results_text, args.factor)
    print("## README's headline figures against this run "
          "(bench/check-results.py)")
    print()
    print("| README row | figure | kind | documented | measured | "
          "measured / documented | verdict |")
    print("|---|---|---|---:|---:|---:|---|")
    previous = None
    for line in out:
        # A row's first cell once, on its first figure.
        shown = ("" if line[0] == previous else line[0],) + tuple(line[1:])
        previous = line[0]
        print("| " + " | ".join(str(c).replace("|", "\\|")
                                 for c in shown) + " |")
    n_fail = sum(1 for line in out if line[-1].startswith("FAIL"))
    n_flag = sum(1 for line in out if line[-1].startswith("flagged"))
    n_skip = sum(1 for line in out if line[-1].startswith("not measured"))
    print()
    bad = [line for line in out if line[-1].startswith(("FAIL", "flagged"))]
    for line in bad:
        print("check-results: %s, %s: documented %s, measured %s: %s"
              % (line[0], line[1], line[3], line[4], line[-1]))
    if bad:
        print()
    print("check-results: %d figures, %d failed, %d flagged (timings beyond "
          "%gx), %d not measured" % (len(out), n_fail, n_flag, args.factor,
                                     n_skip))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
