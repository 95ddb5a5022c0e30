#!/bin/sh
# Pipeline 4, drone side: camera -> tracking -> H.264 -> RTP over UDP.  The
# drone tracks on board (vehicleextract, templatetrack, boxes and trails
# drawn into the picture) and sends the annotated video to the ground
# station, H.264 tuned for low latency in RTP packets; pipelines/rtp-ground.sh
# receives and shows it.
#
#   v4l2src -> videoconvert -> vehicleextract -> templatetrack draw=true
#     -> videoconvert -> x264enc tune=zerolatency -> rtph264pay
#     -> udpsink host=127.0.0.1 port=5000
#
# Usage: pipelines/rtp-drone.sh
#        pipelines/rtp-drone.sh --help       (this text)
# Environment (and pipelines/common.sh's):
#   CAMERA   the V4L2 device (default /dev/video0)
#   SRC      the whole source instead (default "v4l2src device=$CAMERA")
#   HOST     the ground station's address (default 127.0.0.1)
#   PORT     its UDP port (default 5000)
#   BITRATE  kbit/s (default 2000)
#   ENC      the H.264 encoder (default "x264enc tune=zerolatency
#            speed-preset=ultrafast bitrate=$BITRATE key-int-max=30")
#   TRACKS   a MOTChallenge tracks file to write on board (default none)
# Try it on one machine: pipelines/rtp-ground.sh & then
#   SRC="videotestsrc pattern=ball foreground-color=0xffff2020
#     background-color=0xff808080 is-live=true" pipelines/rtp-drone.sh
set -eu
. "$(dirname "$0")/common.sh"
need_elements templatetrack rtph264pay udpsink
shared_settings
need_elements "$DETECTOR"

CAMERA=${CAMERA:-/dev/video0}
SRC=${SRC:-v4l2src device=$CAMERA}
HOST=${HOST:-127.0.0.1}
PORT=${PORT:-5000}
BITRATE=${BITRATE:-2000}
# A key frame every second or so lets a ground station that starts late,
# or loses packets, pick the picture up again; config-interval repeats the
# parameter sets with each one.
ENC=${ENC:-x264enc tune=zerolatency speed-preset=ultrafast bitrate=$BITRATE key-int-max=30}
need_elements "${ENC%% *}"

set -- templatetrack draw=true
[ -n "${TRACKS:-}" ] && set -- "$@" tracks-location="$TRACKS"
# shellcheck disable=SC2086
set -- $SRC ! videoconvert ! "$DETECTOR" $DETECT_ARGS ! "$@" \
  $TRACK_ARGS ! videoconvert ! video/x-raw,format=I420 ! $ENC ! \
  rtph264pay config-interval=1 pt=96 ! udpsink host="$HOST" port="$PORT"
print_settings
launch "$@"
