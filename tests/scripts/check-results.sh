#!/bin/sh
# bench/check-results.py, bench/run's last step, on a README headline table
# and a bench-results.md written here in the formats bench/run's steps
# print: figures that agree (exit 0, every row "ok"), a deterministic figure
# changed (exit 1, the row, the figure, documented and measured named), a
# timing three times slower (flagged with its ratio, exit 0), a step that
# did not run (its figures "not measured", exit 0), a step whose table is
# not there (exit 1), a README row the checker does not know (exit 1).
# Environment: LT_SCRIPTS_TEST_DIR (a directory for the files),
# LT_PYTHON (python3), LT_CHECK_RESULTS (bench/check-results.py).
# Exit status: 0 pass, 1 fail.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
py=${LT_PYTHON:-python3}
checker=${LT_CHECK_RESULTS:-$here/../../bench/check-results.py}

fail() {
  echo "FAIL: $*"
  [ ! -f "$d/out" ] || sed 's/^/  | /' "$d/out"
  exit 1
}

d=${LT_SCRIPTS_TEST_DIR:-${TMPDIR:-/tmp}}/check-results
rm -rf "$d"
mkdir -p "$d"

# The headline table, its rows' first cells as README.md has them.
cat >"$d/README.md" <<'EOF'
# libtrack

## Measured results

| what | figure | command |
|---|---|---|
| SAD search, one target, against `cv::matchTemplate` (AVX2) | 13.4x at 640x480, 4.3x at 1280x720, bit-exact with the C reference | `build-bench/bench/bench-sad` |
| whole pipeline, 640x480, one target, one core | 0.17 ms a frame: 195 streams of 30 fps per core (paper's budget 33 ms) | `build-bench/bench/bench-pipeline` |
| learned detector against the paper's colour method, held-out images | F1 0.917 against 0.328 | `detect-eval` |
| `vehicledetect interval=4 ! templatetrack`, 960x540, one core | 83 frames a second | `detect-eval` |
| tracking by detection on real hover sequences (MOTA / IDF1; ByteTrack IDF1 on the same detections) | 0.93 / 0.94 (0.94), 0.93 / 0.95 (0.97), 0.85 / 0.87 (0.84) | `mot-peers.sh` |
| scenegen traffic with vehicledetect, default (mixed) paints; saturated paints (MOTA / count accuracy) | 0.797 / 0.889; 0.863 / 0.912 | `mot-peers.sh` |
| the same, a vehicle counted while its centre is in view, tools/hover's rule (`evaluate --view`; MOTA / count accuracy, ByteTrack's MOTA on the same detections in brackets; aims 0.9 / 0.95) | 0.846 / 0.920 (0.785); 0.931 / 0.928 (0.813) | `mot-peers.sh` |
| scenegen traffic, saturated paints (MOTA / count accuracy; aims 0.9 / 0.95): vehicleextract min-width=16 min-height=16; metres-per-pixel=0.084375 | 0.876 / 0.951; 0.898 / 0.946 | `traffic-tracking.sh` |
| vehicleextract's default sizes on cars W/27 long (MOTA: default / 16-pixel minimum / paper's rule) | 0.715 / -0.037 / 0 | docs/results.md |
| cvtracker KCF's cost / templatetrack's, one target | 3.4-372x by input and setting, on a quiet machine; the default on the synthetic inputs: 100-241x in the element, 84-87x above the baseline; uav123-truck4: 6-12x | `bench/peers.sh` |

## Layout
EOF

