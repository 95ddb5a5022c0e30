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
#   EXTRACT_OPTS     extra vehicleextract properties (default none: its
#                    size-rule=vehicle keeps boxes from 1/64 of the frame's
#                    shorter side to a third of the frame, or 1.2 m to 20 m
#                    with METRES_PER_PIXEL), e.g. "size-rule=paper" for the
#                    paper's W/10 to W/3, or "min-width=16 min-height=16"
#   DETECTOR         the detector of the scripts that find vehicles by
#                    themselves: vehicleextract (the paper's colour method,
#                    the default) or vehicledetect (the learned detector,
#                    where it was built: it finds the white, grey and black
#                    cars too, and not the red roofs)
#   DETECT_OPTS      extra vehicledetect properties, e.g. "interval=2"
#   TRACK_OPTS       extra templatetrack properties, e.g. "mode=manual"
#   PANTILT_OPTS     extra pantiltsink properties, e.g. "step=2"
#   METRES_PER_PIXEL the ground size of a pixel, a number > 0: vehicleextract's
#                    sizes in metres, and templatetrack's speeds (where it
#                    has metres-per-pixel); default not set
#   LINES            count lines for templatetrack, "x1,y1,x2,y2;..." in
#                    image pixels (where it has lines); default none
#   LAUNCH_OPTS      extra gst-launch-1.0 options, e.g. "-v"
# A DETECTOR that is neither, a number in EXTRACT_OPTS, DETECT_OPTS,
# TRACK_OPTS or PANTILT_OPTS outside its
# property's range, a METRES_PER_PIXEL or LINES that does not parse, is an
# error (exit status 2) before anything runs; an unknown property or a
# value that is no value of its type, gst-launch-1.0's own error (exit
# status 1).  Before its pipeline each script prints what it uses
# (detector, sizes, lines); vehicleextract then prints the box sizes it
# keeps for the frame size ("INFO: ... vehicle extraction for WxH video").
# SCRIPT --help prints the script's usage and settings.

pipelines_dir=$(cd "$(dirname "$0")" && pwd)
top_dir=$(dirname "$pipelines_dir")
. "$top_dir/scripts/files.sh"
. "$top_dir/scripts/help.sh"

case "${1:-}" in
  -h | --help)
    script_help "$0" "$pipelines_dir/common.sh"
    exit 0
    ;;
esac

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
# than with gst-launch-1.0's "no element" in the middle of a parse; then
# checks the properties that the environment gives a libtrack element.
need_elements() {
  for e in "$@"; do
    if ! gst-inspect-1.0 "$e" >/dev/null 2>&1; then
      echo "$(basename "$0"): GStreamer element '$e' not found" \
        "(GST_PLUGIN_PATH=${GST_PLUGIN_PATH:-unset}); build libtrack" \
        "(meson setup build && ninja -C build) or set LIBTRACK_BUILD" >&2
      exit 1
    fi
    case "$e" in
      vehicleextract) check_props EXTRACT_OPTS "$e" ${EXTRACT_OPTS:-} ;;
      vehicledetect) check_props DETECT_OPTS "$e" ${DETECT_OPTS:-} ;;
      templatetrack) check_props TRACK_OPTS "$e" ${TRACK_OPTS:-} ;;
      pantiltsink) check_props PANTILT_OPTS "$e" ${PANTILT_OPTS:-} ;;
    esac
  done
}

