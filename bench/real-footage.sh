#!/bin/sh
# Real footage (issue 4): libtrack's GStreamer elements on footage nobody on
# this project made, scored against its labels.
#
#   bench/real-footage.sh [BUILD_DIR [DATA_DIR [OUT_DIR]]]
#
# BUILD_DIR  a configured and built meson build (default: build-real next
#            to this script's parent); it needs gst-plugin/ and
#            tools/evaluate.
# DATA_DIR   the shared data (default: $LT_DATA, else ../shared/data
#            relative to the repository, else /work/shared/data).  Absent:
#            the script says so and exits 0 (nothing to measure).
# OUT_DIR    where the tracks and per-frame tables go (default:
#            BUILD_DIR/real-footage).  Nothing is written into the data or
#            the repository.
#
# uav123-truck4: the truck is designated on frame 1 at the centre of its
#   first truth box and tracked through the 421 frames by templatetrack in
#   manual mode; tools/evaluate scores the track (precision at 20 px,
#   success AUC, RMS centre error).  Template sizes: the default (0, which
#   is 32 at 1280 wide) is the primary figure; 16 and 8 are a sweep.
#
# minsk-dji0005: vehicleextract on each of the 26 sparse frames, with the
#   size filter taken from the labels' scale (not from the score):
#   min = 0.5 x the median label's short side, max = 2 x the largest
#   label's long side, both in pixels, for width and height alike (boxes
#   are axis-aligned and cars point every way).  A detection may match a
#   label if its centroid is inside the label box or within
#   0.5 x the median short side of the label's centre; pairs are made one
#   to one, greedily by increasing centre distance.
#
# Exit status: 0 (also when the data is absent), 1 on a failure.
set -eu

