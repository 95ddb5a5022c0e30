#!/bin/sh
# Pipeline 2, a video file -> an annotated video file, the tracks and the
# traffic statistics (the README's main job, scripts/main.sh, runs it on a
# clip the project generates).  Vehicles found by vehicleextract become
# targets of templatetrack, which draws them into the picture and writes
# every track of every frame (MOTChallenge text) and the traffic measures
# of every frame (CSV); the picture is encoded again, H.264 in Matroska.
#
#   filesrc -> decodebin -> videoconvert -> vehicleextract
#     -> templatetrack draw=true tracks-location stats-location
#     -> videoconvert -> x264enc -> matroskamux -> filesink
#
# Usage: pipelines/file-track.sh INPUT [OUTDIR]
# Environment (and pipelines/common.sh's):
#   OUTDIR    where the three files go (default ./libtrack-out)
#   OUT       the annotated video (default $OUTDIR/annotated.mkv)
#   TRACKS    the tracks (default $OUTDIR/tracks.txt)
#   STATS     the statistics (default $OUTDIR/stats.csv)
#   SRC       the source instead of INPUT (default "filesrc ! decodebin")
#   ENC, MUX  encoder and muxer (default "x264enc speed-preset=veryfast"
#             and matroskamux; e.g. ENC=jpegenc MUX=avimux OUT=out.avi)
#   PROGRESS  1: instead of gst-launch-1.0's chatter, a line a second
#             "frame N/M (P%), F fps"
#   FRAMES    the input's frame count M, for the percentage (default: from
#             gst-discoverer-1.0, else the percentage is progressreport's,
#             from the stream's time)
set -eu
. "$(dirname "$0")/common.sh"
need_elements vehicleextract templatetrack

IN=${1:-${IN:-}}
OUTDIR=${2:-${OUTDIR:-libtrack-out}}
if [ -z "$IN" ] && [ -z "${SRC:-}" ]; then
  echo "usage: $(basename "$0") INPUT [OUTDIR]   (or SRC=... $(basename "$0"))" >&2
  exit 2
fi
if [ -n "$IN" ] && [ -z "${SRC:-}" ] && [ ! -r "$IN" ]; then
  echo "$(basename "$0"): cannot read the input video '$IN'" >&2
  exit 1
fi
mkdir -p "$OUTDIR"
OUT=${OUT:-$OUTDIR/annotated.mkv}
TRACKS=${TRACKS:-$OUTDIR/tracks.txt}
STATS=${STATS:-$OUTDIR/stats.csv}
ENC=${ENC:-x264enc speed-preset=veryfast}
MUX=${MUX:-matroskamux}
need_elements "${ENC%% *}" "${MUX%% *}"
PROGRESS=${PROGRESS:-0}

# The pipeline, built as the positional parameters so that the paths stay
# whole words whatever they hold.
if [ -n "${SRC:-}" ]; then
  # shellcheck disable=SC2086
  set -- $SRC
else
  set -- filesrc location="$IN" ! decodebin
fi
set -- "$@" ! videoconvert ! vehicleextract
# shellcheck disable=SC2086
[ -n "${EXTRACT_OPTS:-}" ] && set -- "$@" $EXTRACT_OPTS
[ "$PROGRESS" = 1 ] && set -- "$@" ! progressreport update-freq=1 silent=true
set -- "$@" ! templatetrack draw=true tracks-location="$TRACKS" \
  stats-location="$STATS"
[ "$PROGRESS" = 1 ] && set -- "$@" post-messages=true
# shellcheck disable=SC2086
[ -n "${TRACK_OPTS:-}" ] && set -- "$@" $TRACK_OPTS
# 4:2:0, which every player plays (from RGB, x264enc would take 4:4:4).
# shellcheck disable=SC2086
set -- "$@" ! videoconvert ! video/x-raw,format=I420 ! $ENC ! $MUX ! \
  filesink location="$OUT"

if [ "$PROGRESS" != 1 ]; then
  launch "$@"
fi

# The frame count, when not given: the input's duration times its frame
# rate, as gst-discoverer-1.0 (gstreamer1.0-plugins-base-apps) reads them.
if [ -z "${FRAMES:-}" ] && [ -n "$IN" ] && [ -z "${SRC:-}" ] &&
  command -v gst-discoverer-1.0 >/dev/null 2>&1; then
  FRAMES=$(gst-discoverer-1.0 -v "$IN" 2>/dev/null | awk '
    $1 == "Duration:" && !d { split($2, t, ":"); d = t[1] * 3600 + t[2] * 60 + t[3] }
    $1 == "Frame" && $2 == "rate:" && !r { split($3, f, "/"); if (f[2] > 0) r = f[1] / f[2] }
    END { if (d > 0 && r > 0) printf "%.0f\n", d * r }')
fi

# Progress: gst-launch-1.0 -m prints every bus message as it comes; the
# per-frame "templatetrack" message carries the frame number,
# progressreport's "progress" message the percentage of the stream's time,
# and the last line the time it all took.
# awk keeps one line a second of them; errors go to stderr untouched.
echo "gst-launch-1.0 -e -m ${LAUNCH_OPTS:-} $*" >&2
status=$(mktemp)
trap 'rm -f "$status"' EXIT
{
  # shellcheck disable=SC2086
  gst-launch-1.0 -e -m ${LAUNCH_OPTS:-} "$@" && echo 0 >"$status" ||
    echo $? >"$status"
} | awk -v total="${FRAMES:-0}" '
  # Frames per second over the last report interval, or on average.
  function report(final,   fps) {
    if (frame == 0)
      return
    if (final)
      fps = frame / (elapsed > 0 ? elapsed : (now > t0 ? now - t0 : 1))
    else
      fps = (frame - last_frame) / (now - last_t)
    if (total > 0)
      printf "frame %d/%d (%.0f%%), %.1f fps%s\n", frame, total,
        100 * frame / total, fps, final ? " on average" : ""
    else
      printf "frame %d (%s%%), %.1f fps%s\n", frame,
        pct_seen ? sprintf("%.0f", pct_time) : "?", fps,
        final ? " on average" : ""
    fflush()
    last_t = now
    last_frame = frame
  }
  # The number of the "name=(type)number" that re matches in the line.
  function field(re,   v) {
    if (!match($0, re))
      return 0
    v = substr($0, RSTART, RLENGTH)
    sub(/^[^)]*\)/, "", v)
    return v + 0
  }
  BEGIN { t0 = systime(); last_t = t0 }
  /\(element\): templatetrack, / {
    frame = field("frame=\\(guint64\\)[0-9]+")
  }
  /\(element\): progress, / {
    pct_time = field("percent-double=\\(double\\)[0-9.]+")
    pct_seen = 1
  }
  # gst-launch-1.0 -m ends with "Execution ended after 0:00:01.234567890".
  /^Execution ended after / {
    n = split($4, hms, ":")
    elapsed = hms[1] * 3600 + hms[2] * 60 + hms[3]
  }
  { now = systime(); if (now > last_t) report(0) }
  END { now = systime(); report(1) }
'
rc=$(cat "$status")
exit "$rc"
