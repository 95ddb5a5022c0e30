#!/bin/sh
# Multi-target tracking side by side with a peer fed the same detections
# (issue 11's Measure): templatetrack in auto mode and ByteTrack (the
# supervision package's, bench/bytetrack-peer.py) on the detections of one
# detector run, scored by tools/evaluate: MOTA, IDF1, HOTA (DetA, AssA),
# identity switches and count accuracy.  Prints Markdown tables.
#
#   bench/mot-peers.sh [BUILD_DIR [OUT_DIR]]
#
# BUILD_DIR  a meson build with -Dbench=enabled -Dgst=enabled (default
#            build-bench): tools/scenegen, tools/evaluate,
#            bench/mot-detections, gst-plugin/, and tools/hover for the
#            hover sequences.
# OUT_DIR    default BUILD_DIR/mot-peers: clips, truths, detections,
#            tracks.  Nothing is written into the repository or the data.
#
# Environment:
#   DETECTOR      the detector element(s) with their properties, for every
#                 sequence (e.g. "vehicledetect model=..."); it must attach
#                 "vehicle" region-of-interest metas as vehicleextract does.
#                 Default, per sequence: scenegen traffic "vehicleextract
#                 min-width=16 min-height=16" (bench/search-modes.sh's);
#                 hover "vehicleextract" with its size filter from the
#                 labels' scale as bench/real-footage.sh sizes it (min =
#                 half the median short side of frame 1's truth boxes, max
#                 = twice the largest long side).
#   TRACKER       default "templatetrack mode=auto".
#   BYTETRACK_ARGS options for bench/bytetrack-peer.py (default none:
#                 ByteTrack's own defaults), e.g. "--activation 0.45", so
#                 that it starts tracks, as templatetrack does, only from
#                 vehicledetect's vehicles (its activation + 0.1) and not
#                 from the low-confidence band ("vehicle-low" metas, which
#                 the detections file carries with the vehicles).
#   HOVER_LIST    a file of photographs for the hover sequences, one a
#                 line, relative to the data directory (comments with #).
#                 Default: minsk-dji0005/DJI_0005-0018.jpg,
#                 aerial-cars-dev/DJI_0013-0036.jpg and
#                 aerial-cars-dev/MOS81.png, all three held out from the
#                 detector's training (train/split.txt).
#                 bench/hover-held-out.txt lists 11 more held out.
#   MOT_SEQUENCES which sequences: "all" (default), "scenegen" (the two
#                 traffic clips only) or "hover" (the hover sequences only,
#                 as when HOVER_LIST gives more photographs).
#   HOVER_ARGS    tools/hover options, default "--width 640 --height 480
#                 --frames 300 --seed 1".
#   LT_DATA       the shared data (else ../shared/data, /work/shared/data);
#                 absent: the hover sequences are skipped with a message.
#   LT_PEERS_VENV the peer's venv, outside the repository (default
#                 ~/.cache/libtrack/peers-venv), made and filled from
#                 bench/requirements-peers.txt by pip when it lacks the
#                 pinned supervision.
#
# One pipeline a sequence: the clip ! DETECTOR ! identity name=ltdets !
# TRACKER tracks-location=... stats-location=... ! fakesink, run by
# bench/mot-detections, which writes the detections passing ltdets; the
# peer reads those.  Matching for MOTA and IDF1: centre distance <= 20 px
# (evaluate's default); HOTA by IoU, and checked against TrackEval's on
# every row (bench/hota-trackeval.py, in the same venv).  Count accuracy:
# templatetrack's from its stats (in_view), ByteTrack's from its boxes per
# frame.  A scenegen sequence has two rows a tracker: every truth box
# counted (scenegen keeps a vehicle while any of it is in view), and
# ", centre in view", scored by tools/hover's rule (a vehicle counts while
# its centre is in the frame, the rule templatetrack follows one by;
# evaluate --view).  Both
# trackers' boxes are scored as they write them: templatetrack's is its
# template, ByteTrack's the detection's.
#
# Exit status: 0; 1 if a tool is missing, a pipeline or the peer fails.
set -eu

here=$(cd "$(dirname "$0")" && pwd)
repo=$(dirname "$here")
. "$here/single-target.sh"
build=${1:-$repo/build-bench}
out=${2:-$build/mot-peers}
data=$(lt_data_dir "$repo")
tracker=${TRACKER:-templatetrack mode=auto}
hover_args=${HOVER_ARGS:---width 640 --height 480 --frames 300 --seed 1}
venv=${LT_PEERS_VENV:-${HOME:-/tmp}/.cache/libtrack/peers-venv}

lt_bench_setup mot-peers "$build" "$out" tools/scenegen tools/evaluate \
    bench/mot-detections || exit 1
if ! gst-inspect-1.0 templatetrack >/dev/null 2>&1; then
    echo "mot-peers: templatetrack not found in $build/gst-plugin" >&2
    exit 1
fi
evaluate=$build/tools/evaluate
rc=0