# results PIPELINE_MS MOTA_16: a bench-results.md whose figures agree with
# the table above (the pipeline's ms a frame and the saturated 16-pixel
# MOTA as given; 0.166 and 0.876 agree).
results() {
  cat <<EOF
# libtrack benchmarks (bench/run), 2026-12-17 23:04 UTC

Machine: 2 cores; load before: 1.00 1.00 1.00

## SAD search, one target per frame

| frame | N_t | N_search | candidates | kernel set | search us | map only us | bytes/TSC cycle | bytes/core cycle | psadbw peak | kernel insn peak | matchTemplate / search |
|---|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|
| 640x480 | 16 | 64 | 4225 | c | 132.2 | 131.1 | 3.3 | 2.5 | - | - | 0.9x |
| 640x480 | 16 | 64 | 4225 | avx2 | 8.6 | 7.8 | 33.8 | 25.8 | 32 | 64 | 13.5x |
| 1280x720 | 32 | 128 | 16641 | c | 1184.2 | 1181.3 | 5.9 | 4.5 | - | - | 0.4x |
| 1280x720 | 32 | 128 | 16641 | avx2 | 109.1 | 104.5 | 38.9 | 29.6 | 32 | 64 | 4.1x |

### Rectangular templates (vehicle shapes), 1280x720, search window 128x128

| template | candidates | kernel set | search us | map only us | bytes/TSC cycle | matchTemplate / search |
|---|---:|---|---:|---:|---:|---:|
| 24x12 | 16641 | avx2 | 56.9 | 52.2 | 34.4 | 80.0x |

bench/run: bench-sad took 24 s

| resolution | targets | on vehicles | tracked (min) | fps | ms/frame | ms/frame above baseline | CPU ms/frame | CPU ms/frame above baseline | VmHWM (MiB) | VmHWM above baseline (MiB) | 640x480 30 fps streams/core (by fps / by CPU) |
|---|---|---|---|---|---|---|---|---|---|---|---|
| 640x480 | baseline | - | - | 70937 | 0.0141 | - | 0.0141 | - | 30.8 | - | - |
| 640x480 | 1 | 1 | 1 | 5868.0 | 0.180 | $1 | 0.180 | 0.166 | 45.2 | 14.3 | 195 / 195 |
| 640x480 | 10 | 10 | 9 | 3625.0 | 0.276 | 0.262 | 0.275 | 0.261 | 45.4 | 14.6 | 120 / 121 |

bench/run: bench-pipeline took 28 s

| image | source | size | labels | detect found | recall | precision | F1 | count acc. | extract found | recall | precision | F1 | count acc. |
|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|
| MOS76.png | kit-mos | 684x547 | 25 | 23 | 0.920 | 1.000 | 0.111 | 0.920 | 33 | 0.160 | 0.121 | 0.222 | 0.680 |

| | source | images | labels | detect found | recall | precision | F1 | count acc. | extract found | recall | precision | F1 | count acc. |
|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|
| source | kit-mos | 4 | 102 | 90 | 0.863 | 0.978 | 0.555 | 0.883 | 108 | 0.196 | 0.185 | 0.190 | 0.859 |
| **overall** | all | 23 | 481 | 452 | 0.890 | 0.947 | **0.917** | 0.897 | 844 | 0.451 | 0.257 | **0.328** | -0.393 |

| frame | detector | frames/s | ms/frame |
|---|---|---:|---:|
| 960x540 | vehicledetect interval=0 | 19.3 | 51.81 |
| 960x540 | vehicledetect interval=4 | 82.9 | 12.06 |
| 1920x1080 | vehicledetect scale=0.5 interval=4 | 20.0 | 50.00 |

bench/run: detect-eval took 300 s

| paints | extraction | count accuracy | MOTA | IDF1 | misses | false positives | identity switches | track ids (truth ids) |
|---|---|---:|---:|---:|---:|---:|---:|---:|
| mixed | min-width=16 min-height=16 | 0.100 | 0.200 | 0.300 | 1 | 2 | 3 | 4 (19) |
| saturated | min-width=16 min-height=16 | 0.951 | $2 | 0.871 | 389 | 341 | 5 | 27 (19) |
| saturated | metres-per-pixel=0.084375 | 0.9462 | 0.898 | 0.871 | 389 | 341 | 5 | 27 (19) |

bench/run: traffic-tracking took 60 s

| sequence | tracker | MOTA | IDF1 | HOTA | DetA | AssA | identity switches | count accuracy | misses | false positives | truth ids | track ids |
|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|
| hover-DJI_0005-0018 | templatetrack mode=auto | 0.100 | 0.100 | 0.100 | 0.100 | 0.100 | 3 | 0.941 | 136 | 82 | 16 | 20 |

bench/run: mot-peers took 60 s

| sequence | tracker | MOTA | IDF1 | HOTA | DetA | AssA | identity switches | count accuracy | misses | false positives | truth ids | track ids |
|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|
| traffic-saturated | templatetrack mode=auto | 0.863 | 0.867 | 0.672 | 0.663 | 0.687 | 5 | 0.912 | 337 | 154 | 19 | 27 |
| traffic-mixed | templatetrack mode=auto | 0.797 | 0.834 | 0.616 | 0.597 | 0.648 | 5 | 0.889 | 510 | 219 | 19 | 27 |
| traffic-mixed, centre in view | templatetrack mode=auto | 0.846 | 0.897 | 0.679 | 0.660 | 0.711 | 3 | 0.920 | 261 | 169 | 19 | 25 |
| traffic-mixed, centre in view | ByteTrack (supervision 0.26.1) | 0.785 | 0.787 | 0.625 | 0.630 | 0.624 | 22 | 0.881 | 235 | 472 | 19 | 74 |
| traffic-saturated, centre in view | templatetrack mode=auto | 0.931 | 0.938 | 0.737 | 0.719 | 0.760 | 2 | 0.928 | 115 | 117 | 19 | 24 |
| traffic-saturated, centre in view | ByteTrack (supervision 0.26.1) | 0.813 | 0.689 | 0.613 | 0.670 | 0.563 | 21 | 0.869 | 146 | 467 | 19 | 83 |
| hover-DJI_0005-0018 | templatetrack mode=auto | 0.930 | 0.938 | 0.748 | 0.743 | 0.755 | 3 | 0.941 | 136 | 82 | 16 | 20 |
| hover-DJI_0005-0018 | ByteTrack (supervision 0.26.1) | 0.929 | 0.936 | 0.750 | 0.745 | 0.756 | 3 | 0.932 | 198 | 24 | 16 | 21 |
| hover-DJI_0013-0036 | templatetrack mode=auto | 0.931 | 0.951 | 0.721 | 0.667 | 0.788 | 1 | 0.931 | 37 | 135 | 10 | 12 |
| hover-DJI_0013-0036 | ByteTrack (supervision 0.26.1) | 0.976 | 0.972 | 0.733 | 0.692 | 0.786 | 1 | 0.979 | 56 | 3 | 10 | 13 |
| hover-MOS81 | templatetrack mode=auto | 0.845 | 0.867 | 0.645 | 0.631 | 0.668 | 6 | 0.877 | 408 | 34 | 16 | 20 |
| hover-MOS81 | ByteTrack (supervision 0.26.1) | 0.797 | 0.843 | 0.627 | 0.600 | 0.661 | 5 | 0.810 | 581 | 1 | 16 | 19 |

bench/run: mot-peers-vehicledetect took 200 s

uturn 640x480 (frames 1..300 of 300): first truth box 496.03,200.85,54.48,22.52, so templatetrack targets=523,212

KCF / templatetrack (default template, search-mode predictive) cost: 100.0x in the element, 84.4x above the baseline (aim: >= 100x); precision @20 px: KCF 0.350, templatetrack 1.000: the aim is NOT met (cost)

KCF / templatetrack (template 35) cost: 3.4x in the element, 42.1x above the baseline (aim: >= 100x)

single 1280x720 (frames 92..206 of 300): first truth box 1,1,1,1, so templatetrack targets=1,1

KCF / templatetrack (default template, search-mode predictive) cost: 241.2x in the element, 87.1x above the baseline (aim: >= 100x)

KCF / templatetrack (default template, search-mode=full) cost: 372.0x in the element, 87.1x above the baseline (aim: >= 100x)

uav123-truck4 1280x720: first truth box 1,1,1,1, so templatetrack targets=1,1

KCF / templatetrack (default template, search-mode predictive) cost: 12.0x in the element, 8.0x above the baseline (aim: >= 100x)

KCF / templatetrack (template 9) cost: 6.0x in the element, 5.0x above the baseline (aim: >= 100x)

bench/run: peers took 600 s

EOF
}

