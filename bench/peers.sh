#!/bin/sh
# Side by side (issue 4): one designated target tracked by libtrack's
# templatetrack and by GStreamer's own OpenCV elements, cvtracker (KCF,
# MOSSE, CSRT, MedianFlow) and templatematch, on the same input in the same
# run: each tracker's milliseconds per frame above a decode-only baseline,
# its ratio to templatetrack's, and its precision at 20 px and success AUC
# from tools/evaluate.  Prints Markdown tables.
#
#   bench/peers.sh [BUILD_DIR [OUT_DIR]]
#
# BUILD_DIR  a meson build with -Dbench=enabled -Dgst=enabled (bench/run's:
#            default build-bench next to bench/); it needs bench/bench-peers,
#            tools/scenegen, tools/evaluate and gst-plugin/.
# OUT_DIR    default BUILD_DIR/peers: the clips, truths, templates, every
#            tracker's tracks (NAME.txt) and timings (timing.csv) per input.
#            Nothing is written into the repository or the data.
#
# Environment: PEERS_REPS rounds (default 5), PEERS_FRAMES synthetic clip
# length (default 300), PEERS_CPU the core to pin to (default the last),
# LT_DATA the shared data (default ../shared/data; absent: uav123-truck4 is
# skipped with a message).
#
# Inputs: tools/scenegen's scenarios with one designated car (seed 1,
# default settings), each at 640x480 and 1280x720, cut to the frames in
# which the car is wholly in view (so that it can be designated on the
# first): "uturn", the red car of the paper's figure 7 turning in the
# intersection, in view throughout; "single", a red car driving straight
# across an empty stretch of road (frames 92..206 of 300); as raw RGB
# (rawvideoparse: the baseline's "decoding" is nearly free).  And UAV123's
# truck4, 421 JPEG frames at 1280x720 (multifilesrc ! jpegdec).
#
# Designation, all from the first truth box (x, y, w, h):
#   templatetrack      mode=manual targets="x + w / 2, y + h / 2" (rounded
#                      down), default template-size (16 at 640 wide, 32 at
#                      1280); again with template-size = round(sqrt(w h)),
#                      the square of the truth box's area (the box the peers
#                      are given); and the default template with
#                      search-mode=full (the paper's; the default is
#                      predictive since issue 11)
#   cvtracker          algorithm=... object-initial-x/y/width/height = the
#                      box rounded to whole pixels, draw-rect=false
#   templatematch      template= that box cut from frame 1 (videocrop !
#                      pngenc), default method (3, normalised
#                      cross-correlation), display=false
# Each pipeline is SOURCE ! videoconvert ! FORMAT ! tracker ! fakesink, its
# baseline the same without the tracker (RGB for cvtracker and
# templatetrack, BGR for templatematch), the process pinned to one core
# with taskset.  Two costs per frame (bench/bench-peers.c): the whole run's
# CPU time above its baseline's (the median over the rounds of each round's
# difference), and the CPU time spent in the tracker element alone (pad
# probes around it; the ratio column uses this one, which the decoding's
# noise does not drown where the tracker costs a few microseconds).
#
# Exit status: 0 (also when the OpenCV elements or the data are absent), 1
# on a failure.
set -eu

here=$(cd "$(dirname "$0")" && pwd)
repo=$(dirname "$here")
. "$here/single-target.sh"
build=${1:-$repo/build-bench}
out=${2:-$build/peers}
reps=${PEERS_REPS:-5}
frames=${PEERS_FRAMES:-300}
# The last core this process may run on (nproc counts only those: under
# taskset -c 1, nproc - 1 would be core 0, outside the set).
cpu=${PEERS_CPU:-$(taskset -pc $$ | sed 's/.*[ ,-]//')}
data=$(lt_data_dir "$repo")

lt_bench_setup peers "$build" "$out" bench/bench-peers tools/scenegen \
    tools/evaluate || exit 1
for e in templatetrack cvtracker templatematch; do
    if ! gst-inspect-1.0 "$e" >/dev/null 2>&1; then
        echo "peers: GStreamer element $e not found (templatetrack: build" \
             "the plugin; the others: Debian's gstreamer1.0-opencv):" \
             "skipped"
        exit 0
    fi
done

echo "CPU: $(awk -F': ' '/^model name/ { print $2; exit }' /proc/cpuinfo)," \
     "$(nproc) cores; every run pinned to core $cpu (taskset), $reps" \
     "rounds, medians"
echo "Load average at the start: $(cut -d' ' -f1-3 /proc/loadavg)"