# The peer's venv: made, and filled from the pinned requirements, when it
# does not have them.
pin=$(sed -n 's/^supervision==//p' "$here/requirements-peers.txt")
peer_ok=1
if ! "$venv/bin/python" -c "import supervision, sys
import trackeval
sys.exit(supervision.__version__ != '$pin')" 2>/dev/null; then
    echo "mot-peers: installing supervision $pin into $venv (pip)" >&2
    if ! { python3 -m venv "$venv" &&
           "$venv/bin/pip" install -q -r "$here/requirements-peers.txt"; } \
        >"$out/pip.log" 2>&1; then
        echo "mot-peers: could not install the peer (see $out/pip.log):" \
             "its rows are left out" >&2
        peer_ok=0
        rc=1
    fi
fi

# row SEQ NAME TRUTH FORMAT TRACKS [STATS [VIEW]]: one line of the table
# (its variables are r_*: sh has no locals); VIEW WxH: evaluate --view.
row() {
    r_seq=$1 r_name=$2 r_truth=$3 r_fmt=$4 r_tracks=$5
    r_stats=${6:-} r_view=${7:-}
    set -- --truth "$r_truth" --truth-format "$r_fmt" --tracks "$r_tracks" \
        --frames "$frames" --csv
    [ -z "$r_stats" ] || set -- "$@" --stats "$r_stats"
    [ -z "$r_view" ] || set -- "$@" --view "$r_view"
    r_line=$("$evaluate" "$@") || { rc=1; return 0; }
    # TrackEval's HOTA of the same files, against evaluate's.
    if [ "$peer_ok" -eq 1 ]; then
        r_ours=$(lt_columns "$evaluate" "$r_line" hota deta assa loca)
        # shellcheck disable=SC2086
        if r_te=$("$venv/bin/python" "$here/hota-trackeval.py" "$r_truth" \
                  "$r_fmt" "$r_tracks" "$frames" $r_view \
                  2>"$out/trackeval.log"); then
            if echo "$r_ours $r_te" | awk '{ for (i = 1; i <= 4; i++)
                    if ((d = $i - $(i + 4)) > 1e-6 || d < -1e-6) exit 1 }'
            then
                te_agree=$((te_agree + 1))
            else
                echo "mot-peers: $r_seq, $r_name: HOTA DetA AssA LocA" \
                     "$r_ours here, $r_te by TrackEval" >&2
                te_differ=$((te_differ + 1))
                rc=1
            fi
        else
            echo "mot-peers: TrackEval failed, see $out/trackeval.log" >&2
            rc=1
        fi
    fi
    set -- $(lt_columns "$evaluate" "$r_line" mota idf1 hota deta assa \
                 switches count_accuracy misses fp gt_ids hyp_ids)
    printf '| %s | %s | %.3f | %.3f | %.3f | %.3f | %.3f | %s | %.3f |' \
        "$r_seq" "$r_name" "$1" "$2" "$3" "$4" "$5" "$6" "$7"
    printf ' %s | %s | %s | %s |\n' "$8" "$9" "${10}" "${11}"
}

# rows SEQ NAME TRUTH FORMAT TRACKS STATS VIEW: row, and for scenegen's
# truth (which keeps a vehicle while any of it is in view) a second row
# scored by tools/hover's rule, a vehicle counting while its centre is in
# the VIEW (WxH; evaluate --view; templatetrack follows a vehicle while its
# centre is in the frame).
rows() {
    row "$1" "$2" "$3" "$4" "$5" "$6"
    [ "$4" != scenegen ] ||
        row "$1, centre in view" "$2" "$3" "$4" "$5" "$6" "$7"
}

# sequence NAME CLIP W H TRUTH FORMAT DETECTOR: the pipeline, the peer and
# both trackers' rows.
sequence() {
    name=$1 clip=$2 w=$3 h=$4 truth=$5 fmt=$6 det=$7
    t=$out/$name
    rm -f "$t-tracks.txt" "$t-stats.csv" "$t-dets.txt" "$t-bytetrack.txt"
    # shellcheck disable=SC2086
    if ! "$build/bench/mot-detections" --out "$t-dets.txt" --pipeline \
        "filesrc location=$clip blocksize=$((w * h * 3)) ! rawvideoparse
         format=rgb width=$w height=$h framerate=30/1 ! $det !
         identity name=ltdets ! $tracker tracks-location=$t-tracks.txt
         stats-location=$t-stats.csv ! fakesink" >"$t-dets.log" 2>&1; then
        echo "mot-peers: $name: the pipeline failed, see $t-dets.log" >&2
        rc=1
        return 0
    fi
    frames=$(sed -n 's/^frames \([0-9]*\) .*/\1/p' "$t-dets.log")
    rows "$name" "$tracker" "$truth" "$fmt" "$t-tracks.txt" "$t-stats.csv" \
        "${w}x$h"
    if [ "$peer_ok" -eq 1 ]; then
        # shellcheck disable=SC2086
        if "$venv/bin/python" "$here/bytetrack-peer.py" --detections \
            "$t-dets.txt" --frames "$frames" --out "$t-bytetrack.txt" \
            ${BYTETRACK_ARGS:-} >"$t-bytetrack.log" 2>&1; then
            rows "$name" "ByteTrack (supervision $pin)" "$truth" "$fmt" \
                "$t-bytetrack.txt" "" "${w}x$h"
        else
            echo "mot-peers: $name: the peer failed, see" \
                 "$t-bytetrack.log" >&2
            rc=1
        fi
    fi
    printf '%s %s %s\n' "$name" "$(cat "$t-dets.log")" "$det" \
        >>"$out/detectors.txt"
}

