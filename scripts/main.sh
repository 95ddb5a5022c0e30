#!/bin/sh
# libtrack's main job: installs the Debian packages that are missing, builds
# libtrack and its GStreamer plugin (release), generates the bundled input
# (a 10 s aerial traffic clip that tools/scenegen draws, kept in the build
# directory), and runs pipelines/file-track.sh on it: vehicles found by
# the learned detector (vehicledetect) are tracked, and the annotated
# video, the tracks and the
# traffic statistics are written, with a summary (summary.json) and a plot
# of the counts over time (counts.png).  A line a second shows the
# progress; at the end it prints what it used, what was found and where
# the files are.
#
# Usage: scripts/main.sh [INPUT]     INPUT: a video file instead of the clip
#        scripts/main.sh --help      this text
# Environment:
#   LIBTRACK_BUILD    the build directory (default ./build)
#   OUTDIR            where the results go (default $LIBTRACK_BUILD/main-out)
#   DETECTOR          vehicledetect (the default, where the build has it:
#                     OpenCV's DNN module, which this script installs) or
#                     vehicleextract (the paper's colour method, which sees
#                     only the strongly coloured vehicles)
#   DETECT_OPTS       vehicledetect's extra properties (e.g. "interval=2")
#   EXTRACT_OPTS      vehicleextract's extra properties (default none: its
#                     size-rule=vehicle, boxes from 1/64 of the frame's
#                     shorter side to a third of the frame; "size-rule=paper"
#                     for the paper's W/10 to W/3)
#   TRACK_OPTS        templatetrack's extra properties
#   METRES_PER_PIXEL  the ground size of a pixel (> 0): vehicle sizes in
#                     metres, and speeds where templatetrack has them
#                     (default on the bundled clip 0.084375, its scale;
#                     none on an INPUT)
#   LINES             count lines "x1,y1,x2,y2;..." (image pixels), where
#                     templatetrack has them: counts per line and direction
#                     (default on the bundled clip one across each arm of
#                     its intersection; none on an INPUT)
# A setting that does not parse, or a number out of its property's range, is
# an error (exit status 2) before anything runs.
# Results, in OUTDIR: annotated.mkv, tracks.txt, stats.csv, summary.json
# (frames, fps, tracks, vehicles counted, per line and direction, the
# origin-destination table, mean speeds), counts.png, pipeline.log.
set -eu
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"
. "$top/scripts/files.sh"
. "$top/scripts/help.sh"
case "${1:-}" in
  -h | --help)
    script_help "$0"
    exit 0
    ;;
  -*)
    echo "main.sh: unknown option $1 (scripts/main.sh --help)" >&2
    exit 2
    ;;
