#!/bin/sh
# The example launch line that ends each element's documentation
# (gst-inspect-1.0 and the doc blocks in gst-plugin/), runnable as it is
# written there, on videotestsrc's moving ball (no camera needed):
#   vehicleextract  the extraction's mask in place of the picture, and the
#                   per-frame "vehicleextract" messages (gst-launch -m);
#   templatetrack   the ball found and tracked, drawn, with the tracks and
#                   statistics files tracks.txt and stats.csv;
#   pantiltsink     a dry run of the pan-tilt head following the ball,
#                   every command in pantilt.csv;
#   vehicledetect   the learned detector on one frame in five at 960x540,
#                   its "vehicledetect" messages (gst-launch -m), and
#                   templatetrack carrying the tracks in between (where
#                   the plugin was built with OpenCV's dnn module);
#   trackpublish    each frame's tracks as one JSON message, here to the
#                   file tracks.jsonl (no broker needed).
# The files are written to the current directory.
#
# Usage: pipelines/element-examples.sh vehicleextract|templatetrack|pantiltsink|vehicledetect|trackpublish
#        pipelines/element-examples.sh --help   (this text)
# Environment (and pipelines/common.sh's):
#   SINK         instead of autovideosink, e.g. fakesink
#   NUM_BUFFERS  frames to play (default: without end, or as written)
set -eu
. "$(dirname "$0")/common.sh"

# Kept word for word as in the doc blocks; a test checks that they agree.
case "${1:-}" in
  vehicleextract)
    line='gst-launch-1.0 -m videotestsrc pattern=ball foreground-color=0xffff2020 background-color=0xff808080 ! video/x-raw,format=RGB,width=640,height=480 ! vehicleextract min-width=8 min-height=8 show=mask post-messages=true ! videoconvert ! autovideosink'
    ;;
  templatetrack)
    line='gst-launch-1.0 videotestsrc pattern=ball foreground-color=0xffff2020 background-color=0xff808080 ! video/x-raw,format=RGB,width=640,height=480 ! vehicleextract min-width=8 min-height=8 ! templatetrack draw=true tracks-location=tracks.txt stats-location=stats.csv lines="320,0,320,479" metres-per-pixel=0.05 ! videoconvert ! autovideosink'
    ;;
  pantiltsink)
    line='gst-launch-1.0 videotestsrc pattern=ball foreground-color=0xffff2020 background-color=0xff808080 num-buffers=250 ! video/x-raw,format=RGB,width=640,height=480 ! vehicleextract min-width=8 min-height=8 ! templatetrack ! pantiltsink device=dry-run log-location=pantilt.csv'
    ;;
  vehicledetect)
    line='gst-launch-1.0 -m videotestsrc pattern=ball ! video/x-raw,format=RGB,width=960,height=540 ! vehicledetect interval=4 post-messages=true ! templatetrack draw=true ! videoconvert ! autovideosink'
    ;;
  trackpublish)
    line='gst-launch-1.0 videotestsrc pattern=ball foreground-color=0xffff2020 background-color=0xff808080 num-buffers=100 ! video/x-raw,format=RGB,width=640,height=480 ! vehicleextract min-width=8 min-height=8 ! templatetrack ! trackpublish location=tracks.jsonl ! fakesink'
    ;;
  *)
    echo "usage: $(basename "$0") vehicleextract|templatetrack|pantiltsink|vehicledetect|trackpublish" >&2
    exit 2
    ;;
esac
need_elements "$1"

# The overrides, as words replaced in the line.  A num-buffers written in
# the line comes after the inserted one, and wins.
# shellcheck disable=SC2086
set -- $line
shift
out=""
for word in "$@"; do
  case "$word" in
    autovideosink) [ -n "${SINK:-}" ] && word=$SINK ;;
    videotestsrc) [ -n "${NUM_BUFFERS:-}" ] && word="videotestsrc num-buffers=$NUM_BUFFERS" ;;
  esac
  out="$out $word"
done
# shellcheck disable=SC2086
launch $out
