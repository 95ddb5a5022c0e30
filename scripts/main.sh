#!/bin/sh
# libtrack's main job: installs the Debian packages that are missing, builds
# libtrack and its GStreamer plugin (release), generates the bundled input
# (a 10 s aerial traffic clip that tools/scenegen draws, kept in the build
# directory), and runs pipelines/file-track.sh on it: vehicles found by
# their colour are tracked, and the annotated video, the tracks and the
# traffic statistics are written.  A line a second shows the progress; a
# summary at the end says what was found and where the files are.
#
# Usage: scripts/main.sh [INPUT]     INPUT: a video file instead of the clip
# Environment:
#   LIBTRACK_BUILD  the build directory (default ./build)
#   OUTDIR          where the results go (default $LIBTRACK_BUILD/main-out)
#   EXTRACT_OPTS    vehicleextract's properties (default: the size filter
#                   for the clip's cars, "min-width=16 min-height=16")
#   TRACK_OPTS      templatetrack's extra properties
set -eu
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"
. "$top/scripts/files.sh"
scripts/deps.sh build gst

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

out=${OUTDIR:-$build/main-out}
EXTRACT_OPTS=${EXTRACT_OPTS:-min-width=16 min-height=16}
export EXTRACT_OPTS FRAMES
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
if [ "$rc" -ne 0 ]; then
  echo "main.sh: the pipeline failed, exit status $rc (its log: $log)" >&2
  exit "$rc"
fi

# The summary, from the files: frames (the statistics' rows), tracks (the
# distinct ids of the tracks file), and the traffic measures of the last
# frame: vehicles counted, flow, and where the vehicles that left came
# from and went to.
echo
awk -F, -v tracks="$out/tracks.txt" -v truth="$truth" '
  NR == 1 { for (i = 1; i <= NF; i++) col[i] = $i; next }
  { last = $0; rows++ }
  END {
    n = split(last, v, ",")
    while ((getline line < tracks) > 0) {
      split(line, t, ",")
      if (!(t[2] in ids)) { ids[t[2]] = 1; n_ids++ }
    }
    printf "frames:           %d\n", rows
    printf "tracks found:     %d\n", n_ids
    printf "vehicles counted: %d (flow %.1f a minute at the end)\n", v[4], v[5]
    od = ""
    for (i = 6; i <= n; i++)
      if (v[i] > 0) {
        split(col[i], p, "_")
        od = od sprintf("%s%s->%s %d", od == "" ? "" : ", ", p[2], p[3], v[i])
      }
    printf "origin->destination (of the vehicles that left): %s\n",
      od == "" ? "none yet" : od
    if (truth != "") {
      while ((getline line < truth) > 0) {
        split(line, t, ",")
        if (!(t[2] in tid)) {
          tid[t[2]] = 1
          n_truth++
          if (t[10] == "saturated") n_sat++
        }
      }
      printf "vehicles in the clip (scenegen truth): %d, %d of them " \
        "saturated (which colour extraction finds)\n", n_truth, n_sat
    }
  }
' "$out/stats.csv"
echo
echo "Results in $out:"
echo "  annotated.mkv  the video with each track's box, id and trail"
echo "  tracks.txt     every track of every frame (MOTChallenge text)"
echo "  stats.csv      the traffic measures of every frame"
echo "  pipeline.log   the pipeline that ran, and what it said"
