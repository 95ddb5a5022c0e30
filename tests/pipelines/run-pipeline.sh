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
  # On board, the ball is tracked until it nears the bottom edge.
  check_follows_ball "$d/tracks.txt" 1 1 25 0 1 320 240 ||
    fail "on board, track 1 lost the ball"
  n=$(($(file_size "$d/received.grey") / (320 * 240)))
  [ "$n" -eq 60 ] || fail "the ground side received $n frames, expected 60"
  echo "the ground side received all 60 frames on 127.0.0.1:$port"
}

run_element_examples() {
  elements="vehicleextract templatetrack pantiltsink"
  # trackpublish is built only where libmosquitto and json-glib are.
  if gst-inspect-1.0 trackpublish >/dev/null 2>&1; then
    elements="$elements trackpublish"
  else
    echo "trackpublish: not built (no libmosquitto or json-glib), skipped"
  fi
  for e in $elements; do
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
  rtp) run_rtp ;;
  element-examples) run_element_examples ;;
  coverage) run_coverage ;;
  *) echo "usage: $0 CASE" >&2; exit 2 ;;
esac
echo "PASS: $1"
