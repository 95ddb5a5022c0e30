# Sourced by the pipeline tests: results, a test source whose motion is
# known, and checks of the files the pipelines write.
#
# The test source is videotestsrc's ball (pattern=ball, motion wavy,
# animation by frame count): a disc of radius 20, here saturated red on
# grey, whose centre at its frame t (from 0) of a W x H picture is
#   x = 20 + (0.5 + 0.5 sin(2 pi t / 200)) (W - 40)
#   y = 20 + (0.5 + 0.5 sin(2 pi sqrt(2) t / 200)) (H - 40)
# (t = 0: the centre of the picture).  A template of 48 pixels holds the
# whole disc and some grey around it, so a track follows the centre to
# within a pixel; a smaller one could slide inside the uniform disc.

tests_dir=$(cd "$(dirname "$0")" && pwd)
top_dir=$(cd "$tests_dir/../.." && pwd)
pipelines_dir=$top_dir/pipelines

# Under -Db_sanitize=address (LT_TEST_PRELOAD names ASan's runtime): the
# programs that load the plugin, gst-launch-1.0, gst-inspect-1.0,
# gst-discoverer-1.0 (pipelines/file-track.sh) and python3, get the runtime
# first through wrappers put first in PATH; the
# other programs (sh, awk, Xvfb ...) run as they are.
PYTHON=/usr/bin/python3
if [ -n "${LT_TEST_PRELOAD:-}" ]; then
  wrap_dir=${LT_PIPELINE_TEST_DIR:-${TMPDIR:-/tmp}}/preload-bin
  mkdir -p "$wrap_dir"
  for prog in /usr/bin/gst-launch-1.0 /usr/bin/gst-inspect-1.0 \
    /usr/bin/gst-discoverer-1.0 /usr/bin/python3; do
    [ -x "$prog" ] || continue
    # Tests run at once write the same wrappers: each appears whole.
    w=$wrap_dir/$(basename "$prog")
    printf '#!/bin/sh\nLD_PRELOAD=%s exec %s "$@"\n' "$LT_TEST_PRELOAD" \
      "$prog" >"$w.$$"
    chmod +x "$w.$$"
    mv "$w.$$" "$w"
  done
  PATH=$wrap_dir:$PATH
  PYTHON=$wrap_dir/python3
  export PATH
fi

BALL_COLOURS="foreground-color=0xffff2020 background-color=0xff808080"
BALL_TRACK_OPTS="template-size=48 search-size=96"

fail() {
  echo "FAIL: $*"
  exit 1
}

skip() {
  echo "SKIP: $*"
  exit 77
}

# ok STATUS WHAT LOG...: fails, showing the logs, unless STATUS is 0.
ok() {
  st_=$1
  what_=$2
  shift 2
  if [ "$st_" -ne 0 ]; then
    cat "$@"
    fail "$what_ exited $st_"
  fi
}

# A directory of its own for each test, in the build directory.
work_dir() {
  d=${LT_PIPELINE_TEST_DIR:-${TMPDIR:-/tmp}}/$1
  rm -rf "$d"
  mkdir -p "$d"
  echo "$d"
}

# ball_src FRAMES [FPS [WIDTH HEIGHT]]: a SRC fragment of the ball, RGB.
ball_src() {
  echo "videotestsrc pattern=ball $BALL_COLOURS num-buffers=$1 !" \
    "video/x-raw,format=RGB,width=${3:-640},height=${4:-480},framerate=${2:-30}/1"
}

# The size of a file in bytes (0 if it is missing).
file_size() {
  if [ -f "$1" ]; then wc -c <"$1" | tr -d ' '; else echo 0; fi
}

# check_nonempty FILE...: each exists and is not empty.
check_nonempty() {
  for f in "$@"; do
    [ "$(file_size "$f")" -gt 0 ] || fail "$f is missing or empty"
  done
}

# check_tracks FILE: every line is a MOTChallenge record as templatetrack
# writes it, frame,id,left,top,width,height,score,-1,-1,-1, frames from 1
# in order, ids from 1, no id twice in a frame.  Prints "LINES IDS".
check_tracks() {
  awk -F, '
    function bad(why) {
      printf "%s:%d: %s: %s\n", FILENAME, NR, why, $0
      err = 1
      exit 1
    }
    NF != 10 { bad("not 10 fields") }
    $1 !~ /^[1-9][0-9]*$/ || $2 !~ /^[1-9][0-9]*$/ { bad("frame or id") }
    $3 !~ /^-?[0-9]+$/ || $4 !~ /^-?[0-9]+$/ { bad("left or top") }
    $5 !~ /^[1-9][0-9]*$/ || $6 !~ /^[1-9][0-9]*$/ { bad("width or height") }
    $7 !~ /^[0-9]+(\.[0-9]+)?$/ { bad("score") }
    $8 != "-1" || $9 != "-1" || $10 != "-1" { bad("the last three are not -1") }
    $1 + 0 < last { bad("frame before the previous one") }
    ($1 SUBSEP $2) in seen { bad("the same id twice in a frame") }
    {
      last = $1 + 0
      seen[$1, $2] = 1
      if (!($2 in ids)) { ids[$2] = 1; n_ids++ }
    }
    END { if (!err) print NR, n_ids + 0 }
  ' "$1" || fail "$1: malformed tracks"
}