# measure NAME LABEL SOURCE WIDTH HEIGHT FRAMES TRUTH FORMAT TARGET
#   TRUTH in FORMAT (scenegen or uav123) is what tools/evaluate scores
#   against; TARGET is the designated target's box, one x,y,w,h line per
#   frame from frame 1 (for the designation and the first miss).
measure() {
    name=$1 label=$2 src=$3 w=$4 h=$5 nf=$6 truth=$7 fmt=$8 target=$9
    dir=$out/$name
    mkdir -p "$dir"
    set -- $(awk -F, 'NR == 1 { printf "%d %d %d %d %d", $1 + 0.5,
                         $2 + 0.5, $3 + 0.5, $4 + 0.5, sqrt($3 * $4) + 0.5 }' \
             "$target")
    bx=$1 by=$2 bw=$3 bh=$4 ts=$5
    centre=$(lt_first_centre "$target")
    png=$dir/template.png
    eval "gst-launch-1.0 -q $src ! videocrop left=$bx top=$by" \
         "right=$((w - bx - bw)) bottom=$((h - by - bh)) ! videoconvert !" \
         "pngenc snapshot=true ! filesink location=\"\$png\"" || {
        echo "peers: $name: could not cut the template from frame 1" >&2
        return 1
    }
    box="object-initial-x=$bx object-initial-y=$by"
    box="$box object-initial-width=$bw object-initial-height=$bh"
    tt="templatetrack mode=manual targets=$centre"
    echo
    echo "$label: first truth box $(head -n 1 "$target"), so templatetrack" \
         "targets=$centre, cvtracker and templatematch ${bw}x$bh at" \
         "($bx, $by)"
    taskset -c "$cpu" "$build/bench/bench-peers" --source "$src" \
        --out "$dir" --frames "$nf" --reps "$reps" \
        --run "baseline-RGB|RGB|" --run "baseline-BGR|BGR|" \
        --run "identity|RGB|identity" \
        --run "templatetrack|RGB|$tt" \
        --run "templatetrack-t$ts|RGB|$tt template-size=$ts" \
        --run "templatetrack-full|RGB|$tt search-mode=full" \
        --run "KCF|RGB|cvtracker algorithm=KCF $box draw-rect=false" \
        --run "MOSSE|RGB|cvtracker algorithm=MOSSE $box draw-rect=false" \
        --run "CSRT|RGB|cvtracker algorithm=CSRT $box draw-rect=false" \
        --run "MedianFlow|RGB|cvtracker algorithm=MedianFlow $box draw-rect=false" \
        --run "templatematch|BGR|templatematch template=\"$png\" display=false" \
        > "$dir/timing.csv" || {
        echo "peers: $name: bench-peers failed" >&2
        return 1
    }
    # One line per tracker: name, precision, AUC, frames with a box, the
    # last frame before the first miss (from frame 2: cvtracker reports
    # nothing on frame 1, where it is given the box); evaluate's columns
    # found by name.
    for t in $(awk -F, 'NR > 1 && $6 != "" && $1 != "identity" { print $1 }' \
               "$dir/timing.csv")
    do
        { "$build/tools/evaluate" --csv-header
          "$build/tools/evaluate" --truth "$truth" --truth-format "$fmt" \
              --tracks "$dir/$t.txt" --frames "$nf" --target 1 --track 1 \
              --csv; } |
            awk -F, -v OFS=, -v t="$t" -v miss="$(lt_first_miss "$target" \
                                         "$dir/$t.txt" 2)" '
                NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
                { print t, $c["precision20"], $c["success_auc"],
                        $c["target_tracked"], $c["target_frames"], miss }'
    done > "$dir/accuracy.txt"
    awk -F, -v label="$label" -v ts="$ts" '
        FNR == 1 { file++ }
        file == 1 { p[$1] = $2; auc[$1] = $3; box[$1] = $4; nf = $5
                    miss[$1] = $6; next }
        FNR == 1 || $6 == "" || $1 == "identity" { next }
        { n++; name[n] = $1; fmt[n] = $2; cpu[n] = $6; lo[n] = $8
          hi[n] = $9; el[n] = $10
          if ($1 == "templatetrack") { ref = $6; eref = $10 } }
        END {
            desc["templatetrack"] = \
                "templatetrack (default template, search-mode predictive)"
            desc["templatetrack-t" ts] = "templatetrack (template " ts ")"
            desc["templatetrack-full"] = \
                "templatetrack (default template, search-mode=full)"
            printf "\n| tracker | input | ms/frame above baseline (CPU," \
                   " median; min..max) | ms/frame in the element (CPU) |" \
                   " ratio to templatetrack (in the element) |" \
                   " ratio above baseline | precision @20 px |" \
                   " success AUC | frames with a box | on target through" \
                   " frame |\n"
            print "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|"
            for (i = 1; i <= n; i++) {
                t = name[i]
                if (t in desc)
                    d = desc[t]
                else if (t ~ /^(KCF|MOSSE|CSRT|MedianFlow)$/)
                    d = "cvtracker " t
                else
                    d = t
                printf "| %s | %s, %s | %.3f (%.3f..%.3f) | %.4f | %s |" \
                       " %s | %.3f | %.3f | %d of %d | %d |\n", d, label,
                       fmt[i], cpu[i], lo[i], hi[i], el[i],
                       (eref > 0 ? sprintf("%.1fx", el[i] / eref) : "-"),
                       (ref > 0 ? sprintf("%.1fx", cpu[i] / ref) : "-"),
                       p[t], auc[t], box[t], nf, miss[t]
                if (t == "KCF") kcf = i
            }
            # The aim against each templatetrack: the cost ratio in the
            # element and above the baseline, and the precision.
            for (j = 1; j <= n; j++) {
                t = name[j]
                if (!kcf || t !~ /^templatetrack/ || el[j] <= 0)
                    continue
                good = p[t] >= p["KCF"]
                m = (el[kcf] / el[j] >= 100) + \
                    (cpu[j] > 0 && cpu[kcf] / cpu[j] >= 100)
                printf "\nKCF / %s cost: %.1fx in the element, %s above" \
                       " the baseline (aim: >= 100x); precision @20 px:" \
                       " KCF %.3f, templatetrack %.3f: the aim is %s\n",
                       desc[t], el[kcf] / el[j],
                       (cpu[j] > 0 ? sprintf("%.1fx", cpu[kcf] / cpu[j]) : \
                        "- (templatetrack not above it)"), p["KCF"], p[t],
                       !good ? "NOT met (precision)" : m == 2 ? "met" : \
                       m == 1 ? "met by one cost measure only" : \
                       "NOT met (cost)"
            }
        }' "$dir/accuracy.txt" "$dir/timing.csv"
    awk -F, 'NR > 1 && $6 == "" {
                 printf "%s%s %.3f", n++ ? ", " : "  baselines (ms/frame," \
                     " CPU): ", $2, $4 }
             $1 == "identity" { id = $10 }
             END { printf "; the timing floor in the element (identity," \
                       " which does nothing): %.4f\n", id }' "$dir/timing.csv"
}