esac
[ $# -le 1 ] || { echo "usage: scripts/main.sh [INPUT]   (--help)" >&2; exit 2; }
scripts/deps.sh build gst dnn

build=${LIBTRACK_BUILD:-$top/build}
if [ ! -f "$build/build.ninja" ]; then
  meson setup "$build" --buildtype=release -Dtests=disabled -Dgst=enabled \
    >/dev/null
fi
echo "Building libtrack in $build ..."
meson compile -C "$build" >/dev/null
if [ ! -f "$build/gst-plugin/libgstlibtrack.so" ]; then
  echo "main.sh: $build has no GStreamer plugin (configured with -Dgst=disabled?)" >&2
  exit 1
fi
# This build's plugin, whatever else is installed or set.
GST_PLUGIN_PATH=$build/gst-plugin
LIBTRACK_BUILD=$build
export GST_PLUGIN_PATH LIBTRACK_BUILD
# The learned detector unless told otherwise; a build without it (set up
# before OpenCV was installed, or without its DNN module) falls back to the
# colour method, saying so.
if [ -z "${DETECTOR:-}" ]; then
  if gst-inspect-1.0 vehicledetect >/dev/null 2>&1; then
    DETECTOR=vehicledetect
  else
    DETECTOR=vehicleextract
    echo "main.sh: note: $build has no vehicledetect (OpenCV's DNN module" \
      "was not found when it was set up: meson setup --reconfigure $build);" \
      "vehicleextract, the colour method, finds the vehicles instead" >&2
  fi
fi
export DETECTOR

width=640
height=480
frames=300
fps=30
# The input clip: H.264 in Matroska, near lossless and 4:4:4 from the RGB
# frames (the extraction should see the scene's colours, not the codec's).
encode="videoconvert ! x264enc speed-preset=faster pass=qual quantizer=16 ! matroskamux"

# make_clip CLIP COMMAND...: encodes the raw RGB frames that COMMAND
# writes to stdout; the clip appears only if both ends succeed.
make_clip() {
  clip=$1
  shift
  st=$(mktemp)
  part=$(out_tmp "$clip")
  echo 0 >"$st"
  { "$@" || echo $? >"$st"; } |
    gst-launch-1.0 -q -e fdsrc ! \
      rawvideoparse width=$width height=$height format=rgb framerate=$fps/1 ! \
      $encode ! filesink location="$part" >/dev/null || echo 1 >"$st"
  rc=$(cat "$st")
  rm -f "$st"
  [ "$rc" -eq 0 ] || { out_discard "$part" "$clip"; return 1; }
  out_commit "$part" "$clip"
}

truth=""
if [ $# -ge 1 ]; then
  input=$1
  FRAMES=""
else
  scenegen=$build/tools/scenegen
  if [ ! -x "$scenegen" ]; then
    echo "main.sh: $build has no tools/scenegen to draw the input clip" \
      "(configured with -Dtools=disabled?); give a video file instead" >&2
    exit 1
  fi
  input=$build/main-input/aerial-${width}x${height}-$frames.mkv
  truth=$build/main-input/aerial-${width}x${height}-$frames-truth.txt
  FRAMES=$frames
  mkdir -p "$build/main-input"
  # Made again when scenegen has changed since.
  if [ ! -s "$input" ] || [ -n "$(find "$scenegen" -newer "$input")" ]; then
    echo "Generating the input clip: $frames frames of aerial traffic," \
      "${width}x$height at $fps fps ..."
    make_clip "$input" "$scenegen" --width $width --height $height \
      --frames $frames --fps $fps --seed 1 --video - --truth "$truth" ||
      { echo "main.sh: could not generate the input clip" >&2; exit 1; }
  fi
fi

# On the bundled clip, unless set: its ground scale (scenegen draws 54 m
# across the 640-pixel frame) and a count line across each of the
# intersection's four arms (west, north, east, south).
if [ -n "$truth" ]; then
  METRES_PER_PIXEL=${METRES_PER_PIXEL-0.084375}
  LINES=${LINES-"200,105,200,315;285,50,395,50;480,140,480,320;260,420,375,420"}
  export METRES_PER_PIXEL LINES
fi

out=${OUTDIR:-$build/main-out}
export FRAMES
echo "Tracking vehicles in $input ..."
mkdir -p "$out"
# The progress lines to stdout; everything on stderr (the pipeline, and
# every warning and error) both to the terminal and to pipeline.log.  An
# interrupt (Ctrl-C) ends the stream; the results of what ran are kept.
log=$out/pipeline.log
st=$(mktemp)
echo 0 >"$st"
trap : INT
{
  { PROGRESS=1 "$top/pipelines/file-track.sh" "$input" "$out" 2>&1 1>&3 3>&- ||
      echo $? >"$st"; } | (trap '' INT; exec tee "$log") >&2
} 3>&1
trap - INT
rc=$(cat "$st")
rm -f "$st"
if [ "$rc" -eq 2 ]; then
  echo "main.sh: stopped before the pipeline ran: a setting was refused (above)" >&2
  exit 2
elif [ "$rc" -ne 0 ]; then
  echo "main.sh: the pipeline failed, exit status $rc (its log: $log)" >&2
  exit "$rc"
fi

# The summary, from the files (scripts/summary.py): summary.json, counts.png,
# and the same as text.
# Debian's python3, with its python3-matplotlib (not one that PATH may put
# first, a pyenv's say).
python=/usr/bin/python3
[ -x "$python" ] || python=python3
echo
st=0
"$python" "$top/scripts/summary.py" "$out/stats.csv" "$out/tracks.txt" "$out" \
  --input "$input" ${truth:+--truth "$truth"} || st=$?
[ "$st" -eq 0 ] || { echo "main.sh: no summary (summary.py exited $st)" >&2; exit 1; }
echo
echo "Results in $out:"
echo "  annotated.mkv  the video with each track's box, id and trail"
echo "  tracks.txt     every track of every frame (MOTChallenge text)"
echo "  stats.csv      the traffic measures of every frame"
echo "  summary.json   frames, fps, vehicles counted, per line and direction,"
echo "                 origin-destination table, mean speeds"
[ -f "$out/counts.png" ] &&
  echo "  counts.png     vehicles in view and cumulative counts over time"
echo "  pipeline.log   the pipeline that ran, and what it said"
