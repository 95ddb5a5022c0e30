#!/bin/sh
# Runs the scripts of pipelines/ that need no camera and no display, with a
# test source in place of the camera (SRC), fakesink or a file in place of
# the window (SINK) and a bounded number of frames, and checks that each
# exits 0 and writes what it should: files not empty, tracks well formed
# and following the test source's known motion, statistics and servo logs
# with their headers, every frame through the RTP link.
#
# Usage: run-pipeline.sh CASE, with CASE one of
#   camera-track camera-pantilt file-track rtp element-examples
#   file-track-failures   failed runs keep earlier results
#   messages   warnings reach the terminal and the log; out-of-range values
#              and settings that do not parse exit 2
#   help       every script's --help lists its settings
#   summary    scripts/main.sh's summary.json (against the CSVs of the run)
#              and counts.png; scripts/summary.py on line columns
#   coverage   every script in pipelines/ has a case here and every
#              element's example launch line is in pipelines/
# Environment: GST_PLUGIN_PATH (the built plugin), LT_PIPELINE_TEST_DIR.
# Exit status: 0 pass, 1 fail, 77 skip.
set -eu
. "$(dirname "$0")/lib.sh"

# Which case runs which scripts of pipelines/.
case_of() {
  case "$1" in
    camera-track | camera-pantilt | file-track | element-examples) echo "$1" ;;
    rtp-drone | rtp-ground) echo rtp ;;
    *) echo "" ;;
  esac
}

run_camera_track() {
  d=$(work_dir camera-track)
  st=0
  # 30 frames: the ball stays far enough from the edges for the 48 pixel
  # template (it reaches the bottom at frame 31).
  SRC=$(ball_src 30) SINK=fakesink TRACKS=$d/tracks.txt STATS=$d/stats.csv \
    TRACK_OPTS="targets=320,240 $BALL_TRACK_OPTS" \
    "$pipelines_dir/camera-track.sh" >"$d/log" 2>&1 || st=$?
  ok "$st" camera-track.sh "$d/log"
  check_nonempty "$d/tracks.txt" "$d/stats.csv"
  set -- $(check_tracks "$d/tracks.txt")
  [ "$1" -eq 30 ] && [ "$2" -eq 1 ] ||
    fail "tracks.txt: $1 lines of $2 tracks, expected 30 of 1"
  # Within 2 px: vehicleextract's defaults detect the ball, and the
  # designated track takes the detected box (as in the rtp case).
  check_follows_ball "$d/tracks.txt" 1 1 30 0 2 || fail "track 1 lost the ball"
  check_stats "$d/stats.csv" 30
}

run_camera_pantilt() {
  d=$(work_dir camera-pantilt)
  st=0
  SRC=$(ball_src 30) SINK=fakesink DEVICE=dry-run LOG=$d/pantilt.csv \
    TRACKS=$d/tracks.txt TRACK_OPTS="targets=320,240 $BALL_TRACK_OPTS" \
    "$pipelines_dir/camera-pantilt.sh" >"$d/log" 2>&1 || st=$?
  ok "$st" camera-pantilt.sh "$d/log"
  check_nonempty "$d/pantilt.csv" "$d/tracks.txt"
  set -- $(check_tracks "$d/tracks.txt")
  [ "$1" -eq 30 ] || fail "tracks.txt: $1 lines, expected 30"
  head -n 1 "$d/pantilt.csv" | grep -q '^frame,event,' ||
    fail "pantilt.csv: no frame,event,... header"
  sed -n 2p "$d/pantilt.csv" | grep -q '^0,start,' ||
    fail "pantilt.csv: the first command is not the home position at start"
  # The ball leaves the centre down and to the right: the head follows.
  moves=$(grep -c '^[0-9]*,track,1,' "$d/pantilt.csv" || true)
  [ "$moves" -ge 1 ] || fail "pantilt.csv: no command following track 1"
  echo "pantilt.csv: $moves commands following track 1"
}

