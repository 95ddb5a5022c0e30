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
  check_follows_ball "$d/tracks.txt" 1 1 30 0 1 || fail "track 1 lost the ball"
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
  # vehicleextract finds the ball (40 pixels, under the default W/10).
  PROGRESS=1 FRAMES=60 EXTRACT_OPTS="min-width=16 min-height=16" \
    TRACK_OPTS="$BALL_TRACK_OPTS" \
    "$pipelines_dir/file-track.sh" "$d/input.mkv" "$d/out" \
    >"$d/log" 2>"$d/err" || st=$?
  ok "$st" file-track.sh "$d/log" "$d/err"
  cat "$d/log"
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
# and DIR holds nothing else but pipeline.log (no temporary file is left).
same_files() {
  for n in annotated.mkv tracks.txt stats.csv; do
    cmp -s "$1/$n" "$2/$n" || fail "$1/$n is not as it was"
  done
  left=$(ls -A "$1" | grep -vx 'annotated.mkv\|tracks.txt\|stats.csv\|pipeline.log' || true)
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
  PROGRESS=1 FRAMES=30 EXTRACT_OPTS="min-width=16 min-height=16" \
    TRACK_OPTS="$BALL_TRACK_OPTS" \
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
  same_files "$d/out" "$d"
  # The limits themselves are in range.
  st=0
  TRACK_OPTS="alpha=1 max-targets=4096 template-size=48" \
    EXTRACT_OPTS="saturation-threshold=0 min-width=16 min-height=16" \
    "$pipelines_dir/file-track.sh" "$d/input.mkv" "$d/limits" >"$d/limits.log" 2>&1 || st=$?
  ok "$st" "file-track.sh with the range's limits" "$d/limits.log"
  echo "the limits of each range are accepted"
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
  *) echo "usage: $0 CASE" >&2; exit 2 ;;
esac
echo "PASS: $1"
