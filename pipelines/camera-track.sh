#!/bin/sh
# Pipeline 1, camera -> tracking -> display: a V4L2 camera's video through
# vehicleextract (vehicles found by their colour become targets) and
# templatetrack, which draws each track's box, id and trail into the
# picture.  Click to track: a left click in the window adds a target at
# that point, a right click removes the nearest one.
#
#   v4l2src -> videoconvert -> vehicleextract -> templatetrack draw=true
#     -> videoconvert -> autovideosink
#
# Usage: pipelines/camera-track.sh
#        pipelines/camera-track.sh --help    (this text)
# Environment (and pipelines/common.sh's):
#   CAMERA   the V4L2 device (default /dev/video0)
#   SRC      the whole source instead (default "v4l2src device=$CAMERA";
#            a camera that only sends MJPEG at the size wanted:
#            SRC="v4l2src ! image/jpeg,width=1280,height=720 ! jpegdec")
#   SINK     the display (default autovideosink)
#   TRACKS   a MOTChallenge tracks file to write (default none)
#   STATS    a statistics CSV file to write (default none)
# Without a camera:
#   SRC="videotestsrc pattern=ball foreground-color=0xffff2020
#     background-color=0xff808080" pipelines/camera-track.sh
set -eu
. "$(dirname "$0")/common.sh"
need_elements templatetrack
shared_settings
need_elements "$DETECTOR"

CAMERA=${CAMERA:-/dev/video0}
SRC=${SRC:-v4l2src device=$CAMERA}
SINK=${SINK:-autovideosink}

set -- templatetrack draw=true
[ -n "${TRACKS:-}" ] && set -- "$@" tracks-location="$TRACKS"
[ -n "${STATS:-}" ] && set -- "$@" stats-location="$STATS"
# shellcheck disable=SC2086
set -- $SRC ! videoconvert ! "$DETECTOR" $DETECT_ARGS ! \
  "$@" $TRACK_ARGS ! videoconvert ! $SINK
print_settings
launch "$@"
