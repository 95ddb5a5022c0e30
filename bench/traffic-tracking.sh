#!/bin/sh
# Tracking by detection on tools/scenegen's traffic (issue 11): the main
# job's clip (scenario traffic, 640x480, 300 frames, seed 1) with the
# default (mixed) and the saturated paints, through
#   vehicleextract EXTRACTION ! templatetrack mode=auto
# with EXTRACTION min-width=16 min-height=16 and vehicleextract's default
# maximum sizes, the same with vehicle-sized ones (max-width=100
# max-height=100: the saturated roofs, pools and lawns it also extracts
# are larger), vehicleextract's defaults (size-rule=vehicle), and those
# with scenegen's ground scale at 640x480 (metres-per-pixel=0.084375),
# scored by tools/evaluate at 20 px: count
# accuracy, MOTA, IDF1, misses, false positives, identity switches, ids;
# and MOTA and count accuracy again with a vehicle counted only while its
# centre is in view (evaluate --view 640x480, tools/hover's rule: see
# bench/mot-peers.sh).  Prints a Markdown table.
#
#   bench/traffic-tracking.sh [BUILD_DIR [OUT_DIR]]
#
# BUILD_DIR  a meson build with -Dbench=enabled -Dgst=enabled (default
#            build-bench).  OUT_DIR default BUILD_DIR/traffic-tracking.
set -eu

here=$(cd "$(dirname "$0")" && pwd)
repo=$(dirname "$here")
. "$here/single-target.sh"
build=${1:-$repo/build-bench}
out=${2:-$build/traffic-tracking}

lt_bench_setup traffic-tracking "$build" "$out" tools/scenegen \
    tools/evaluate || exit 1
evaluate=$build/tools/evaluate

# column CSV-LINE NAME...: evaluate --csv's columns by name.
columns() {
    line=$1
    shift
    { "$evaluate" --csv-header; echo "$line"; } |
        awk -F, -v want="$*" '
            NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
            { n = split(want, w, " ")
              for (k = 1; k <= n; k++)
                  printf "%s%s", $c[w[k]], k < n ? " " : "\n" }'
}

echo "| paints | extraction | count accuracy | MOTA | IDF1 | misses |" \
     "false positives | identity switches | track ids (truth ids) |" \
     "MOTA, centre in view | count accuracy, centre in view |"
echo "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
for palette in mixed saturated; do
    name=traffic-$palette
    if [ ! -s "$out/$name.rgb" ]; then
        "$build/tools/scenegen" --width 640 --height 480 --frames 300 \
            --seed 1 --scenario traffic --palette "$palette" \
            --video "$out/$name.rgb" --truth "$out/$name-truth.txt" \
            >/dev/null
    fi
    n=0
    for extra in "min-width=16 min-height=16" \
        "min-width=16 min-height=16 max-width=100 max-height=100" \
        "" "metres-per-pixel=0.084375"; do
        n=$((n + 1))
        t=$out/$name-$n
        rm -f "$t.txt" "$t.csv"
        # shellcheck disable=SC2086
        gst-launch-1.0 -q filesrc location="$out/$name.rgb" \
            blocksize=$((640 * 480 * 3)) ! rawvideoparse format=rgb \
            width=640 height=480 framerate=30/1 ! vehicleextract \
            $extra ! templatetrack mode=auto \
            tracks-location="$t.txt" stats-location="$t.csv" ! fakesink
        set -- $(columns "$("$evaluate" --truth "$out/$name-truth.txt" \
                                --tracks "$t.txt" --stats "$t.csv" --csv)" \
                         count_accuracy mota idf1 misses fp switches hyp_ids \
                         gt_ids) \
            $(columns "$("$evaluate" --truth "$out/$name-truth.txt" \
                          --tracks "$t.txt" --stats "$t.csv" --view 640x480 \
                          --csv)" mota count_accuracy)
        printf '| %s | %s | %.3f | %.3f | %.3f | %s | %s | %s | %s (%s) |' \
            "$palette" "${extra:-defaults}" "$1" "$2" "$3" "$4" "$5" "$6" \
            "$7" "$8"
        printf ' %.3f | %.3f |\n' "$9" "${10}"
    done
done
