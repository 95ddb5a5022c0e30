# Sourced by the scripts in pipelines/ (not a pipeline itself): where the
# libtrack plugin is found, and how a pipeline is launched and shown.
#
# Environment, for every script:
#   GST_PLUGIN_PATH  where gst-launch-1.0 looks for plugins; when it is unset
#                    and LIBTRACK_BUILD (default: the source tree's build/)
#                    holds a built plugin, that one is used, else the
#                    installed one.
#   SRC, SINK        gst-launch fragments split on spaces (no quoting inside):
#                    the source and the display of each script, so that a
#                    test source (SRC="videotestsrc num-buffers=60") and
#                    fakesink can stand in for a camera and a window.
#   EXTRACT_OPTS     extra vehicleextract properties, e.g. "min-width=16"
#   TRACK_OPTS       extra templatetrack properties, e.g. "mode=manual"
#   LAUNCH_OPTS      extra gst-launch-1.0 options, e.g. "-v"

pipelines_dir=$(cd "$(dirname "$0")" && pwd)
top_dir=$(dirname "$pipelines_dir")

if [ -z "${GST_PLUGIN_PATH:-}" ]; then
  build_dir=${LIBTRACK_BUILD:-$top_dir/build}
  if [ -f "$build_dir/gst-plugin/libgstlibtrack.so" ]; then
    GST_PLUGIN_PATH=$build_dir/gst-plugin
    export GST_PLUGIN_PATH
  fi
fi

# The fragments are split into words on purpose; a '*' in caps is no glob.
set -f

# Fails early, naming the element and where it was looked for, rather
# than with gst-launch-1.0's "no element" in the middle of a parse.
need_elements() {
  for e in "$@"; do
    if ! gst-inspect-1.0 "$e" >/dev/null 2>&1; then
      echo "$(basename "$0"): GStreamer element '$e' not found" \
        "(GST_PLUGIN_PATH=${GST_PLUGIN_PATH:-unset}); build libtrack" \
        "(meson setup build && ninja -C build) or set LIBTRACK_BUILD" >&2
      exit 1
    fi
  done
}

# Prints the pipeline (the arguments), then runs it with -e so that an
# interrupt (Ctrl-C) ends it with end-of-stream: muxers finish their files
# and the elements flush theirs.
launch() {
  echo "gst-launch-1.0 -e ${LAUNCH_OPTS:-} $*" >&2
  # shellcheck disable=SC2086
  exec gst-launch-1.0 -e ${LAUNCH_OPTS:-} "$@"
}
