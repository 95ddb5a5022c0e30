#!/bin/sh
# libtrack's main job: installs what is missing, builds, and runs the example
# that tracks vehicles on a generated 640x480 sequence and prints what it
# found against the truth.  Usage: scripts/main.sh [frames]
set -eu
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"
scripts/deps.sh build
build="$top/build"
if [ ! -f "$build/build.ninja" ]; then
  meson setup "$build" --buildtype=release -Dtests=disabled -Dbench=disabled >/dev/null
fi
meson compile -C "$build" >/dev/null
"$build/examples/track-synthetic" "$@"
