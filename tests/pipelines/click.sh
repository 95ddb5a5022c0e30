#!/bin/sh
# The click, for real, as a user makes it: pipelines/camera-track.sh shows
# an aerial clip of a red car driving across the view (tools/scenegen's
# "single" scenario) in an ximagesink window of an Xvfb display, at its
# native 640x480; xdotool finds the window and left-clicks on the car; the
# X server sends the button press to ximagesink, which sends it upstream as
# a navigation event, and templatetrack adds a target there.  The test then
# reads the tracks file: the new track starts at the click and follows the
# car along the path scenegen's truth gives, within a few pixels, every
# frame to the end.  A second left click, off the road, adds a second
# target, and a right click next to it removes that one, the nearest.
#
# The car stands still for the first STILL frames (one frame of the clip,
# frozen), then drives on; at 10 frames a second that leaves STILL / 10
# seconds for the window to appear and the click to land.  The camera is
# steady (no gusts, drift, rotation, zoom or lighting changes): what is
# tested is the click's way to the tracker, not the tracker.
#
# Usage: click.sh SCENEGEN
# Exit status: 0 pass, 1 fail, 77 skip (no Xvfb, xdotool or ximagesink).
set -eu
. "$(dirname "$0")/lib.sh"

scenegen=$1
STILL=50
MOVING=60
FPS=10
W=640
H=480
# The frame of the clip that stands still: the first with the car wholly
# in view and at least START_X pixels in.
START_X=120
OTHER_X=100
OTHER_Y=100
TOL=3

command -v Xvfb >/dev/null 2>&1 || skip "no Xvfb (Debian package xvfb)"
command -v xdotool >/dev/null 2>&1 || skip "no xdotool (Debian package xdotool)"
gst-inspect-1.0 ximagesink >/dev/null 2>&1 ||
  skip "no ximagesink (Debian package gstreamer1.0-x)"

d=$(work_dir click)
xvfb=""
pipeline=""
cleanup() {
  if [ -n "$pipeline" ]; then kill "$pipeline" 2>/dev/null || true; fi
  if [ -n "$xvfb" ]; then kill "$xvfb" 2>/dev/null || true; fi
  rm -f "$d/clip.rgb" "$d/still.rgb" "$d/moving.rgb"
}
trap cleanup EXIT

# The clip, raw RGB, and its truth; the car (id 1) crosses the centre at
# the middle frame, 4.7 pixels a frame at 30 frames a second.
"$scenegen" --scenario single --width $W --height $H --frames 120 --fps 30 \
  --jitter 0 --drift 0 --rotation 0 --zoom 0 --lighting 0 \
  --video "$d/clip.rgb" --truth "$d/truth.txt" >"$d/scenegen.log" 2>&1 ||
  { cat "$d/scenegen.log"; fail "scenegen failed"; }
start=$(awk -F, -v x=$START_X '$2 == 1 && $7 == 1 && $8 >= x { print $1; exit }' \
  "$d/truth.txt")
[ -n "$start" ] || fail "the car never reaches x = $START_X in the clip"
end=$((start + MOVING - 1))
awk -F, -v f=$end '$2 == 1 && $1 == f && $7 == 1' "$d/truth.txt" | grep -q . ||
  fail "the car is not wholly in view on frame $end of the clip"
# Where the car is on the frame that stands still: the click goes there.
set -- $(awk -F, -v f="$start" '$2 == 1 && $1 == f {
  printf "%d %d\n", int($8 + 0.5), int($9 + 0.5) }' "$d/truth.txt")
CLICK_X=$1
CLICK_Y=$2
frame_bytes=$((W * H * 3))
dd if="$d/clip.rgb" of="$d/still.rgb" bs=$frame_bytes skip=$((start - 1)) \
  count=1 status=none
dd if="$d/clip.rgb" of="$d/moving.rgb" bs=$frame_bytes skip=$((start - 1)) \
  count=$MOVING status=none
rm -f "$d/clip.rgb"

# A display of our own: Xvfb picks a free number and writes it to fd 3
# once it accepts clients.
Xvfb -displayfd 3 -screen 0 1024x768x24 -nolisten tcp 3>"$d/display" \
  >"$d/xvfb.log" 2>&1 &
