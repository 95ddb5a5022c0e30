#!/bin/sh
# Pipeline 2, a video file -> an annotated video file, the tracks and the
# traffic statistics (the README's main job, scripts/main.sh, runs it on a
# clip the project generates).  Vehicles found by vehicleextract (or, with
# DETECTOR=vehicledetect, by the learned detector) become targets of
# templatetrack, which draws them into the picture and writes
# every track of every frame (MOTChallenge text) and the traffic measures
# of every frame (CSV); the picture is encoded again, H.264 in Matroska.
#
#   filesrc -> decodebin -> videoconvert -> vehicleextract|vehicledetect
#     -> templatetrack draw=true tracks-location stats-location
#     -> videoconvert -> x264enc -> matroskamux -> filesink
#
# Usage: pipelines/file-track.sh INPUT [OUTDIR]
#        pipelines/file-track.sh --help      (this text)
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
# The three files are written beside their places under temporary names
# and moved into place only when the pipeline succeeded: a failed run
# leaves the results of an earlier one as they were.  (A target that is no
# regular file, /dev/null say, is written in place.)  An input with no
# video stream in it (gst-discoverer-1.0 tells) is an error before any.
# Every warning and error of the pipeline reaches the terminal: with
# PROGRESS=1, the progress filter passes them on to stderr.
set -eu
. "$(dirname "$0")/common.sh"
need_elements templatetrack
shared_settings
need_elements "$DETECTOR"

IN=${1:-${IN:-}}
OUTDIR=${2:-${OUTDIR:-libtrack-out}}
if [ -z "$IN" ] && [ -z "${SRC:-}" ]; then
  echo "usage: $(basename "$0") INPUT [OUTDIR]   (or SRC=... $(basename "$0"))" >&2
  exit 2
fi
info=""
if [ -n "$IN" ] && [ -z "${SRC:-}" ]; then
  if [ ! -d "$IN" ] && [ ! -r "$IN" ]; then
    echo "$(basename "$0"): cannot read the input video '$IN'" >&2
    exit 1
  fi
  info=$(video_info "$IN") || exit 1
fi
mkdir -p "$OUTDIR"
OUT=${OUT:-$OUTDIR/annotated.mkv}
TRACKS=${TRACKS:-$OUTDIR/tracks.txt}
STATS=${STATS:-$OUTDIR/stats.csv}
ENC=${ENC:-x264enc speed-preset=veryfast}
MUX=${MUX:-matroskamux}
need_elements "${ENC%% *}" "${MUX%% *}"
PROGRESS=${PROGRESS:-0}

# The new files, under temporary names until the run has succeeded.
out_tmp=""
tracks_tmp=""
stats_tmp=""
status=""
cleanup() {
  [ -z "$out_tmp" ] || out_discard "$out_tmp" "$OUT"
  [ -z "$tracks_tmp" ] || out_discard "$tracks_tmp" "$TRACKS"
  [ -z "$stats_tmp" ] || out_discard "$stats_tmp" "$STATS"
  [ -z "$status" ] || rm -f "$status"
}
trap cleanup EXIT
trap 'exit 129' HUP
trap 'exit 143' TERM
out_tmp=$(out_tmp "$OUT")
tracks_tmp=$(out_tmp "$TRACKS")
stats_tmp=$(out_tmp "$STATS")

# finish STATUS: the files into place when STATUS is 0; exits STATUS.
finish() {
  if [ "$1" -eq 0 ]; then
    out_commit "$out_tmp" "$OUT" && out_tmp="" &&
      out_commit "$tracks_tmp" "$TRACKS" && tracks_tmp="" &&
      out_commit "$stats_tmp" "$STATS" && stats_tmp="" || exit 1
  else
    echo "$(basename "$0"): the pipeline failed (exit status $1);" \
      "$OUT, $TRACKS and $STATS are as they were" >&2
  fi
  exit "$1"
}

# The pipeline, built as the positional parameters so that the paths stay
# whole words whatever they hold.
if [ -n "${SRC:-}" ]; then
  # shellcheck disable=SC2086
  set -- $SRC
else
  set -- filesrc location="$IN" ! decodebin
fi
set -- "$@" ! videoconvert ! "$DETECTOR"
# shellcheck disable=SC2086
[ -n "$DETECT_ARGS" ] && set -- "$@" $DETECT_ARGS
[ "$PROGRESS" = 1 ] && set -- "$@" ! progressreport update-freq=1 silent=true
set -- "$@" ! templatetrack draw=true tracks-location="$tracks_tmp" \
  stats-location="$stats_tmp"
[ "$PROGRESS" = 1 ] && set -- "$@" post-messages=true
# shellcheck disable=SC2086
[ -n "$TRACK_ARGS" ] && set -- "$@" $TRACK_ARGS
# 4:2:0, which every player plays (from RGB, x264enc would take 4:4:4).
# shellcheck disable=SC2086
set -- "$@" ! videoconvert ! video/x-raw,format=I420 ! $ENC ! $MUX ! \
  filesink location="$out_tmp"

print_settings
if [ "$PROGRESS" != 1 ]; then
  st=0
  run_launch "$@" || st=$?
  finish "$st"
fi

# The frame count, when not given: the input's duration times its frame
# rate, as gst-discoverer-1.0 (gstreamer1.0-plugins-base-apps) reads them.
if [ -z "${FRAMES:-}" ] && [ -n "$info" ]; then
  FRAMES=$(printf '%s\n' "$info" | awk '
    $1 == "Duration:" && !d { split($2, t, ":"); d = t[1] * 3600 + t[2] * 60 + t[3] }
    $1 == "Frame" && $2 == "rate:" && !r { split($3, f, "/"); if (f[2] > 0) r = f[1] / f[2] }
    END { if (d > 0 && r > 0) printf "%.0f\n", d * r }')
fi

# Progress: gst-launch-1.0 -m prints every bus message as it comes; the
# per-frame "templatetrack" message carries the frame number,
# progressreport's "progress" message the percentage of the stream's time,
# and the last line the time it all took.
# awk keeps one line a second of them, and passes gst-launch-1.0's
# warnings and errors (with their debug info) on to stderr; the rest of
# stderr goes there untouched.  An interrupt (Ctrl-C) reaches gst-launch-1.0,
# which ends the stream; awk and this shell stay to finish.
echo "gst-launch-1.0 -e -m ${LAUNCH_OPTS:-} $*" >&2
status=$(mktemp)
trap : INT
{
  # shellcheck disable=SC2086
  gst-launch-1.0 -e -m ${LAUNCH_OPTS:-} "$@" && echo 0 >"$status" ||
    echo $? >"$status"
} | (trap '' INT; exec awk -v total="${FRAMES:-0}" '
  function to_stderr() {
    print | "cat 1>&2"
    fflush("cat 1>&2")
  }
  # "WARNING: from element ...: ...", then "Additional debug info:" and
  # the line that holds it.
  /^(WARNING|ERROR): / { to_stderr(); more = 1; next }
  more == 1 && /^Additional debug info:$/ { to_stderr(); more = 2; next }
  more == 2 { to_stderr(); more = 0; next }
  # "INFO:", the element it is from, and what it says (vehicleextract:
  # the box sizes it keeps).
  /^INFO:$/ { to_stderr(); more = 3; next }
  more == 3 { to_stderr(); more = 2; next }
  { more = 0 }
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
')
trap - INT
finish "$(cat "$status")"