run_file_track() {
  gst-inspect-1.0 x264enc >/dev/null 2>&1 ||
    skip "no x264enc (gstreamer1.0-plugins-ugly)"
  d=$(work_dir file-track)
  st=0
  # The input: 60 frames of the ball, H.264 in Matroska.
  gst-launch-1.0 -q $(ball_src 60) ! videoconvert ! x264enc ! matroskamux ! \
    filesink location="$d/input.mkv" >"$d/encode.log" 2>&1 || st=$?
  ok "$st" "the input clip's encoding" "$d/encode.log"
  # vehicleextract's defaults find the ball (40 pixels, which the paper's
  # W/10 would drop); the run says what it used.
  PROGRESS=1 FRAMES=60 TRACK_OPTS="$BALL_TRACK_OPTS" \
    "$pipelines_dir/file-track.sh" "$d/input.mkv" "$d/out" \
    >"$d/log" 2>"$d/err" || st=$?
  ok "$st" file-track.sh "$d/log" "$d/err"
  cat "$d/log"
  for want in "file-track.sh: detector: vehicleextract (boxes: from 1/64 of the shorter side to W/3 x H/3)" \
    "file-track.sh: tracker: templatetrack $BALL_TRACK_OPTS" \
    "file-track.sh: lines: none" \
    "vehicle extraction for 640x480 video: boxes of 8..213 x 8..160 pixels are kept (size-rule vehicle)"; do
    grep -qxF "$want" "$d/err" || { cat "$d/err"; fail "file-track.sh: no '$want' on stderr"; }
  done
  check_nonempty "$d/out/annotated.mkv" "$d/out/tracks.txt" "$d/out/stats.csv"
  grep -q '^frame 60/60 (100%), [0-9.]* fps on average$' "$d/log" ||
    fail "no final progress line 'frame 60/60 (100%), F fps on average'"
  set -- $(check_tracks "$d/out/tracks.txt")
  [ "$2" -ge 1 ] || fail "tracks.txt: no track"
  # The detection's centroid becomes the target on the first frame.
  check_follows_ball "$d/out/tracks.txt" 1 1 30 0 2 ||
    fail "track 1 does not follow the ball"
  check_stats "$d/out/stats.csv" 60
  n=$(count_frames "$d/out/annotated.mkv" 640 480)
  [ "$n" -eq 60 ] || fail "annotated.mkv: $n frames, expected 60"
  # The learned detector in its place, where it was built: the same files,
  # every frame (it need not see a vehicle in the ball).
  if gst-inspect-1.0 vehicledetect >/dev/null 2>&1; then
    st=0
    DETECTOR=vehicledetect DETECT_OPTS=interval=1 \
      "$pipelines_dir/file-track.sh" "$d/input.mkv" "$d/out-detect" \
      >"$d/log-detect" 2>"$d/err-detect" || st=$?
    ok "$st" "file-track.sh DETECTOR=vehicledetect" "$d/log-detect" "$d/err-detect"
    want="file-track.sh: detector: vehicledetect interval=1 (the learned detector)"
    grep -qxF "$want" "$d/err-detect" || { cat "$d/err-detect"; fail "file-track.sh: no '$want' on stderr"; }
    grep -q ' ! vehicledetect interval=1 ! templatetrack ' "$d/err-detect" ||
      fail "file-track.sh DETECTOR=vehicledetect: no vehicledetect in its pipeline"
    check_nonempty "$d/out-detect/annotated.mkv" "$d/out-detect/stats.csv"
    [ -f "$d/out-detect/tracks.txt" ] || fail "no $d/out-detect/tracks.txt"
    check_stats "$d/out-detect/stats.csv" 60
    n=$(count_frames "$d/out-detect/annotated.mkv" 640 480)
    [ "$n" -eq 60 ] || fail "annotated.mkv (vehicledetect): $n frames, expected 60"
  else
    echo "no vehicledetect (built without OpenCV's dnn module): its run skipped"
  fi
}

# ball_clip FILE FRAMES: the ball, H.264 in Matroska.
ball_clip() {
  st_=0
  gst-launch-1.0 -q $(ball_src "$2") ! videoconvert ! x264enc ! matroskamux ! \
    filesink location="$1" >"$1.log" 2>&1 || st_=$?
  ok "$st_" "the input clip's encoding" "$1.log"
}

# same_files DIR COPY: DIR's annotated.mkv, tracks.txt and stats.csv are
# byte for byte COPY's,
# and DIR holds nothing else but pipeline.log and main.sh's summary.json and
# counts.png (no temporary file is left).
same_files() {
  for n in annotated.mkv tracks.txt stats.csv; do
    cmp -s "$1/$n" "$2/$n" || fail "$1/$n is not as it was"
  done
  left=$(ls -A "$1" | grep -vx 'annotated.mkv\|tracks.txt\|stats.csv\|pipeline.log\|summary.json\|counts.png' || true)
  [ -z "$left" ] || fail "left in $1: $left"
}

# A run whose input has no video (a text file, an empty file, a directory,
# an audio file) fails with "no video stream in FILE" and leaves the
# results of an earlier good run in the same folder byte for byte as they
# were; likewise through scripts/main.sh, and for a pipeline that fails.
run_file_track_failures() {
  gst-inspect-1.0 x264enc >/dev/null 2>&1 ||
    skip "no x264enc (gstreamer1.0-plugins-ugly)"
  d=$(work_dir file-track-failures)
  ball_clip "$d/input.mkv" 30
  st=0
  PROGRESS=1 FRAMES=30 TRACK_OPTS="$BALL_TRACK_OPTS" \
    "$pipelines_dir/file-track.sh" "$d/input.mkv" "$d/out" \
    >"$d/log" 2>&1 || st=$?
  ok "$st" "file-track.sh on a good input" "$d/log"
  check_nonempty "$d/out/annotated.mkv" "$d/out/tracks.txt" "$d/out/stats.csv"
  check_stats "$d/out/stats.csv" 30
  mkdir "$d/good"
  cp -p "$d/out/annotated.mkv" "$d/out/tracks.txt" "$d/out/stats.csv" "$d/good/"

  echo "not a video" >"$d/text.mkv"
  : >"$d/empty.mkv"
  mkdir "$d/directory.mkv"
  st=0
  gst-launch-1.0 -q audiotestsrc num-buffers=20 ! wavenc ! \
    filesink location="$d/audio.wav" >"$d/audio.log" 2>&1 || st=$?
  ok "$st" "the audio file's encoding" "$d/audio.log"
  for f in text.mkv empty.mkv directory.mkv audio.wav; do
    st=0
    PROGRESS=1 "$pipelines_dir/file-track.sh" "$d/$f" "$d/out" \
      >"$d/$f.out" 2>"$d/$f.err" || st=$?
    [ "$st" -ne 0 ] || fail "file-track.sh $f exited 0"
    grep -qF "no video stream in $d/$f" "$d/$f.err" ||
      { cat "$d/$f.err"; fail "file-track.sh $f: no 'no video stream in $d/$f'"; }
    same_files "$d/out" "$d/good"
    echo "$f: exit $st, $(head -n 1 "$d/$f.err"); the earlier results are intact"
  done
  # Through the main job.
  st=0
  LIBTRACK_BUILD=$LT_BUILD_DIR OUTDIR=$d/out "$top_dir/scripts/main.sh" \
    "$d/text.mkv" >"$d/main.out" 2>"$d/main.err" || st=$?
  [ "$st" -ne 0 ] || fail "main.sh text.mkv exited 0"
  grep -qF "no video stream in $d/text.mkv" "$d/main.err" ||
    { cat "$d/main.out" "$d/main.err"; fail "main.sh text.mkv: no 'no video stream'"; }
  same_files "$d/out" "$d/good"
  echo "main.sh text.mkv: exit $st; the earlier results are intact"
  # A pipeline that fails on the way (a caps filter nothing can meet).
  st=0
  SRC="$(ball_src 10) ! video/x-raw,width=7" \
    "$pipelines_dir/file-track.sh" "" "$d/out" >"$d/caps.log" 2>&1 || st=$?
  [ "$st" -ne 0 ] || fail "file-track.sh with a failing pipeline exited 0"
  same_files "$d/out" "$d/good"
  echo "a failing pipeline: exit $st; the earlier results are intact"
}

