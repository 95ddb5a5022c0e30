#!/bin/sh
# A gst-launch-1.0 pipeline with the three elements, run under valgrind's
# memcheck: every error (invalid read or write, use of uninitialised
# values, bad free) and every definite leak fails it.  The suppressions
# are GLib's (Debian's libglib2.0-dev) and gst.supp beside this script.
#
# Usage: valgrind-pipeline.sh DIR     (the log and the files go in DIR)
# Skips (exit 77) in a sanitized build (LT_RELIABILITY_SKIP says why) and
# without valgrind.
set -u
here=$(cd "$(dirname "$0")" && pwd)
dir=$1

if [ -n "${LT_RELIABILITY_SKIP:-}" ]; then
  echo "SKIP: $LT_RELIABILITY_SKIP"
  exit 77
fi
command -v valgrind >/dev/null 2>&1 || { echo "SKIP: no valgrind"; exit 77; }

supp="--suppressions=$here/gst.supp"
glib_supp=/usr/share/glib-2.0/valgrind/glib.supp
[ -f "$glib_supp" ] && supp="$supp --suppressions=$glib_supp"

mkdir -p "$dir"
rm -f "$dir"/vg-tracks.txt "$dir"/vg-stats.csv "$dir"/vg-pantilt.csv
log=$dir/valgrind.log

# The registry first, outside valgrind (the scan is of system plugins).
gst-inspect-1.0 templatetrack >/dev/null 2>&1 ||
  { echo "FAIL: templatetrack not found"; exit 1; }

# GLib's allocator straight to malloc, so valgrind sees every block.
# shellcheck disable=SC2086
G_SLICE=always-malloc G_DEBUG=gc-friendly \
valgrind --tool=memcheck --leak-check=full --errors-for-leak-kinds=definite \
  --show-leak-kinds=definite --error-exitcode=1 --num-callers=40 \
  --track-origins=yes $supp --log-file="$log" \
  gst-launch-1.0 -q videotestsrc pattern=ball foreground-color=0xffff2020 \
    background-color=0xff808080 num-buffers=100 ! \
    video/x-raw,format=RGB,width=640,height=480,framerate=30/1 ! \
    vehicleextract min-width=8 min-height=8 ! \
    templatetrack 'targets=320,240;100,100' template-size=32 search-size=64 \
      draw=true tracks-location="$dir/vg-tracks.txt" \
      stats-location="$dir/vg-stats.csv" ! \
    pantiltsink device=dry-run sync=false log-location="$dir/vg-pantilt.csv"
st=$?

grep -E "ERROR SUMMARY|definitely lost|indirectly lost|possibly lost|Invalid (read|write)" "$log"
if [ "$st" -ne 0 ]; then
  cat "$log"
  echo "FAIL: valgrind or the pipeline exited $st"
  exit 1
fi
if grep -q "Invalid read\|Invalid write" "$log"; then
  echo "FAIL: invalid read or write"
  exit 1
fi
# The pipeline did its work: a track line per frame at least (the target
# on the still background stays; the ball's tracks come and go near the
# edges), a stats row per frame, and servo commands.
tracks=$(wc -l <"$dir/vg-tracks.txt" 2>/dev/null || echo 0)
stats=$(wc -l <"$dir/vg-stats.csv" 2>/dev/null || echo 0)
cmds=$(wc -l <"$dir/vg-pantilt.csv" 2>/dev/null || echo 0)
echo "tracks $tracks lines, stats $stats lines, pantilt log $cmds lines"
[ "$tracks" -ge 100 ] || { echo "FAIL: $tracks track lines, expected 100 or more"; exit 1; }
[ "$stats" -eq 101 ] || { echo "FAIL: $stats stats lines, expected 101"; exit 1; }
[ "$cmds" -gt 1 ] || { echo "FAIL: no servo command logged"; exit 1; }
echo "PASS"
