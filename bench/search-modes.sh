#!/bin/sh
# What templatetrack's two choices beyond the paper change, measured on
# tools/scenegen's clips (deterministic, seed 1): the search mode (full,
# the paper's, against predictive) and the expiry (max-coast) of targets
# taken from vehicles (5 against the default 30 frames; before issue 11, 0
# meant never, now it ends a track on its first frame without a match).
# Prints Markdown tables.
#
#   bench/search-modes.sh [BUILD_DIR [OUT_DIR]]
#
# BUILD_DIR  a meson build with -Dbench=enabled -Dgst=enabled (default
#            build-bench); it needs tools/scenegen, tools/evaluate,
#            tools/experiments and gst-plugin/.
# OUT_DIR    default BUILD_DIR/search-modes: the clips, truths, tracks and
#            statistics.  Nothing is written into the repository.
#
# 1. Figure 7's seeds (experiments, both modes): the RMS error in px of
#    the u-turn car tracked with a = 0.005 .. 0.995 on seeds 1..5, drifting
#    and constant light, and the limits (the largest camera jolt and
#    occlusion survived).  The full mode's is the experiments table of the
#    README; both come from the same program with --search.
# 2. One designated car, the u-turn (scenario uturn) at 640x480 and
#    1280x720, templatetrack mode=manual with the default template on the
#    centre of the car's first truth box: precision at 20 px, success AUC
#    (its box is the template) and the frames followed before the first
#    miss, per mode.
# 3. Traffic in auto mode, the main job's clip (scenario traffic, 640x480,
#    300 frames) with the default and the saturated paints, through
#    vehicleextract min-width=16 min-height=16 ! templatetrack: count
#    accuracy (the paper's), MOTA, IDF1, misses, false positives and
#    identity switches at 20 px, for each mode and expiry.
set -eu

here=$(cd "$(dirname "$0")" && pwd)
repo=$(dirname "$here")
. "$here/single-target.sh"
build=${1:-$repo/build-bench}
out=${2:-$build/search-modes}

lt_bench_setup search-modes "$build" "$out" tools/scenegen tools/evaluate \
    tools/experiments || exit 1
if ! gst-inspect-1.0 templatetrack >/dev/null 2>&1; then
    echo "search-modes: templatetrack not found in $build/gst-plugin" >&2
    exit 1
fi
evaluate=$build/tools/evaluate

# clip NAME WIDTH HEIGHT SCENEGEN-ARGS...: NAME.rgb and NAME-truth.txt.
clip() {
    name=$1 w=$2 h=$3
    shift 3
    if [ ! -s "$out/$name.rgb" ]; then
        "$build/tools/scenegen" --width "$w" --height "$h" --frames 300 \
            --seed 1 "$@" --video "$out/$name.rgb" \
            --truth "$out/$name-truth.txt" >/dev/null
    fi
}

# track NAME WIDTH HEIGHT TRACKS STATS ELEMENTS...: the clip through
# ELEMENTS, templatetrack's files to TRACKS and STATS.
track() {
    name=$1 w=$2 h=$3 tracks=$4 stats=$5
    shift 5
    rm -f "$tracks" "$stats"
    # shellcheck disable=SC2068
    gst-launch-1.0 -q filesrc location="$out/$name.rgb" \
        blocksize=$((w * h * 3)) ! rawvideoparse format=rgb width="$w" \
        height="$h" framerate=30/1 ! $@ tracks-location="$tracks" \
        stats-location="$stats" ! fakesink
}

echo "## Search modes and expiry (bench/search-modes.sh)"
echo
echo "### Figure 7's seeds and the limits, both search modes"
echo
for mode in full predictive; do
    "$build/tools/experiments" --out "$out/experiments-$mode" --no-plot \
        --search "$mode" > "$out/experiments-$mode.md"
done
echo "RMS centre error in px of the u-turn car (frames followed), from" \
     "\`experiments --search MODE\`:"
echo
echo "| seed | mode | alpha 0.005 | alpha 0.025 | alpha 0.155 | alpha 0.500 |" \
     "alpha 0.995 | lowest RMS on the grid |"
echo "|---|---|---:|---:|---:|---:|---:|---:|"
for mode in full predictive; do
    sed -n '/^| seed | alpha 0.005/,/^$/p' "$out/experiments-$mode.md" |
        grep '^| [0-9]' | sed "s/^| \([^|]*\) |/| \1 | $mode |/"
done | sort -t'|' -k2,2 -s
echo
for mode in full predictive; do
    grep -E '^(Camera motion|Occlusion)' "$out/experiments-$mode.md" |
        sed "s/^/- $mode: /"
done
echo

echo "### One designated car (the u-turn), default template"
echo
echo "| clip | mode | precision @20 px | success AUC | frames on target" \
     "before the first miss |"
echo "|---|---|---:|---:|---:|"
for size in 640x480 1280x720; do
    w=${size%x*} h=${size#*x}
    name=uturn-$size
    clip "$name" "$w" "$h" --scenario uturn
    # The designated car is truth id 1; its box on frame 1.
    awk -F, '$2 == 1 { print $3 "," $4 "," $5 "," $6 }' \
        "$out/$name-truth.txt" > "$out/$name-target.txt"
    target=$(lt_first_centre "$out/$name-target.txt")
    for mode in full predictive; do
        t=$out/$name-$mode.txt
        track "$name" "$w" "$h" "$t" "$out/$name-$mode.csv" \
            templatetrack mode=manual targets="$target" search-mode="$mode"
        set -- $(lt_columns "$evaluate" "$("$evaluate" --truth \
                     "$out/$name-truth.txt" --tracks "$t" --target 1 \
                     --track 1 --csv)" precision20 success_auc)
        printf '| %s | %s | %.3f | %.3f | %s |\n' "$name" "$mode" "$1" "$2" \
            "$(lt_first_miss "$out/$name-target.txt" "$t")"
    done
done
echo

echo "### Traffic in auto mode: search mode and expiry"
echo
echo "| paints | mode | expiry | count accuracy | MOTA | IDF1 | misses |" \
     "false positives | identity switches |"
echo "|---|---|---:|---:|---:|---:|---:|---:|---:|"
for palette in mixed saturated; do
    name=traffic-$palette
    clip "$name" 640 480 --scenario traffic --palette "$palette"
    for mode in full predictive; do
        for expiry in 5 30; do
            t=$out/$name-$mode-$expiry
            track "$name" 640 480 "$t.txt" "$t.csv" \
                vehicleextract min-width=16 min-height=16 ! templatetrack \
                mode=auto search-mode="$mode" expiry="$expiry"
            set -- $(lt_columns "$evaluate" "$("$evaluate" --truth \
                         "$out/$name-truth.txt" --tracks "$t.txt" --stats \
                         "$t.csv" --csv)" \
                     count_accuracy mota idf1 misses fp switches)
            printf '| %s | %s | %s | %.3f | %.3f | %.3f | %s | %s | %s |\n' \
                "$palette" "$mode" "$expiry" "$1" "$2" "$3" "$4" "$5" "$6"
        done
    done
done