echo "## Multi-target tracking against a peer on the same detections" \
     "(bench/mot-peers.sh)"
echo
echo "| sequence | tracker | MOTA | IDF1 | HOTA | DetA | AssA |" \
     "identity switches | count accuracy | misses | false positives |" \
     "truth ids | track ids |"
echo "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
: >"$out/detectors.txt"
te_agree=0
te_differ=0
seqs=${MOT_SEQUENCES:-all}
case $seqs in
all) palettes="saturated mixed" ;;
scenegen) palettes="saturated mixed" ;;
hover) palettes= ;;
*)
    echo "mot-peers: MOT_SEQUENCES is all, scenegen or hover, not '$seqs'" >&2
    exit 1 ;;
esac

for palette in $palettes; do
    name=traffic-$palette
    if [ ! -s "$out/$name.rgb" ]; then
        "$build/tools/scenegen" --width 640 --height 480 --frames 300 \
            --seed 1 --scenario traffic --palette "$palette" \
            --video "$out/$name.rgb" --truth "$out/$name-truth.txt" \
            >/dev/null
    fi
    sequence "$name" "$out/$name.rgb" 640 480 "$out/$name-truth.txt" \
        scenegen "${DETECTOR:-vehicleextract min-width=16 min-height=16}"
done

if [ "$seqs" = scenegen ]; then
    :
elif [ ! -d "$data" ]; then
    echo
    echo "mot-peers: no shared data at $data (set LT_DATA): the hover" \
         "sequences skipped"
elif [ ! -x "$build/tools/hover" ]; then
    echo
    echo "mot-peers: $build has no tools/hover (needs libpng and libjpeg:" \
         "scripts/deps.sh bench): the hover sequences skipped"
    rc=1
else
    if [ -n "${HOVER_LIST:-}" ]; then
        list=$(grep -v '^[[:space:]]*\(#\|$\)' "$HOVER_LIST")
    else
        list="minsk-dji0005/DJI_0005-0018.jpg
aerial-cars-dev/DJI_0013-0036.jpg
aerial-cars-dev/MOS81.png"
    fi
    for img in $list; do
        if [ ! -f "$data/$img" ]; then
            echo "mot-peers: $data/$img absent: skipped" >&2
            continue
        fi
        name=hover-$(basename "$img" | sed 's/\.[^.]*$//')
        # shellcheck disable=SC2086
        if ! "$build/tools/hover" --image "$data/$img" $hover_args \
            --video "$out/$name.rgb" --truth "$out/$name-truth.txt" \
            >"$out/$name-hover.log" 2>&1; then
            echo "mot-peers: tools/hover failed on $img, see" \
                 "$out/$name-hover.log" >&2
            rc=1
            continue
        fi
        w=$(echo " $hover_args " | sed -n 's/.* --width \([0-9]*\) .*/\1/p')
        h=$(echo " $hover_args " | sed -n 's/.* --height \([0-9]*\) .*/\1/p')
        w=${w:-960} h=${h:-540}
        # The size filter from frame 1's truth boxes.
        set -- $(awk -F, '$1 == 1 { s = $5 < $6 ? $5 : $6; l = $5 < $6 ? $6 : $5
                                  n++; v[n] = s; if (l > m) m = l }
            END { for (i = 1; i <= n; i++) for (j = i + 1; j <= n; j++)
                      if (v[j] < v[i]) { t = v[i]; v[i] = v[j]; v[j] = t }
                  med = n % 2 ? v[(n + 1) / 2] : (v[n / 2] + v[n / 2 + 1]) / 2
                  printf "%d %d\n", int(med / 2 + 0.5), int(2 * m + 0.5) }' \
            "$out/$name-truth.txt")
        det=${DETECTOR:-vehicleextract min-width=$1 min-height=$1 max-width=$2 max-height=$2}
        sequence "$name" "$out/$name.rgb" "$w" "$h" "$out/$name-truth.txt" \
            mot "$det"
        rm -f "$out/$name.rgb"
    done
fi
echo
if [ "$peer_ok" -eq 1 ]; then
    echo "HOTA, DetA, AssA and LocA checked against TrackEval's" \
         "(bench/hota-trackeval.py): $te_agree rows agree to 1e-6," \
         "$te_differ differ."
    echo
fi
echo "Detectors and detections per sequence (frames, boxes), from" \
     "$out/detectors.txt:"
echo
sed 's/^/    /' "$out/detectors.txt"
exit $rc
