# Shell functions for the single-target evaluations and the bench scripts
# (sourced, POSIX sh):
# bench/real-footage.sh, bench/peers.sh, bench/search-modes.sh and
# bench/mot-peers.sh.
#
# lt_data_dir REPO
#   Where the shared data is: $LT_DATA if set, else ../shared/data next to
#   REPO if it is there, else /work/shared/data.
#
# lt_truck4_truth DIR OUT
#   UAV123's truck4 in DIR (frames/NNNNNN.jpg, truck4_1.txt, truck4_2.txt)
#   merged into OUT, one x,y,w,h line per frame.  The two truth files share
#   one frame: the last line of _1 (which has no newline) is the first of
#   _2.  Checks that, and that dropping the duplicate leaves one line per
#   frame, saying so on stdout; sets nf to the number of frames.  Returns 1
#   (with a message on stderr) if the truth is not as expected.
#
# lt_first_centre TRUTH
#   The centre of TRUTH's first x,y,w,h box as "x,y", x + w / 2 and
#   y + h / 2 rounded down (templatetrack's targets takes whole pixels).
#
# lt_bench_setup WHO BUILD OUT TOOL...
#   Checks that BUILD has every bench TOOL (e.g. tools/evaluate), saying
#   how to build it and returning 1 if one is missing; then points
#   GStreamer at BUILD's plugin with a registry in OUT (made if needed),
#   exported.  WHO names the script in messages.
#
# lt_columns EVALUATE CSV-LINE NAME...
#   The named columns of one line of EVALUATE --csv (tools/evaluate), found
#   in its --csv-header, space-separated.
#
# lt_first_miss TRUTH TRACKS [FROM]
#   The last frame before the first one, from frame FROM on (default 1), in
#   which TRACKS (MOTChallenge text, one track) has no box or one whose
#   centre is more than 20 px from the centre of TRUTH's (one x,y,w,h line
#   per frame); from frame 1, the number of frames on target before the
#   first miss.  FROM - 1 if it misses at once.

lt_data_dir() {
    if [ -n "${LT_DATA:-}" ]; then
        echo "$LT_DATA"
    elif [ -d "$1/../shared/data" ]; then
        echo "$1/../shared/data"
    else
        echo /work/shared/data
    fi
}

lt_truck4_truth() {
    n1=$(awk 'END { print NR }' "$1/truck4_1.txt")
    n2=$(awk 'END { print NR }' "$1/truck4_2.txt")
    nf=$(ls "$1/frames" | grep -c '^[0-9]\{6\}\.jpg$')
    last1=$(awk 'END { print $0 }' "$1/truck4_1.txt")
    first2=$(awk 'NR == 1 { print $0 }' "$1/truck4_2.txt")
    echo "uav123-truck4: $nf frames; truth lines $n1 + $n2 = $((n1 + n2))"
    if [ "$last1" != "$first2" ] || [ $((n1 + n2 - 1)) -ne "$nf" ]; then
        echo "uav123-truck4: truth does not overlap by one frame as" \
             "expected (last of _1 '$last1', first of _2 '$first2')" >&2
        return 1
    fi
    echo "  truck4_1's last line ($last1) is truck4_2's first: frame $n1" \
         "is in both; the duplicate is dropped"
    { cat "$1/truck4_1.txt"; echo; tail -n +2 "$1/truck4_2.txt"; } |
        grep -v '^$' > "$2"
    [ "$(wc -l < "$2")" -eq "$nf" ]
}

lt_bench_setup() {
    who=$1 build=$2 out=$3
    shift 3
    for t in "$@"; do
        if [ ! -x "$build/$t" ]; then
            echo "$who: $build has no $t; build it first (meson setup" \
                 "$build -Dbench=enabled -Dgst=enabled && ninja -C $build)" >&2
            return 1
        fi
    done
    GST_PLUGIN_PATH=$build/gst-plugin${GST_PLUGIN_PATH:+:$GST_PLUGIN_PATH}
    mkdir -p "$out"
    GST_REGISTRY=$out/registry.bin
    export GST_PLUGIN_PATH GST_REGISTRY
}

lt_first_centre() {
    awk -F, 'NR == 1 { printf "%d,%d", $1 + $3 / 2, $2 + $4 / 2 }' "$1"
}

lt_columns() {
    lt_eval=$1 lt_line=$2
    shift 2
    { "$lt_eval" --csv-header; echo "$lt_line"; } |
        awk -F, -v want="$*" '
            NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
            { n = split(want, w, " ")
              for (k = 1; k <= n; k++)
                  printf "%s%s", $c[w[k]], k < n ? " " : "\n" }'
}

lt_first_miss() {
    awk -F, -v from="${3:-1}" 'FNR == 1 { file++ }
        file == 1 { tx[FNR] = $1 + $3 / 2; ty[FNR] = $2 + $4 / 2; next }
        { px[$1] = $3 + $5 / 2; py[$1] = $4 + $6 / 2 }
        END { for (f = from; f in tx; f++) {
                  if (!(f in px)) break
                  dx = px[f] - tx[f]; dy = py[f] - ty[f]
                  if (dx * dx + dy * dy > 400) break
              }
              print f - 1 }' "$1" "$2"
}