# run NAME: the checker on $d/NAME.md with $d/README.md, its output in
# $d/out and its exit status in $st.
run() {
  st=0
  "$py" "$checker" --readme "$d/README.md" "$d/$1.md" >"$d/out" 2>&1 || st=$?
}

# row_verdict FIGURE: the verdict column of the table line of FIGURE.
verdict() {
  awk -F' [|] ' -v f="$1" '$2 == f { print $NF }' "$d/out" | sed 's/ |$//'
}

# Every figure agrees: exit 0; each figure's line says ok, the issue 12 row
# "not measured", and the summary counts them.
results 0.166 0.876 >"$d/agree.md"
run agree
[ "$st" -eq 0 ] || fail "figures that agree: exit $st, not 0"
n_ok=$(grep -c '| ok' "$d/out" || true)
[ "$n_ok" -eq 37 ] || fail "figures that agree: $n_ok lines ok, not 37"
grep -q '^|  | every kernel set.s match | deterministic | bit-exact | bit-exact | - | ok |$' \
  "$d/out" || fail "bit-exactness not ok"
grep -q '| 13.4 | 13.5 | 1.01 | ok (within 2x) |$' "$d/out" ||
  fail "the SAD speed-up's ratio not printed"
[ "$(verdict 'metres-per-pixel=0.084375 count accuracy')" = ok ] ||
  fail "0.9462 rounded to 0.946 should agree"
[ "$(verdict 'greatest, every input and setting')" = "ok (within 2x)" ] ||
  fail "KCF's greatest ratio: $(verdict 'greatest, every input and setting')"
grep -q '| 0.715 / -0.037 / 0 | - | - | not measured: ' "$d/out" ||
  fail "the issue 12 row not said to be unmeasured"
grep -q '^check-results: 38 figures, 0 failed, 0 flagged (timings beyond 2x), 1 not measured$' \
  "$d/out" || fail "summary of figures that agree"
echo "figures that agree: exit 0, 37 ok, one row not measured"

