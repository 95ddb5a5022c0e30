#!/bin/sh
# Pipeline 4, ground side: RTP over UDP -> H.264 decoder -> display.  It
# shows the annotated video that pipelines/rtp-drone.sh sends (the tracking
# ran on board); a jitter buffer evens out the network's delays.
#
#   udpsrc port=5000 -> rtpjitterbuffer -> rtph264depay -> avdec_h264
#     -> videoconvert -> autovideosink
#
# Usage: pipelines/rtp-ground.sh       (stop it with Ctrl-C)
#        pipelines/rtp-ground.sh --help (this text)
# Environment (and pipelines/common.sh's):
#   PORT     the UDP port to listen on (default 5000)
#   LATENCY  the jitter buffer, ms (default 100)
#   SINK     the display (default "autovideosink sync=false": a frame is
#            shown when it arrives)
set -eu
. "$(dirname "$0")/common.sh"
need_elements rtph264depay avdec_h264 udpsrc

PORT=${PORT:-5000}
LATENCY=${LATENCY:-100}
SINK=${SINK:-autovideosink sync=false}

# shellcheck disable=SC2086
set -- udpsrc port="$PORT" \
  caps=application/x-rtp,media=video,clock-rate=90000,encoding-name=H264,payload=96 ! \
  rtpjitterbuffer latency="$LATENCY" ! rtph264depay ! avdec_h264 ! \
  videoconvert ! $SINK
launch "$@"