# Every warning and error of the pipeline reaches the terminal (stderr) and
# pipeline.log through scripts/main.sh, and file-track.sh's stderr with
# PROGRESS=1; a number out of its property's range is an error, exit
# status 2, that names the property and its range, before any pipeline.
run_messages() {
  gst-inspect-1.0 x264enc >/dev/null 2>&1 ||
    skip "no x264enc (gstreamer1.0-plugins-ugly)"
  d=$(work_dir messages)
  ball_clip "$d/input.mkv" 10
  garbage='Ignoring "garbage" in the targets property'
  st=0
  LIBTRACK_BUILD=$LT_BUILD_DIR OUTDIR=$d/out TRACK_OPTS=targets=garbage \
    "$top_dir/scripts/main.sh" "$d/input.mkv" >"$d/main.out" 2>"$d/main.err" ||
    st=$?
  ok "$st" "main.sh TRACK_OPTS=targets=garbage" "$d/main.out" "$d/main.err"
  grep -qF "WARNING: from element /GstPipeline:pipeline0/GstTemplateTrack:templatetrack0: $garbage" \
    "$d/main.err" || { cat "$d/main.err"; fail "main.sh: the warning is not on stderr"; }
  grep -qF "$garbage" "$d/out/pipeline.log" ||
    { cat "$d/out/pipeline.log"; fail "main.sh: the warning is not in pipeline.log"; }
  grep -q '^frames: *10$' "$d/main.out" || { cat "$d/main.out"; fail "main.sh: no summary"; }
  grep -qF "$garbage" "$d/main.out" && fail "main.sh: the warning is on stdout, among the progress"
  echo "main.sh: the element's warning is on the terminal and in pipeline.log"
  cp -p "$d/out/annotated.mkv" "$d/out/tracks.txt" "$d/out/stats.csv" "$d/"

  # Out of range: through main.sh, then each script and each property set.
  st=0
  LIBTRACK_BUILD=$LT_BUILD_DIR OUTDIR=$d/out TRACK_OPTS=alpha=2 \
    "$top_dir/scripts/main.sh" "$d/input.mkv" >"$d/range.out" 2>"$d/range.err" ||
    st=$?
  [ "$st" -eq 2 ] || { cat "$d/range.out" "$d/range.err"; fail "main.sh alpha=2 exited $st, not 2"; }
  want="file-track.sh: TRACK_OPTS: alpha=2 is out of range: templatetrack's property alpha is a double from 0 to 1"
  grep -qxF "$want" "$d/range.err" || { cat "$d/range.err"; fail "main.sh alpha=2: no '$want'"; }
  grep -qxF "$want" "$d/out/pipeline.log" || fail "main.sh alpha=2: not in pipeline.log"
  same_files "$d/out" "$d"
  echo "main.sh TRACK_OPTS=alpha=2: exit 2, $want"
  for c in "file-track TRACK_OPTS template-size=-5 templatetrack's property template-size is an integer from 0 to 255" \
    "file-track EXTRACT_OPTS saturation-threshold=1.5 vehicleextract's property saturation-threshold is a double from 0 to 1" \
    "camera-track TRACK_OPTS max-targets=0 templatetrack's property max-targets is an integer from 1 to 4096" \
    "camera-pantilt PANTILT_OPTS pan-channel=32 pantiltsink's property pan-channel is an integer from 0 to 31" \
    "rtp-drone EXTRACT_OPTS min-width=65537 vehicleextract's property min-width is an integer from 0 to 65536"; do
    set -- $c
    script=$1 var=$2 opt=$3
    shift 3
    st=0
    env "$var=$opt" SRC="$(ball_src 5)" SINK=fakesink DEVICE=dry-run \
      "$pipelines_dir/$script.sh" "$d/input.mkv" "$d/out" \
      >"$d/$script.out" 2>"$d/$script.err" || st=$?
    [ "$st" -eq 2 ] || { cat "$d/$script.err"; fail "$script.sh $var=$opt exited $st, not 2"; }
    want="$script.sh: $var: $opt is out of range: $*"
    grep -qxF "$want" "$d/$script.err" || { cat "$d/$script.err"; fail "$script.sh: no '$want'"; }
    grep -q '^gst-launch-1.0' "$d/$script.err" && fail "$script.sh $var=$opt ran its pipeline"
    echo "$script.sh $var=$opt: exit 2"
  done
  # vehicledetect's properties are checked when it is the detector.
  if gst-inspect-1.0 vehicledetect >/dev/null 2>&1; then
    st=0
    DETECTOR=vehicledetect DETECT_OPTS=interval=-5 \
      "$pipelines_dir/file-track.sh" "$d/input.mkv" "$d/out" \
      >"$d/detect.out" 2>"$d/detect.err" || st=$?
    [ "$st" -eq 2 ] || { cat "$d/detect.err"; fail "file-track.sh DETECT_OPTS=interval=-5 exited $st, not 2"; }
    want="file-track.sh: DETECT_OPTS: interval=-5 is out of range: vehicledetect's property interval is an unsigned integer from 0 to 2147483647"
    grep -qxF "$want" "$d/detect.err" || { cat "$d/detect.err"; fail "file-track.sh: no '$want'"; }
    echo "file-track.sh DETECT_OPTS=interval=-5: exit 2"
  else
    echo "no vehicledetect (built without OpenCV's dnn module): DETECT_OPTS not checked"
  fi
  same_files "$d/out" "$d"
  # Settings that do not parse: exit 2, naming them, before any pipeline;
  # through main.sh too.
  for c in "camera-track METRES_PER_PIXEL=-1 METRES_PER_PIXEL=-1 is not a number above 0 and at most 1000 (the ground size of a pixel, in metres)" \
    "file-track METRES_PER_PIXEL=0.1x METRES_PER_PIXEL=0.1x is not a number above 0 and at most 1000 (the ground size of a pixel, in metres)" \
    "rtp-drone LINES=1,2,3 LINES=1,2,3: \"1,2,3\" is not x1,y1,x2,y2 (LINES is \"x1,y1,x2,y2;...\", image pixels)" \
    "camera-pantilt LINES=0,0,9,9;4,4,4,4 LINES=0,0,9,9;4,4,4,4: \"4,4,4,4\" has zero length (LINES is \"x1,y1,x2,y2;...\", image pixels)" \
    "file-track LINES=; LINES=;: no line (LINES is \"x1,y1,x2,y2;...\", image pixels)" \
    "camera-track DETECTOR=extract DETECTOR=extract is neither vehicleextract nor vehicledetect"; do
    set -- $c
    script=$1 setting=$2
    shift 2
    st=0
    env "$setting" SRC="$(ball_src 5)" SINK=fakesink DEVICE=dry-run \
      "$pipelines_dir/$script.sh" "$d/input.mkv" "$d/out" \
      >"$d/$script.out" 2>"$d/$script.err" || st=$?
    [ "$st" -eq 2 ] || { cat "$d/$script.err"; fail "$script.sh $setting exited $st, not 2"; }
    want="$script.sh: $*"
    grep -qxF "$want" "$d/$script.err" || { cat "$d/$script.err"; fail "$script.sh: no '$want'"; }
    grep -q '^gst-launch-1.0' "$d/$script.err" && fail "$script.sh $setting ran its pipeline"
    echo "$script.sh $setting: exit 2"
  done
  st=0
  LIBTRACK_BUILD=$LT_BUILD_DIR OUTDIR=$d/out METRES_PER_PIXEL=abc \
    "$top_dir/scripts/main.sh" "$d/input.mkv" >"$d/mpp.out" 2>"$d/mpp.err" || st=$?
  [ "$st" -eq 2 ] || { cat "$d/mpp.out" "$d/mpp.err"; fail "main.sh METRES_PER_PIXEL=abc exited $st, not 2"; }
  want="file-track.sh: METRES_PER_PIXEL=abc is not a number above 0 and at most 1000 (the ground size of a pixel, in metres)"
  grep -qxF "$want" "$d/mpp.err" || { cat "$d/mpp.err"; fail "main.sh: no '$want'"; }
  same_files "$d/out" "$d"
  echo "main.sh METRES_PER_PIXEL=abc: exit 2, the earlier results are intact"
  # An option main.sh does not know.
  st=0
  "$top_dir/scripts/main.sh" --frobnicate >"$d/opt.out" 2>"$d/opt.err" || st=$?
  [ "$st" -eq 2 ] || fail "main.sh --frobnicate exited $st, not 2"
  grep -qxF "main.sh: unknown option --frobnicate (scripts/main.sh --help)" "$d/opt.err" ||
    { cat "$d/opt.err"; fail "main.sh --frobnicate: no message"; }
  # The limits themselves are in range.
  st=0
  TRACK_OPTS="alpha=1 max-targets=4096 template-size=48" \
    EXTRACT_OPTS="saturation-threshold=0 min-width=16 min-height=16" \
    "$pipelines_dir/file-track.sh" "$d/input.mkv" "$d/limits" >"$d/limits.log" 2>&1 || st=$?
  ok "$st" "file-track.sh with the range's limits" "$d/limits.log"
  echo "the limits of each range are accepted"
}