rc=0
for scenario in uturn single; do
    for size in 640x480 1280x720; do
        w=${size%x*} h=${size#*x}
        name=$scenario-$size
        clip=$out/$name.rgb
        truth=$out/$name-truth.txt
        "$build/tools/scenegen" --scenario "$scenario" --width "$w" \
            --height "$h" --frames "$frames" --seed 1 \
            --video "$out/$name-all.rgb" --truth "$out/$name-all-truth.txt"
        # The clip is the frames in which the target is wholly in view
        # (visible 1), which must follow one another; renumbered from 1.
        set -- $(awk -F, '$2 == 1 && $7 == 1 {
                              if (!a) a = $1
                              else if ($1 != b + 1) bad = 1
                              b = $1 }
                          END { print a + 0, b + 0, bad + 0 }' \
                 "$out/$name-all-truth.txt")
        if [ "$1" -eq 0 ] || [ "$3" -ne 0 ]; then
            echo "peers: $name: the target is not wholly in view in one" \
                 "run of frames" >&2
            rc=1
            continue
        fi
        from=$1 n=$(($2 - $1 + 1)) fsize=$((w * h * 3))
        tail -c +$(((from - 1) * fsize + 1)) "$out/$name-all.rgb" |
            head -c $((n * fsize)) > "$clip"
        rm -f "$out/$name-all.rgb"
        awk -F, -v OFS=, -v a="$from" -v n="$n" \
            '$1 >= a && $1 < a + n { $1 -= a - 1; print }' \
            "$out/$name-all-truth.txt" > "$truth"
        awk -F, '$2 == 1 { print $3 "," $4 "," $5 "," $6 }' "$truth" \
            > "$out/$name-target.txt"
        measure "$name" "$scenario $size (frames $from..$2 of $frames)" \
            "filesrc location=\"$clip\" ! rawvideoparse format=rgb width=$w height=$h framerate=30/1" \
            "$w" "$h" "$n" "$truth" scenegen "$out/$name-target.txt" || rc=1
        rm -f "$clip"
    done
done

d=$data/uav123-truck4
echo
if [ -d "$d" ]; then
    # The frames read as bench/real-footage.sh reads them.
    lt_truck4_truth "$d" "$out/truck4-truth.txt" &&
    measure truck4 "uav123-truck4 1280x720" \
        "multifilesrc location=\"$d/frames/%06d.jpg\" start-index=1 stop-index=$nf caps=image/jpeg,framerate=10/1 ! jpegdec" \
        1280 720 "$nf" "$out/truck4-truth.txt" uav123 \
        "$out/truck4-truth.txt" || rc=1
else
    echo "uav123-truck4: absent from $data (set LT_DATA): skipped"
fi
echo
echo "Load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
exit $rc