# The settings every script shares, checked (exit status 2 when one does
# not parse), as the properties they give: DETECTOR, and DETECT_ARGS its
# properties (EXTRACT_ARGS for vehicleextract, DETECT_OPTS for
# vehicledetect), and TRACK_ARGS for templatetrack (the *_OPTS last, so
# that they win).
# A setting templatetrack has no property for (a plugin older than lines
# and speeds) is an error naming it.
shared_settings() {
  me_=$(basename "$0")
  DETECTOR=${DETECTOR:-vehicleextract}
  case "$DETECTOR" in
    vehicleextract | vehicledetect) ;;
    *)
      echo "$me_: DETECTOR=$DETECTOR is neither vehicleextract nor" \
        "vehicledetect" >&2
      exit 2
      ;;
  esac
  EXTRACT_ARGS=${EXTRACT_OPTS:-}
  TRACK_ARGS=""
  if [ -n "${METRES_PER_PIXEL:-}" ]; then
    if ! printf '%s\n' "$METRES_PER_PIXEL" | awk '
        $0 ~ /^[+]?([0-9]+[.]?[0-9]*|[.][0-9]+)([eE][-+]?[0-9]+)?$/ &&
        $0 + 0 > 0 && $0 + 0 <= 1000 { ok = 1 } END { exit !ok }'; then
      echo "$me_: METRES_PER_PIXEL=$METRES_PER_PIXEL is not a number" \
        "above 0 and at most 1000 (the ground size of a pixel, in metres)" >&2
      exit 2
    fi
    EXTRACT_ARGS="metres-per-pixel=$METRES_PER_PIXEL${EXTRACT_ARGS:+ $EXTRACT_ARGS}"
    # Speeds where templatetrack measures them; the sizes either way.
    if has_property templatetrack metres-per-pixel; then
      TRACK_ARGS="metres-per-pixel=$METRES_PER_PIXEL"
    else
      echo "$me_: note: this templatetrack has no metres-per-pixel:" \
        "METRES_PER_PIXEL sets vehicleextract's sizes only, no speeds" >&2
    fi
  fi
  if [ -n "${LINES:-}" ]; then
    # Spaces are allowed around the numbers and the separators.
    lines_=$(printf '%s' "$LINES" | tr -d ' ' | sed 's/;;*/;/g; s/^;//; s/;$//')
    bad_=$(printf '%s\n' "$lines_" | awk -F';' '{
      for (i = 1; i <= NF; i++) {
        if ($i != "")
          lines++
        n = split($i, v, ",")
        ok = n == 4
        for (j = 1; ok && j <= 4; j++)
          ok = v[j] ~ /^[-+]?([0-9]+[.]?[0-9]*|[.][0-9]+)$/
        if (ok && v[1] + 0 == v[3] + 0 && v[2] + 0 == v[4] + 0) {
          print "\"" $i "\" has zero length"
          exit
        }
        if (!ok && $i != "") {
          print "\"" $i "\" is not x1,y1,x2,y2"
          exit
        }
      }
      if (!lines)
        print "no line"
    }')
    if [ -n "$bad_" ]; then
      echo "$me_: LINES=$LINES: $bad_ (LINES is" \
        "\"x1,y1,x2,y2;...\", image pixels)" >&2
      exit 2
    fi
    if ! has_property templatetrack lines; then
      echo "$me_: LINES needs templatetrack's property lines, which this" \
        "plugin (GST_PLUGIN_PATH=${GST_PLUGIN_PATH:-unset}) does not have" >&2
      exit 2
    fi
    TRACK_ARGS="${TRACK_ARGS:+$TRACK_ARGS }lines=\"$lines_\""
  fi
  [ -n "${TRACK_OPTS:-}" ] && TRACK_ARGS="${TRACK_ARGS:+$TRACK_ARGS }$TRACK_OPTS"
  if [ "$DETECTOR" = vehicledetect ]; then
    DETECT_ARGS=${DETECT_OPTS:-}
  else
    DETECT_ARGS=$EXTRACT_ARGS
  fi
  return 0
}

# has_property ELEMENT PROPERTY: whether ELEMENT has PROPERTY.
has_property() {
  gst-inspect-1.0 "$1" 2>/dev/null | grep -q "^  $2 *: "
}

# print_settings: what the run uses, on stderr before its pipeline: the
# detector (shared_settings' DETECTOR) and its options, the tracker's, the
# lines.
print_settings() {
  det_=$DETECTOR
  if [ "$det_" = vehicleextract ]; then
    case " ${EXTRACT_ARGS:-} " in
      *" size-rule=paper "*) sizes_="the paper's W/10 x H/10 to W/3 x H/3" ;;
      *" metres-per-pixel="*) sizes_="vehicles of 1.2 m to 20 m" ;;
      *) sizes_="from 1/64 of the shorter side to W/3 x H/3" ;;
    esac
    case " ${EXTRACT_ARGS:-} " in
      *" min-"* | *" max-"*) sizes_="$sizes_, but for the bounds given" ;;
    esac
    det_="vehicleextract${EXTRACT_ARGS:+ $EXTRACT_ARGS} (boxes: $sizes_)"
  elif [ "$det_" = vehicledetect ]; then
    det_="vehicledetect${DETECT_ARGS:+ $DETECT_ARGS} (the learned detector)"
  fi
  echo "$(basename "$0"): detector: $det_" >&2
  echo "$(basename "$0"): tracker: templatetrack${TRACK_ARGS:+ $TRACK_ARGS}" >&2
  echo "$(basename "$0"): lines: ${LINES:-none}" >&2
}

