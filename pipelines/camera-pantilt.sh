#!/bin/sh
# Pipeline 3, camera -> tracking -> display and pan-tilt head: as pipeline 1
# (vehicleextract and templatetrack, click to track), and a tee that also
# feeds pantiltsink, which steps the camera's servos to keep the oldest
# track (or TARGET_ID) inside the dead band at the image centre.
#
#   v4l2src -> videoconvert -> vehicleextract -> templatetrack draw=true
#     -> tee -> queue -> videoconvert -> autovideosink
#            -> queue -> pantiltsink device=usb
#
# Usage: pipelines/camera-pantilt.sh
#        pipelines/camera-pantilt.sh --help  (this text)
# Environment (and pipelines/common.sh's):
#   CAMERA        the V4L2 device (default /dev/video0)
#   SRC           the whole source instead (default "v4l2src device=$CAMERA")
#   SINK          the display (default autovideosink)
#   DEVICE        the servo controller: usb (default: the first Pololu
#                 Maestro on USB), usb:SERIAL, maestro:/dev/ttyACM0,
#                 ssc32:/dev/ttyUSB0, or dry-run (sends nothing)
#   TARGET_ID     the track to follow (default -1, the oldest)
#   LOG           a CSV of every servo command sent (default none)
#   PANTILT_OPTS  extra pantiltsink properties, e.g. "step=2 deadband=40"
#   TRACKS        a MOTChallenge tracks file to write (default none)
# A rehearsal without camera nor servos:
#   SRC="videotestsrc pattern=ball foreground-color=0xffff2020
#     background-color=0xff808080" DEVICE=dry-run LOG=servo.csv
#     pipelines/camera-pantilt.sh
set -eu
. "$(dirname "$0")/common.sh"
need_elements templatetrack pantiltsink
shared_settings
need_elements "$DETECTOR"

CAMERA=${CAMERA:-/dev/video0}
SRC=${SRC:-v4l2src device=$CAMERA}
SINK=${SINK:-autovideosink}
DEVICE=${DEVICE:-usb}
TARGET_ID=${TARGET_ID:--1}

set -- templatetrack draw=true
[ -n "${TRACKS:-}" ] && set -- "$@" tracks-location="$TRACKS"
# shellcheck disable=SC2086
set -- "$@" $TRACK_ARGS ! tee name=t \
  t. ! queue ! videoconvert ! $SINK \
  t. ! queue ! pantiltsink device="$DEVICE" target-id="$TARGET_ID"
[ -n "${LOG:-}" ] && set -- "$@" log-location="$LOG"
# shellcheck disable=SC2086
set -- $SRC ! videoconvert ! "$DETECTOR" $DETECT_ARGS ! "$@" \
  ${PANTILT_OPTS:-}
print_settings
launch "$@"