# A deterministic figure changed (the saturated 16-pixel MOTA 0.876 ->
# 0.871): exit 1, that figure FAILs with both values, the row is named.
results 0.166 0.871 >"$d/changed.md"
run changed
[ "$st" -eq 1 ] || fail "a changed MOTA: exit $st, not 1"
[ "$(verdict 'min-width=16 min-height=16 MOTA')" = \
  "FAIL: documented 0.876, measured 0.871" ] ||
  fail "a changed MOTA: $(verdict 'min-width=16 min-height=16 MOTA')"
grep -q '^check-results: scenegen traffic, saturated paints (MOTA / count accuracy; aims 0.9 / 0.95): vehicleextract min-width=16 min-height=16; metres-per-pixel=0.084375, min-width=16 min-height=16 MOTA: documented 0.876, measured 0.871: FAIL' \
  "$d/out" || fail "a changed MOTA: the row not named"
grep -q '^check-results: 38 figures, 1 failed, 0 flagged' "$d/out" ||
  fail "a changed MOTA: summary"
echo "a changed deterministic figure: exit 1, row and both values named"

# A timing three times slower (0.51 ms a frame against 0.17): flagged with
# its ratio 3.00, exit 0.
results 0.510 0.876 >"$d/slow.md"
run slow
[ "$st" -eq 0 ] || fail "a slow timing: exit $st, not 0"
grep -q '| ms a frame above the baseline | timing | 0.17 | 0.510 | 3.00 | flagged: beyond 2x |$' \
  "$d/out" || fail "a slow timing not flagged with its ratio"
grep -q '^check-results: whole pipeline, 640x480, one target, one core, ms a frame above the baseline: documented 0.17, measured 0.510: flagged' \
  "$d/out" || fail "a slow timing: not listed below the table"
grep -q '^check-results: 38 figures, 0 failed, 1 flagged' "$d/out" ||
  fail "a slow timing: summary"
echo "a slow timing: flagged (ratio 3.00), exit 0"

# A bench-sad whose kernel sets disagree: bench-sad's message and its
# failure make bit-exactness FAIL.
results 0.166 0.876 | sed 's/^bench\/run: bench-sad took 24 s$/bench-sad: avx2 16x16 found (5,-3) sad 7, not (5,-3) sad 6\nbench\/run: bench-sad took 24 s, FAILED (exit status 1)/' \
  >"$d/inexact.md"
run inexact
[ "$st" -eq 1 ] || fail "kernel sets that disagree: exit $st, not 1"
[ "$(verdict "every kernel set's match")" = \
  "FAIL: documented bit-exact, measured not bit-exact" ] ||
  fail "kernel sets that disagree: $(verdict "every kernel set's match")"
echo "kernel sets that disagree: bit-exactness fails"

# A step that did not run (no detect-eval: OpenCV without dnn): its three
# figures not measured, exit 0.
results 0.166 0.876 | sed '/^bench\/run: detect-eval took/d' >"$d/skipped.md"
run skipped
[ "$st" -eq 0 ] || fail "a skipped step: exit $st, not 0"
[ "$(grep -c 'not measured: no step detect-eval in the results' "$d/out")" \
  -eq 3 ] || fail "a skipped step: its figures not all 'not measured'"
echo "a step that did not run: its 3 figures not measured, exit 0"

# A step that ran but whose table changed its header: FAIL, not silence.
results 0.166 0.876 | sed 's/| paints | extraction |/| paint | extraction |/' \
  >"$d/format.md"
run format
[ "$st" -eq 1 ] || fail "a changed output format: exit $st, not 1"
[ "$(verdict 'metres-per-pixel=0.084375 MOTA')" = \
  "FAIL: not found in step traffic-tracking's output" ] ||
  fail "a changed output format: $(verdict 'metres-per-pixel=0.084375 MOTA')"
echo "a step's output in another format: FAIL"

# A README row the checker has no entry for, and a cell that no longer
# matches its row's pattern: both FAIL.
sed 's/^| whole pipeline, 640x480, one target, one core | 0.17 ms a frame/| whole pipeline, 640x480 | 0.17 ms a frame/; s/F1 0.917 against 0.328/F1 0.917, 0.328/' \
  "$d/README.md" >"$d/README-new.md"
mv "$d/README-new.md" "$d/README.md"
run agree
[ "$st" -eq 1 ] || fail "an unknown README row: exit $st, not 1"
grep -q "^| whole pipeline, 640x480 | - | - | 0.17 ms a frame.* | - | - | FAIL: no entry in bench/check-results.py's ROWS |$" \
  "$d/out" || fail "an unknown README row not reported"
grep -q "^| whole pipeline, 640x480, one target, one core | - | - | - | - | - | FAIL: not in README's table" \
  "$d/out" || fail "a row README lost not reported"
grep -q "^| learned detector .* | - | - | F1 0.917, 0.328 | - | - | FAIL: the cell does not match ROWS' pattern |$" \
  "$d/out" || fail "a cell that no longer matches not reported"
echo "README rows the checker does not know, or whose cell changed: FAIL"