# check_props VAR ELEMENT PROP=VALUE...: exits 2, naming the property and
# its range as gst-inspect-1.0 gives it, when a VALUE that is a number lies
# outside its numeric property's range (gst-launch-1.0 would only print a
# GLib warning and run with the default).
check_props() {
  var_=$1
  el_=$2
  shift 2
  [ $# -gt 0 ] || return 0
  gst-inspect-1.0 "$el_" 2>/dev/null | awk -v me="$(basename "$0")" \
    -v var="$var_" -v el="$el_" -v words="$*" '
    BEGIN {
      n = split(words, w, " ")
      for (i = 1; i <= n; i++)
        if ((e = index(w[i], "=")) > 1)
          val[substr(w[i], 1, e - 1)] = substr(w[i], e + 1)
    }
    # "  alpha               : Template update rate ..."
    /^  [a-z][a-z0-9-]* *: / { prop = $0; sub(/ *: .*/, "", prop); sub(/^ +/, "", prop); next }
    # "                        Double. Range:   0 -   1 Default:   0.025"
    (prop in val) && /^ +[A-Za-z0-9 ]+\. Range: / {
      line = $0
      sub(/^ +/, "", line)
      type = line
      sub(/\. Range:.*/, "", type)
      r = line
      sub(/.*Range: +/, "", r)
      sub(/ +Default:.*/, "", r)
      if (split(r, lim, / +- +/) != 2)
        next
      v = val[prop]
      number = "^[-+]?([0-9]+[.]?[0-9]*|[.][0-9]+)([eE][-+]?[0-9]+)?$"
      if (v ~ number && (v + 0 < lim[1] + 0 || v + 0 > lim[2] + 0)) {
        printf "%s: %s: %s=%s is out of range: %s'\''s property %s is %s %s from %s to %s\n",
          me, var, prop, v, el, prop, type ~ /^[AEIOU]/ ? "an" : "a",
          tolower(type), lim[1], lim[2] > "/dev/stderr"
        bad = 1
      }
    }
    END { exit bad ? 2 : 0 }
  ' || exit 2
}

# video_info FILE: prints gst-discoverer-1.0's report of FILE, or fails
# (status 1) with "no video stream in FILE" (and the reason, when it has
# one) unless FILE is a file holding a video stream.  Prints nothing, and
# succeeds, when gst-discoverer-1.0 (gstreamer1.0-plugins-base-apps) is
# missing: then the pipeline's own error is what the user sees.
video_info() {
  if [ -d "$1" ]; then
    echo "$(basename "$0"): no video stream in $1: it is a directory" >&2
    return 1
  fi
  if [ ! -s "$1" ]; then
    echo "$(basename "$0"): no video stream in $1: it is empty" >&2
    return 1
  fi
  command -v gst-discoverer-1.0 >/dev/null 2>&1 || return 0
  info_=$(gst-discoverer-1.0 "$1" 2>&1) || true
  if ! printf '%s\n' "$info_" | grep -q '^ *video #[0-9]*: '; then
    why_=$(printf '%s\n' "$info_" | awk '
      /^An error was encountered/ { e = 1; next }
      e && NF { sub(/^ +/, ""); print; exit }')
    # "    audio #1: Vorbis" -> "only audio: Vorbis"
    [ -n "$why_" ] || why_=$(printf '%s\n' "$info_" | awk '
      /^ *[a-z]+ #[0-9]+: / && $1 != "container" {
        kind = $1
        sub(/^ *[a-z]+ #[0-9]+: /, "")
        s = s (s ? ", " : "") kind ": " $0
      }
      END { if (s) print "only " s }')
    echo "$(basename "$0"): no video stream in $1${why_:+ ($why_)}" >&2
    return 1
  fi
  printf '%s\n' "$info_"
}

# Prints the pipeline (the arguments), then runs it with -e so that an
# interrupt (Ctrl-C) ends it with end-of-stream: muxers finish their files
# and the elements flush theirs.  launch replaces the shell; run_launch
# returns gst-launch-1.0's exit status, the script going on after an
# interrupt (which gst-launch-1.0 answers with end-of-stream).
launch() {
  echo "gst-launch-1.0 -e ${LAUNCH_OPTS:-} $*" >&2
  # shellcheck disable=SC2086
  exec gst-launch-1.0 -e ${LAUNCH_OPTS:-} "$@"
}
run_launch() {
  echo "gst-launch-1.0 -e ${LAUNCH_OPTS:-} $*" >&2
  trap : INT
  st_=0
  # shellcheck disable=SC2086
  gst-launch-1.0 -e ${LAUNCH_OPTS:-} "$@" || st_=$?
  trap - INT
  return "$st_"
}
