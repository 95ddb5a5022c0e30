#!/bin/sh
# Runs an example application (examples/track-app, examples/track-app.py)
# on 30 frames of the ball and checks what it prints: the target added by
# signal as track 1 at the centre, then one line per frame, 1 to 30, with
# track 1 on the ball to within a pixel.  With a second command, both
# print exactly the same.
#
# Usage: run-example.sh NAME COMMAND [OTHER_COMMAND]
# Exit status: 0 pass, 1 fail, 77 skip (Python without GStreamer's gi).
set -eu
. "$(dirname "$0")/lib.sh"

name=$1
cmd=$2
other=${3:-}
d=$(work_dir "example-$name")

case "$cmd" in
  *.py)
    /usr/bin/python3 -c 'import gi; gi.require_version("Gst", "1.0")
from gi.repository import Gst' 2>/dev/null ||
      skip "/usr/bin/python3 has no GStreamer gi bindings (Debian package python3-gst-1.0)"
    ;;
esac

# The Python one through /usr/bin/python3 (or its wrapper, see lib.sh).
run=""
case "$cmd" in *.py) run=$PYTHON ;; esac
st=0
$run "$cmd" --frames 30 >"$d/out" 2>"$d/err" || st=$?
ok "$st" "$name" "$d/out" "$d/err"

sed -n 1p "$d/out" | grep -qx 'add-target (320, 240): track 1' ||
  fail "the first line is not 'add-target (320, 240): track 1'"
# "frame N at T s: I in view, N in total; track 1 at (X, Y) score S", as
# MOTChallenge boxes for check_follows_ball.
sed -n '2,$p' "$d/out" | awk -v out="$d/tracks.txt" '
  {
    if (!match($0, /^frame [0-9]+ at [0-9.]+ s: [0-9]+ in view, [0-9]+ in total/)) {
      print "not a frame line: " $0
      exit 1
    }
    if ($2 != NR) {
      print "frame " $2 " on line " NR + 1
      exit 1
    }
    if (!match($0, /; track 1 at \([0-9]+, [0-9]+\)/)) {
      print "no track 1 on frame " $2 ": " $0
      exit 1
    }
    split(substr($0, RSTART + 14, RLENGTH - 15), xy, ", ")
    printf "%d,1,%d,%d,48,48,0,-1,-1,-1\n", $2, xy[1] - 24, xy[2] - 24 >out
  }
  END { if (NR != 30) { print NR " frame lines, expected 30"; exit 1 } }
' || fail "$name's output"
check_follows_ball "$d/tracks.txt" 1 1 30 0 1 || fail "track 1 lost the ball"

if [ -n "$other" ]; then
  st=0
  "$other" --frames 30 >"$d/other" 2>"$d/other-err" || st=$?
  ok "$st" "$other" "$d/other" "$d/other-err"
  cmp -s "$d/out" "$d/other" || {
    diff "$d/out" "$d/other" | head -n 10
    fail "$name and $(basename "$other") print different lines"
  }
  echo "$(basename "$other") prints the same lines"
fi
echo "PASS: $name"