here=$(cd "$(dirname "$0")" && pwd)
repo=$(dirname "$here")
. "$here/single-target.sh"
build=${1:-$repo/build-real}
if [ $# -ge 2 ]; then
    data=$2
else
    data=$(lt_data_dir "$repo")
fi
out=${3:-$build/real-footage}

if [ ! -d "$data/uav123-truck4" ] && [ ! -d "$data/minsk-dji0005" ]; then
    echo "real-footage: no shared data at $data (set LT_DATA or pass" \
         "DATA_DIR): skipped"
    exit 0
fi
evaluate=$build/tools/evaluate
plugin=$build/gst-plugin
if [ ! -x "$evaluate" ] || [ ! -d "$plugin" ]; then
    echo "real-footage: $build has no tools/evaluate or gst-plugin/;" \
         "build it first (meson setup $build && ninja -C $build)" >&2
    exit 1
fi
if ! command -v gst-launch-1.0 >/dev/null 2>&1; then
    echo "real-footage: gst-launch-1.0 not found: skipped"
    exit 0
fi
GST_PLUGIN_PATH=$plugin${GST_PLUGIN_PATH:+:$GST_PLUGIN_PATH}
export GST_PLUGIN_PATH
mkdir -p "$out"

truck() {
    d=$data/uav123-truck4
    if [ ! -d "$d" ]; then
        echo "uav123-truck4: absent from $data: skipped"
        return 0
    fi
    truth=$out/truck4-truth.txt
    lt_truck4_truth "$d" "$truth" || return 1
    target=$(lt_first_centre "$truth")
    echo "  target on frame 1: $target (first truth box" \
         "$(head -n 1 "$truth"))"
    echo
    echo "| template | frames within 20 px before the first miss |" \
         "frames with a track | precision @20 px | success AUC |" \
         "RMS centre error (px) | mean IoU |"
    echo "|---|---|---|---|---|---|---|"
    for ts in 0 16 8; do
        tracks=$out/truck4-tracks-t$ts.txt
        rm -f "$tracks"
        gst-launch-1.0 -q multifilesrc location="$d/frames/%06d.jpg" \
            start-index=1 stop-index="$nf" caps=image/jpeg,framerate=10/1 \
            ! jpegdec ! videoconvert \
            ! templatetrack mode=manual targets="$target" \
              template-size=$ts tracks-location="$tracks" \
            ! fakesink > "$out/truck4-gst-t$ts.log" 2>&1 || {
            echo "uav123-truck4: the pipeline failed, see" \
                 "$out/truck4-gst-t$ts.log" >&2
            return 1
        }
        [ -s "$tracks" ] || { echo "uav123-truck4: no tracks written" >&2
                              return 1; }
        lost=$(lt_first_miss "$truth" "$tracks")
        # evaluate --csv, its columns found by name in its header.
        { "$evaluate" --csv-header
          "$evaluate" --truth "$truth" --truth-format uav123 \
              --tracks "$tracks" --frames "$nf" --track 1 --csv; } |
            awk -F, -v ts=$ts -v lost="$lost" '
                NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
                { name = ts == 0 ? "default (32 at 1280 wide), primary" : \
                      ts " (sweep)"
                  printf "| %s | %d | %d of %d | %.3f | %.3f | %.1f | %.3f |\n",
                      name, lost, $c["target_tracked"], $c["target_frames"],
                      $c["precision20"], $c["success_auc"], $c["rms"],
                      $c["mean_iou"] }'
    done
    echo
    echo "  (tracks' box is the template, N_t x N_t, against an 11x8 to" \
         "~21x12 truth box: the IoU, so the AUC, is bounded by the size" \
         "mismatch even for a perfectly centred track)"
}

minsk() {
    d=$data/minsk-dji0005
    if [ ! -d "$d" ]; then
        echo "minsk-dji0005: absent from $data: skipped"
        return 0
    fi
    # The size filter from the labels' scale (pixels at 1920x1080).
    set -- $(cat "$d"/DJI_0005-*.txt |
        awk '{ w = $4 * 1920; h = $5 * 1080
               print (w < h ? w : h), (w < h ? h : w) }' | sort -n -k1,1 |
        awk '{ s[NR] = $1; if ($2 > m) m = $2 }
             END { n = NR
                   med = n % 2 ? s[(n + 1) / 2] : (s[n / 2] + s[n / 2 + 1]) / 2
                   printf "%d %d %.1f %.1f %d\n", int(med / 2 + 0.5),
                       int(2 * m + 0.5), med, m, n }')
    minsz=$1 maxsz=$2 med=$3 maxlong=$4 nlab=$5
    thr=$minsz
    echo "minsk-dji0005: $nlab labels; median short side $med px, largest" \
         "long side $maxlong px"
    echo "  size filter: min-width = min-height = $minsz," \
         "max-width = max-height = $maxsz; match: centroid inside the" \
         "label box or within $thr px of its centre, greedy one to one"
    dets=$out/minsk-detections.txt
    : > "$dets"
    : > "$out/minsk-label-colour.txt"
    for img in "$d"/DJI_0005-*.jpg; do
        f=$(basename "$img" .jpg)
        gst-launch-1.0 -m filesrc location="$img" ! jpegdec ! videoconvert \
            ! vehicleextract post-messages=true min-width=$minsz \
              min-height=$minsz max-width=$maxsz max-height=$maxsz \
              max-detections=65536 \
            ! fakesink 2>&1 | grep '(element): vehicleextract,' |
            tr -d '\\' | grep -o 'width=(int)[0-9]*, height=(int)[0-9]*, cx=(double)[-0-9.e+]*, cy=(double)[-0-9.e+]*' |
            sed 's/[a-z]*=([a-z]*)//g; s/,//g' |
            awk -v f="$f" '{ print f, $1, $2, $3, $4 } END { print f, "end" }' \
            >> "$dets"
        # The element's own saturation (show=saturation: 255 S as grey) and
        # the luma, averaged over the middle half of each label box (its
        # centre, so that little asphalt is in it).
        gst-launch-1.0 -q filesrc location="$img" ! jpegdec ! videoconvert \
            ! vehicleextract show=saturation ! videoconvert \
            ! video/x-raw,format=GRAY8 ! filesink location="$out/sat.gray" &&
        gst-launch-1.0 -q filesrc location="$img" ! jpegdec ! videoconvert \
            ! video/x-raw,format=GRAY8 ! filesink location="$out/luma.gray" &&
        [ "$(wc -c < "$out/sat.gray")" -eq $((1920 * 1080)) ] || {
            echo "minsk-dji0005: could not decode $img" >&2
            return 1
        }
        od -An -v -tu1 -w1920 "$out/sat.gray" > "$out/sat.txt"
        od -An -v -tu1 -w1920 "$out/luma.gray" > "$out/luma.txt"
        awk -v f="$f" '
            FNR == 1 { file++ }
            file == 1 { n++; x0[n] = int(($2 - $4 / 4) * 1920)
                        x1[n] = int(($2 + $4 / 4) * 1920)
                        y0[n] = int(($3 - $5 / 4) * 1080)
                        y1[n] = int(($3 + $5 / 4) * 1080); next }
            { y = FNR - 1
              for (i = 1; i <= n; i++)
                  if (y >= y0[i] && y <= y1[i])
                      for (x = x0[i]; x <= x1[i]; x++) {
                          sum[file, i] += $(x + 1); cnt[file, i]++ } }
            END { for (i = 1; i <= n; i++)
                      printf "%s %d %.1f %.1f\n", f, i,
                          sum[2, i] / cnt[2, i], sum[3, i] / cnt[3, i] }' \
            "$d/$f.txt" "$out/sat.txt" "$out/luma.txt" >> "$out/minsk-label-colour.txt"
    done
    rm -f "$out/sat.gray" "$out/luma.gray" "$out/sat.txt" "$out/luma.txt"
    for t in "$d"/DJI_0005-*.txt; do
        awk -v f="$(basename "$t" .txt)" '{ print f, $0 }' "$t"
    done > "$out/minsk-labels.txt"
    awk -v thr="$thr" -v per="$out/minsk-per-frame.txt" \
        -v matchf="$out/minsk-label-match.txt" '
        FNR == 1 { file++ }
        file == 1 { nl[$1]++; k = nl[$1]; lc[$1, k] = $2
                    lx[$1, k] = $3 * 1920; ly[$1, k] = $4 * 1080
                    lw[$1, k] = $5 * 1920; lh[$1, k] = $6 * 1080
                    if (!($1 in frames)) { frames[$1] = 1; list[++n] = $1 }
                    next }
        $2 == "end" { seen[$1] = 1; next }
        { nd[$1]++; k = nd[$1]; dx[$1, k] = $4; dy[$1, k] = $5 }
        function score(f, partial,    i, j, np, best, bi, bj, m, d, ux, uy) {
            np = 0
            delete pd; delete pi; delete pj; delete used_l; delete used_d
            for (i = 1; i <= nl[f]; i++)
                for (j = 1; j <= nd[f]; j++) {
                    ux = dx[f, j] - lx[f, i]; uy = dy[f, j] - ly[f, i]
                    d = sqrt(ux * ux + uy * uy)
                    if (d <= thr || (ux < 0 ? -ux : ux) <= lw[f, i] / 2 &&
                        (uy < 0 ? -uy : uy) <= lh[f, i] / 2) {
                        np++; pd[np] = d; pi[np] = i; pj[np] = j
                    }
                }
            m = 0
            while (1) {
                best = -1
                for (k = 1; k <= np; k++)
                    if (!(pi[k] in used_l) && !(pj[k] in used_d) &&
                        (best < 0 || pd[k] < pd[best]))
                        best = k
                if (best < 0) break
                used_l[pi[best]] = 1; used_d[pj[best]] = 1; m++
            }
            for (i = 1; i <= nl[f]; i++) {
                cl = lc[f, i]; cn[partial, cl]++
                if (i in used_l) cm[partial, cl]++
                printf "%s %d %d %d\n", f, i, cl, (i in used_l) > matchf
            }
            return m
        }
        END {
            printf "frame labels detections matched\n" > per
            for (q = 1; q <= n; q++) {
                f = list[q]
                if (!(f in seen)) { print "no run for " f > "/dev/stderr"; exit 1 }
                a = nl[f]; e = nd[f] + 0; m = score(f, f == "DJI_0005-0070")
                printf "%s %d %d %d\n", f, a, e, m > per
                for (s = 0; s <= 1; s++) {
                    if (s == 1 && f == "DJI_0005-0070") continue
                    acc[s] += 1 - (e > a ? e - a : a - e) / a
                    fr[s]++; L[s] += a; E[s] += e; M[s] += m
                }
            }
            print ""
            print "| frames | count accuracy | mean labelled | mean detected | precision | recall |"
            print "|---|---|---|---|---|---|"
            for (s = 0; s <= 1; s++)
                printf "| %s | %.3f | %.1f | %.1f | %.3f (%d/%d) | %.3f (%d/%d) |\n",
                    s == 0 ? "all " fr[s] : fr[s] " (DJI_0005-0070 left out)",
                    acc[s] / fr[s], L[s] / fr[s], E[s] / fr[s],
                    E[s] ? M[s] / E[s] : 0, M[s], E[s],
                    M[s] / L[s], M[s], L[s]
            print ""
            print "| class | labels | found | recall |"
            print "|---|---|---|---|"
            split("car truck bus minibus cyclist", cname, " ")
            for (c = 0; c <= 4; c++) {
                tn = cn[0, c] + cn[1, c]; tm = cm[0, c] + cm[1, c]
                if (tn) printf "| %s | %d | %d | %.3f |\n", cname[c + 1],
                    tn, tm, tm / tn
            }
        }' "$out/minsk-labels.txt" "$dets"
    # Recall by colour: labels whose middle half has a mean saturation
    # below the element's threshold against the rest; and the darker half
    # of the labels (by luma, split at the median) against the brighter.
    sthr=$(gst-inspect-1.0 vehicleextract |
           awk '/saturation-threshold/ { s = 1 } s && /Default:/ {
                    print $NF; exit }')
    sort -n -k4,4 "$out/minsk-label-colour.txt" |
        awk -v sthr="$sthr" 'FNR == 1 { file++ }
            file == 1 { m[$1, $2] = $4; next }
            { n++; lum[n] = $4; sat[n] = $3; hit[n] = m[$1, $2] }
            END {
                med = n % 2 ? lum[(n + 1) / 2] : (lum[n / 2] + lum[n / 2 + 1]) / 2
                for (i = 1; i <= n; i++) {
                    g = sat[i] < 255 * sthr ? "low" : "high"
                    a[g]++; h[g] += hit[i]
                    g = lum[i] <= med ? "dark" : "bright"
                    a[g]++; h[g] += hit[i]
                }
                printf "\n| labels (middle half of the box) | labels | found | recall |\n"
                print "|---|---|---|---|"
                printf "| mean saturation < %s (below the threshold) | %d | %d | %.3f |\n",
                    sthr, a["low"], h["low"], a["low"] ? h["low"] / a["low"] : 0
                printf "| mean saturation >= %s | %d | %d | %.3f |\n",
                    sthr, a["high"], h["high"], a["high"] ? h["high"] / a["high"] : 0
                printf "| darker half (luma <= %.1f, the median) | %d | %d | %.3f |\n",
                    med, a["dark"], h["dark"], h["dark"] / a["dark"]
                printf "| brighter half (luma > %.1f) | %d | %d | %.3f |\n",
                    med, a["bright"], h["bright"], h["bright"] / a["bright"]
            }' "$out/minsk-label-match.txt" -
    echo
    echo "  per frame: $out/minsk-per-frame.txt; per label (frame, index," \
         "mean 255 S, mean luma): $out/minsk-label-colour.txt"
}

rc=0
truck || rc=1
echo
minsk || rc=1
exit $rc