# --help: exit 0 and the script's header comment as text: its first line,
# its usage, and every setting the script reads from the environment
# (${NAME:-...}, ${NAME-...}, ${NAME:+...}); for pipelines/, also every
# setting that pipelines/common.sh reads for them all.
run_help() {
  d=$(work_dir help)
  # Not the scripts' own variables: a name assigned other than as
  # NAME=${NAME...} (a default for the environment's) is one.
  env_vars() {
    for v_ in $(grep -ho '\${[A-Z][A-Z0-9_]*[:+-]' "$@" | sed 's/^.*\${//; s/[:+-]$//' | sort -u); do
      grep -hE "^ *$v_=" "$@" | grep -qvE "^ *$v_=\\\$\{$v_[:-]" || echo "$v_"
    done
  }
  common_vars=$(env_vars "$pipelines_dir/common.sh")
  for f in "$pipelines_dir"/*.sh "$top_dir/scripts/main.sh"; do
    name=$(basename "$f")
    [ "$name" = common.sh ] && continue
    case "$f" in
      # and what main.sh passes on to pipelines/file-track.sh
      */scripts/*) usage="scripts/$name"
        vars="$(env_vars "$f") LIBTRACK_BUILD EXTRACT_OPTS TRACK_OPTS METRES_PER_PIXEL LINES" ;;
      *) usage="pipelines/$name"; vars="$(env_vars "$f") $common_vars" ;;
    esac
    st=0
    "$f" --help >"$d/$name.out" 2>"$d/$name.err" || st=$?
    [ "$st" -eq 0 ] || { cat "$d/$name.err"; fail "$name --help exited $st"; }
    [ -s "$d/$name.err" ] && { cat "$d/$name.err"; fail "$name --help wrote to stderr"; }
    first=$(sed -n '2s/^# //p' "$f")
    [ "$(head -n 1 "$d/$name.out")" = "$first" ] ||
      fail "$name --help: the first line is not '$first'"
    grep -q "^Usage: $usage" "$d/$name.out" || fail "$name --help: no 'Usage: $usage'"
    grep -q "^ *$usage --help" "$d/$name.out" || fail "$name --help: does not say --help"
    grep -q '^#\|gst-launch-1.0 -e \$' "$d/$name.out" &&
      fail "$name --help: more than the header comment"
    for v in $vars; do
      grep -qw "$v" "$d/$name.out" || fail "$name --help does not explain $v"
    done
    echo "$name --help: $(wc -l <"$d/$name.out") lines, explains" $vars
  done
}

# The fields of summary.json as NAME=VALUE lines (numbers to 3 decimals,
# null as null), sorted; and the same from the CSVs by awk.
json_fields() {
  "$PYTHON" -c '
import json, sys
def walk(k, v):
    if isinstance(v, dict):
        for n, x in v.items():
            walk(k + "." + n if k else n, x)
    elif isinstance(v, list):
        for x in v:
            walk(k + "." + str(x["line"]), {n: y for n, y in x.items() if n != "line"})
    elif v is None:
        print(k + "=null")
    elif isinstance(v, float):
        print("%s=%.3f" % (k, v))
    else:
        print("%s=%s" % (k, v))
walk("", json.load(open(sys.argv[1])))' "$1" | grep -v '^input=\|^truth\.' | sort
}
csv_fields() {
  awk -F, -v tracks="$2" '
    NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; head = $0; next }
    { last = $0; rows++; if (rows == 1) first = $0 }
    function f(row, name,   v) { split(row, v, ","); return v[col[name]] }
    END {
      while ((getline line < tracks) > 0) {
        split(line, t, ",")
        if (!(t[2] in ids)) { ids[t[2]] = 1; n_ids++ }
      }
      printf "frames=%d\ntracks=%d\n", rows, n_ids
      p0 = f(first, "pts"); p1 = f(last, "pts")
      if (rows >= 2 && p1 > p0) {
        fps = sprintf("%.3f", (rows - 1) / (p1 - p0))
        printf "fps=%s\nduration_s=%.3f\n", fps, p1 - p0 + (p1 - p0) / (rows - 1)
      } else
        printf "fps=null\nduration_s=null\n"
      printf "vehicles_counted=%d\nin_view_at_end=%d\n", f(last, "total"), f(last, "in_view")
      printf "flow_per_minute=%.3f\nunknown=%d\n", f(last, "flow_per_minute"), f(last, "unknown")
      split("N E S W", s, " ")
      for (o = 1; o <= 4; o++)
        for (d = 1; d <= 4; d++)
          printf "origin_destination.%s.%s=%d\n", s[o], s[d], f(last, "od_" s[o] "_" s[d])
      n = 0; w = 0
      for (k = 1; ("line" k "_pos") in col; k++) {
        pos = f(last, "line" k "_pos"); neg = f(last, "line" k "_neg")
        kmh = f(last, "line" k "_kmh")
        printf "lines.%d.pos=%d\nlines.%d.neg=%d\nlines.%d.total=%d\n", k, pos, k, neg, k, pos + neg
        if (kmh == "")
          printf "lines.%d.mean_kmh=null\n", k
        else {
          printf "lines.%d.mean_kmh=%.3f\n", k, kmh
          n += pos + neg; w += kmh * (pos + neg)
        }
      }
      if (n > 0) printf "mean_kmh=%.3f\n", w / n; else print "mean_kmh=null"
    }' "$1" | sort
}

# scripts/main.sh on the ball: summary.json holds exactly what the CSVs of
# the run say, counts.png is a PNG, the text summary and the list of
# results name them; with LINES, the lines' counts (where templatetrack
# has lines; else LINES is an error, exit 2).  Then scripts/summary.py on
# statistics with line columns (the layout templatetrack writes them in):
# every field, exactly.
run_summary() {
  gst-inspect-1.0 x264enc >/dev/null 2>&1 ||
    skip "no x264enc (gstreamer1.0-plugins-ugly)"
  d=$(work_dir summary)
  ball_clip "$d/input.mkv" 40
  # main.sh's detector is the learned one where the build has it, else the
  # colour method, saying so.
  st=0
  LIBTRACK_BUILD=$LT_BUILD_DIR OUTDIR=$d/default "$top_dir/scripts/main.sh" \
    "$d/input.mkv" >"$d/default.out" 2>"$d/default.err" || st=$?
  ok "$st" "main.sh on the ball, its default detector" "$d/default.out" "$d/default.err"
  if gst-inspect-1.0 vehicledetect >/dev/null 2>&1; then
    want="file-track.sh: detector: vehicledetect (the learned detector)"
  else
    want="file-track.sh: detector: vehicleextract (boxes: from 1/64 of the shorter side to W/3 x H/3)"
    grep -q "^main.sh: note: .* has no vehicledetect" "$d/default.err" ||
      { cat "$d/default.err"; fail "main.sh: no note that vehicledetect is missing"; }
  fi
  grep -qxF "$want" "$d/default.err" || { cat "$d/default.err"; fail "main.sh: no '$want'"; }
  echo "main.sh's default: ${want#*detector: }"
  # The summary against the CSVs, with the colour method, which finds the
  # red ball (the learned detector sees no vehicle in it).
  st=0
  DETECTOR=vehicleextract LIBTRACK_BUILD=$LT_BUILD_DIR OUTDIR=$d/out TRACK_OPTS="$BALL_TRACK_OPTS" \
    "$top_dir/scripts/main.sh" "$d/input.mkv" >"$d/main.out" 2>"$d/main.err" ||
    st=$?
  ok "$st" "main.sh on the ball" "$d/main.out" "$d/main.err"
  check_stats "$d/out/stats.csv" 40
  json_fields "$d/out/summary.json" >"$d/json.txt"
  csv_fields "$d/out/stats.csv" "$d/out/tracks.txt" >"$d/csv.txt"
  diff "$d/csv.txt" "$d/json.txt" >"$d/diff.txt" ||
    { cat "$d/diff.txt"; fail "summary.json does not agree with stats.csv and tracks.txt"; }
  grep -qx 'frames=40' "$d/json.txt" && grep -qx 'fps=30.000' "$d/json.txt" &&
    grep -qx 'tracks=1' "$d/json.txt" || { cat "$d/json.txt"; fail "summary.json: not 40 frames at 30 fps, 1 track"; }
  [ "$(head -c 8 "$d/out/counts.png" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] ||
    fail "counts.png is no PNG"
  for want in "frames:           40" "fps:              30" "tracks found:     1" \
    "  summary.json   frames, fps, vehicles counted, per line and direction," \
    "  counts.png     vehicles in view and cumulative counts over time" \
    "Results in $d/out:"; do
    grep -qxF "$want" "$d/main.out" || { cat "$d/main.out"; fail "main.sh: no '$want'"; }
  done
  echo "summary.json: $(wc -l <"$d/json.txt") fields, as the CSVs say"

  st=0
  DETECTOR=vehicleextract LIBTRACK_BUILD=$LT_BUILD_DIR OUTDIR=$d/lines LINES="0,300,640,300; 320,0,320,480" \
    TRACK_OPTS="$BALL_TRACK_OPTS" \
    "$top_dir/scripts/main.sh" "$d/input.mkv" >"$d/lines.out" 2>"$d/lines.err" ||
    st=$?
  if gst-inspect-1.0 templatetrack | grep -q '^  lines *: '; then
    ok "$st" "main.sh LINES=..." "$d/lines.out" "$d/lines.err"
    grep -qxF 'file-track.sh: lines: 0,300,640,300; 320,0,320,480' "$d/lines.err" ||
      fail "main.sh LINES: the run does not say its lines"
    json_fields "$d/lines/summary.json" >"$d/json.txt"
    csv_fields "$d/lines/stats.csv" "$d/lines/tracks.txt" >"$d/csv.txt"
    diff "$d/csv.txt" "$d/json.txt" >"$d/diff.txt" ||
      { cat "$d/diff.txt"; fail "summary.json with lines does not agree with the CSVs"; }
    grep -q '^lines\.2\.total=' "$d/json.txt" || fail "summary.json: no line 2"
    echo "main.sh LINES: two lines in summary.json, as stats.csv says"
  else
    [ "$st" -eq 2 ] || fail "main.sh LINES without templatetrack lines exited $st, not 2"
    grep -q "^file-track.sh: LINES needs templatetrack's property lines" "$d/lines.err" ||
      { cat "$d/lines.err"; fail "main.sh LINES: no message"; }
    echo "main.sh LINES: exit 2 (this templatetrack has no lines)"
  fi

  # Line columns, some speeds unknown: each field exactly.
  {
    printf 'frame,pts,in_view,total,flow_per_minute'
    for o in N E S W; do for t in N E S W; do printf ',od_%s_%s' $o $t; done; done
    printf ',unknown,line1_pos,line1_neg,line1_kmh,line2_pos,line2_neg,line2_kmh\n'
    printf '1,0.000000000,1,1,0.000,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,,0,0,\n'
    printf '2,0.040000000,2,2,1.500,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,1,0,40.5,0,0,\n'
    printf '3,0.080000000,1,3,2.250,0,1,0,0,0,0,0,0,0,0,2,0,0,0,0,0,1,3,1,40.5,0,2,20\n'
  } >"$d/lines.csv"
  printf '1,1,0,0,5,5,1,-1,-1,-1\n2,1,1,1,5,5,1,-1,-1,-1\n2,4,9,9,5,5,1,-1,-1,-1\n' >"$d/lines-tracks.txt"
  mkdir -p "$d/fixed"
  st=0
  "$PYTHON" "$top_dir/scripts/summary.py" "$d/lines.csv" "$d/lines-tracks.txt" \
    "$d/fixed" >"$d/fixed.out" 2>&1 || st=$?
  ok "$st" "summary.py on line columns" "$d/fixed.out"
  json_fields "$d/fixed/summary.json" >"$d/json.txt"
  printf '%s\n' duration_s=0.120 flow_per_minute=2.250 fps=25.000 frames=3 \
    in_view_at_end=1 lines.1.mean_kmh=40.500 lines.1.neg=1 lines.1.pos=3 \
    lines.1.total=4 lines.2.mean_kmh=20.000 lines.2.neg=2 lines.2.pos=0 \
    lines.2.total=2 mean_kmh=33.667 origin_destination.E.E=0 \
    origin_destination.E.N=0 origin_destination.E.S=0 origin_destination.E.W=0 \
    origin_destination.N.E=1 origin_destination.N.N=0 origin_destination.N.S=0 \
    origin_destination.N.W=0 origin_destination.S.E=0 origin_destination.S.N=0 \
    origin_destination.S.S=2 origin_destination.S.W=0 origin_destination.W.E=0 \
    origin_destination.W.N=0 origin_destination.W.S=0 origin_destination.W.W=0 \
    tracks=2 unknown=1 vehicles_counted=3 | sort >"$d/want.txt"
  diff "$d/want.txt" "$d/json.txt" >"$d/diff.txt" ||
    { cat "$d/diff.txt"; fail "summary.py on line columns"; }
  csv_fields "$d/lines.csv" "$d/lines-tracks.txt" | diff "$d/want.txt" - >/dev/null ||
    fail "the test's own reading of line columns is wrong"
  grep -qxF "line 1:           4 crossings (3 +, 1 -), mean 40.5 km/h" "$d/fixed.out" ||
    { cat "$d/fixed.out"; fail "summary.py: no text line for line 1"; }
  grep -qxF "origin->destination (of the vehicles that left): N->E 1, S->S 2" "$d/fixed.out" ||
    { cat "$d/fixed.out"; fail "summary.py: no origin->destination line"; }
  echo "summary.py: the line columns, exactly"

  # Not statistics: an error naming the file.
  st=0
  "$PYTHON" "$top_dir/scripts/summary.py" "$d/lines-tracks.txt" \
    "$d/lines-tracks.txt" "$d/fixed" >"$d/bad.out" 2>&1 || st=$?
  [ "$st" -eq 1 ] || fail "summary.py on a tracks file exited $st, not 1"
  grep -qF "summary.py: $d/lines-tracks.txt has no column frame" "$d/bad.out" ||
    { cat "$d/bad.out"; fail "summary.py: no message naming the file"; }
}

run_rtp() {
  gst-inspect-1.0 x264enc >/dev/null 2>&1 ||
    skip "no x264enc (gstreamer1.0-plugins-ugly)"
  gst-inspect-1.0 avdec_h264 >/dev/null 2>&1 ||
    skip "no avdec_h264 (gstreamer1.0-libav)"
  d=$(work_dir rtp)
  st=0
  port=$(free_udp_port)
  # The ground station, stopped with an interrupt (gst-launch-1.0 -e ends
  # it with end-of-stream) once the drone is done; each frame it shows
  # goes to a file of 320 x 240 grey frames.
  PORT=$port \
    SINK="video/x-raw,format=GRAY8 ! filesink location=$d/received.grey" \
    "$pipelines_dir/rtp-ground.sh" >"$d/ground.log" 2>&1 &
  ground=$!
  trap 'kill $ground 2>/dev/null || true' EXIT
  wait_for "$d/ground.log" "Setting pipeline to PLAYING" 20 ||
    { cat "$d/ground.log"; fail "the ground side did not start"; }
  SRC=$(ball_src 60 30 320 240) PORT=$port TRACKS=$d/tracks.txt \
    TRACK_OPTS="targets=160,120 $BALL_TRACK_OPTS" \
    "$pipelines_dir/rtp-drone.sh" >"$d/drone.log" 2>&1 || st=$?
  ok "$st" rtp-drone.sh "$d/drone.log"
  # What is in flight arrives within the jitter buffer's 100 ms.
  sleep 1
  kill -INT $ground
  st=0
  wait $ground || st=$?
  trap - EXIT
  ok "$st" rtp-ground.sh "$d/ground.log"
  check_nonempty "$d/tracks.txt" "$d/received.grey"
  check_tracks "$d/tracks.txt" >/dev/null
  # On board, the ball is tracked until it nears the bottom edge, within
  # 2 px: since issue 11 the designated track takes the box vehicleextract
  # detects on it (its centre within a pixel of the ball's, plus the
  # rounding of the box to whole pixels), where it was the template's.
  check_follows_ball "$d/tracks.txt" 1 1 25 0 2 320 240 ||
    fail "on board, track 1 lost the ball"
  n=$(($(file_size "$d/received.grey") / (320 * 240)))
  [ "$n" -eq 60 ] || fail "the ground side received $n frames, expected 60"
  echo "the ground side received all 60 frames on 127.0.0.1:$port"
}

run_element_examples() {
  elements="vehicleextract templatetrack pantiltsink vehicledetect"
  # trackpublish is built only where libmosquitto and json-glib are.
  if gst-inspect-1.0 trackpublish >/dev/null 2>&1; then
    elements="$elements trackpublish"
  else
    echo "trackpublish: not built (no libmosquitto or json-glib), skipped"
  fi
  for e in $elements; do
    # vehicledetect: only in a plugin built with OpenCV's dnn module, and
    # with the project's model beside it.
    if [ "$e" = vehicledetect ]; then
      if ! gst-inspect-1.0 vehicledetect >/dev/null 2>&1; then
        echo "vehicledetect: not in this plugin (no OpenCV dnn): skipped"
        continue
      fi
      if [ ! -f "${GST_PLUGIN_PATH%%:*}/vehicles.onnx" ]; then
        echo "vehicledetect: no vehicles.onnx beside the plugin: skipped"
        continue
      fi
    fi
    d=$(work_dir "element-examples/$e")
    st=0
    (cd "$d" && SINK=fakesink NUM_BUFFERS=30 \
      "$pipelines_dir/element-examples.sh" "$e" >log 2>&1) || st=$?
    ok "$st" "element-examples.sh $e" "$d/log"
    case "$e" in
      vehicleextract)
        n=$(grep -c '(element): vehicleextract, frame=' "$d/log" || true)
        [ "$n" -eq 30 ] || fail "$e: $n vehicleextract messages, expected 30" ;;
      templatetrack)
        check_nonempty "$d/tracks.txt" "$d/stats.csv"
        check_tracks "$d/tracks.txt" >/dev/null
        check_stats "$d/stats.csv" 30 ;;
      pantiltsink)
        check_nonempty "$d/pantilt.csv" ;;
      vehicledetect)
        # Frames 1, 6, ... 26 of 30.
        n=$(grep -c '(element): vehicledetect, frame=' "$d/log" || true)
        [ "$n" -eq 6 ] || fail "$e: $n vehicledetect messages, expected 6" ;;
      trackpublish)
        # num-buffers=100 in the line wins; one JSON object per frame.
        n=$(grep -c '^{"frame":' "$d/tracks.jsonl" || true)
        [ "$n" -eq 100 ] || fail "$e: $n JSON lines, expected 100" ;;
    esac
    echo "$e: the example launch line runs"
  done
}

run_coverage() {
  for f in "$pipelines_dir"/*.sh; do
    name=$(basename "$f" .sh)
    [ "$name" = common ] && continue
    [ -x "$f" ] || fail "pipelines/$name.sh is not executable"
    head -n 1 "$f" | grep -q '^#!/bin/sh' || fail "pipelines/$name.sh: no #!/bin/sh"
    sed -n 2p "$f" | grep -q '^# ' || fail "pipelines/$name.sh: no header comment"
    grep -q 'gst-launch-1.0\|^launch ' "$f" || fail "pipelines/$name.sh runs no pipeline"
    [ -n "$(case_of "$name")" ] ||
      fail "pipelines/$name.sh is not run by any test (tests/pipelines/run-pipeline.sh)"
    echo "pipelines/$name.sh: run by case $(case_of "$name")"
  done
  # Each element's example launch line, word for word, in pipelines/.
  for c in "$top_dir"/gst-plugin/gst*.c; do
    line=$(awk '/Example launch line/ { ex = 1 } ex && /^ \* gst-launch-1.0 / {
      sub(/^ \* /, ""); print; exit }' "$c")
    [ -n "$line" ] || continue
    grep -qF "'$line'" "$pipelines_dir"/*.sh ||
      fail "$(basename "$c")'s example launch line is not in pipelines/: $line"
    echo "$(basename "$c"): its example launch line is in pipelines/"
  done
}

case "${1:-}" in
  camera-track) run_camera_track ;;
  camera-pantilt) run_camera_pantilt ;;
  file-track) run_file_track ;;
  file-track-failures) run_file_track_failures ;;
  messages) run_messages ;;
  rtp) run_rtp ;;
  element-examples) run_element_examples ;;
  coverage) run_coverage ;;
  help) run_help ;;
  summary) run_summary ;;
  *) echo "usage: $0 CASE" >&2; exit 2 ;;
esac
echo "PASS: $1"