xvfb=$!
wait_for "$d/display" '^[0-9]' 20 ||
  { cat "$d/xvfb.log"; fail "Xvfb did not start"; }
DISPLAY=:$(cat "$d/display")
export DISPLAY
echo "Xvfb on $DISPLAY; clip frames $start..$end, the car at ($CLICK_X, $CLICK_Y) on the first"

caps="video/x-raw,format=RGB,width=$W,height=$H,framerate=$FPS/1"
raw="rawvideoparse format=rgb width=$W height=$H framerate=$FPS/1"
src="filesrc location=$d/still.rgb ! $raw ! imagefreeze num-buffers=$STILL !"
src="$src $caps ! c. filesrc location=$d/moving.rgb ! $raw ! c. concat name=c"
# mode=manual: the clicks are the only way in for a target.
SRC=$src SINK=ximagesink TRACKS=$d/tracks.txt TRACK_OPTS="mode=manual" \
  "$pipelines_dir/camera-track.sh" >"$d/log" 2>&1 &
pipeline=$!

wid=$(timeout 20 xdotool search --sync --onlyvisible --class GStreamer | head -n 1)
[ -n "$wid" ] || { cat "$d/log"; fail "no video window appeared"; }
xdotool mousemove --sync --window "$wid" "$CLICK_X" "$CLICK_Y" click 1
echo "window $wid: left click at ($CLICK_X, $CLICK_Y), on the car"
# And, while the car still stands, a second target off the road, and a
# right click next to it, half a second later, that removes it (the
# nearest) and leaves the car's.
sleep 0.5
xdotool mousemove --sync --window "$wid" $OTHER_X $OTHER_Y click 1
echo "window $wid: left click at ($OTHER_X, $OTHER_Y), off the road"
sleep 0.5
xdotool mousemove --sync --window "$wid" $((OTHER_X + 10)) $((OTHER_Y + 10)) click 3
echo "window $wid: right click at ($((OTHER_X + 10)), $((OTHER_Y + 10)))"

st=0
wait "$pipeline" || st=$?
pipeline=""
ok "$st" camera-track.sh "$d/log"

check_nonempty "$d/tracks.txt"
set -- $(check_tracks "$d/tracks.txt")
[ "$2" -eq 2 ] || fail "$2 tracks, expected 2 (the left clicks')"
last=$((STILL + MOVING))

# first_frame ID: the frame of the track's first line; at_click ID X Y:
# its first position is the click's.
first_frame() {
  awk -F, -v id="$1" '$2 == id { print $1; exit }' "$d/tracks.txt"
}
at_click() {
  awk -F, -v id="$1" -v x="$2" -v y="$3" '$2 == id {
    if ($3 + $5 / 2 != x || $4 + $6 / 2 != y) {
      printf "track %d started at (%g, %g), not at the click (%d, %d)\n",
        id, $3 + $5 / 2, $4 + $6 / 2, x, y
      exit 1
    }
    exit
  }' "$d/tracks.txt"
}

# Track 1: from the click on the car to the end, with the car.
first=$(first_frame 1)
echo "track 1 appeared on frame $first of $last"
[ "$first" -le "$STILL" ] ||
  fail "the click landed on frame $first, after the car began to move (frame $((STILL + 1)))"
at_click 1 "$CLICK_X" "$CLICK_Y" || fail "track 1 is not at the click"
check_follows_truth "$d/tracks.txt" 1 "$first" "$last" "$STILL" "$start" \
  "$d/truth.txt" 1 "$TOL" || fail "track 1 does not follow the car"

# Track 2: from the second left click until the right click removed it.
first2=$(first_frame 2)
at_click 2 $OTHER_X $OTHER_Y || fail "track 2 is not at the click"
last2=$(awk -F, '$2 == 2 { f = $1 } END { print f }' "$d/tracks.txt")
n2=$(awk -F, '$2 == 2' "$d/tracks.txt" | wc -l)
echo "track 2 from frame $first2 to $last2"
[ "$n2" -eq $((last2 - first2 + 1)) ] || fail "track 2 has gaps"
[ "$last2" -lt "$STILL" ] || fail "the right click did not remove track 2"
echo "PASS: click"