# check_follows TRACKS ID FIRST LAST STILL START TOL TRUTH [TRUTH_ID]:
# track ID is in every frame FIRST..LAST of TRACKS and its centre (the
# box's) is within TOL pixels of the truth's, where the source showed
# frame START of the truth for its first STILL frames and went on from
# there (frame f > STILL shows START + f - STILL - 1).  TRUTH is either
# "ball:W:H" (the formula above, frame t + 1 showing t) or a scenegen truth
# file (frame,id,left,top,width,height,visible,cx,cy,colour) whose vehicle
# TRUTH_ID is followed.  Prints the largest error and how far the vehicle
# went.
check_follows() {
  truth_file=/dev/null
  case "$8" in ball:*) ;; *) truth_file=$8 ;; esac
  awk -F, -v id="$2" -v first="$3" -v last="$4" -v still="$5" \
    -v start="$6" -v tol="$7" -v truth="$8" -v truth_id="${9:-1}" '
    BEGIN {
      pi = atan2(0, -1)
      ball = truth ~ /^ball:/
      if (ball) {
        split(truth, b, ":")
        w = b[2]
        h = b[3]
      }
    }
    FILENAME != ARGV[2] {
      if ($2 == truth_id) { tx[$1] = $8; ty[$1] = $9 }
      next
    }
    $2 == id {
      f = $1 + 0
      if (f < first || f > last)
        next
      g = f <= still ? start : start + f - still - 1
      if (ball) {
        t = g - 1
        x = 20 + (0.5 + 0.5 * sin(2 * pi * t / 200)) * (w - 40)
        y = 20 + (0.5 + 0.5 * sin(2 * pi * sqrt(2) * t / 200)) * (h - 40)
      } else if (g in tx) {
        x = tx[g]
        y = ty[g]
      } else {
        printf "frame %d: no vehicle %d in the truth for its frame %d\n",
          f, truth_id, g
        failed = 1
        exit 1
      }
      cx = $3 + $5 / 2
      cy = $4 + $6 / 2
      e = sqrt((cx - x) ^ 2 + (cy - y) ^ 2)
      if (e > worst) worst = e
      if (e > tol) {
        printf "frame %d: track %d at (%g, %g), the vehicle at (%.1f, %.1f)\n",
          f, id, cx, cy, x, y
        failed = 1
        exit 1
      }
      if (n == 0) { x0 = x; y0 = y }
      d = sqrt((x - x0) ^ 2 + (y - y0) ^ 2)
      if (d > travel) travel = d
      n++
    }
    END {
      if (failed)
        exit 1
      if (n != last - first + 1) {
        printf "track %d is in %d of the frames %d..%d\n", id, n, first, last
        exit 1
      }
      printf "largest error %.2f px, the vehicle went up to %.0f px away\n",
        worst, travel
    }
  ' "$truth_file" "$1"
}

# check_follows_ball TRACKS ID FIRST LAST STILL TOL [W H]: as check_follows,
# against the ball, which stood still at t = 0 for the first STILL frames.
check_follows_ball() {
  check_follows "$1" "$2" "$3" "$4" "$5" 1 "$6" "ball:${7:-640}:${8:-480}"
}

# check_follows_truth TRACKS ID FIRST LAST STILL START TRUTH TRUTH_ID TOL
check_follows_truth() {
  check_follows "$1" "$2" "$3" "$4" "$5" "$6" "$9" "$7" "$8"
}

# check_stats FILE ROWS: the header templatetrack writes and ROWS rows.
check_stats() {
  head -n 1 "$1" | grep -q '^frame,pts,in_view,total,' ||
    fail "$1: no frame,pts,in_view,total header"
  rows=$(($(wc -l <"$1") - 1))
  [ "$rows" -eq "$2" ] || fail "$1: $rows rows, expected $2"
}

# The frames of a video file, decoded: its GRAY8 WIDTH x HEIGHT size.
count_frames() {
  gst-launch-1.0 -q filesrc location="$1" ! decodebin ! videoconvert ! \
    "video/x-raw,format=GRAY8,width=$2,height=$3" ! \
    filesink location="$1.grey" >/dev/null 2>&1 || fail "cannot decode $1"
  n=$(($(file_size "$1.grey") / ($2 * $3)))
  rm -f "$1.grey"
  echo "$n"
}

# A free UDP port on the loopback interface.
free_udp_port() {
  /usr/bin/python3 -c 'import socket
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
s.bind(("127.0.0.1", 0))
print(s.getsockname()[1])'
}

# wait_for FILE PATTERN SECONDS: until FILE holds a line matching PATTERN.
wait_for() {
  i=0
  while ! grep -q "$2" "$1" 2>/dev/null; do
    i=$((i + 1))
    [ "$i" -le $(($3 * 10)) ] || return 1
    sleep 0.1
  done
}
