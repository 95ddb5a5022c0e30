#!/bin/sh
# Checks that libtrack installs (headers, shared library exporting only its
# API, pkg-config file) and works as a Meson subproject, by building a small
# consumer both ways.  Usage: scripts/check-install.sh BUILD_DIR WORK_DIR
set -eu
top=$(cd "$(dirname "$0")/.." && pwd)
build=$1
work=$2
# WORK_DIR is removed first: never a system directory.
case "$(realpath -m -- "$work")" in
  / | /dev | /dev/* | /proc | /proc/* | /sys | /sys/* | /usr | /etc | /root | /home)
    echo "check-install.sh: refusing to use $work as its work directory" >&2
    exit 2 ;;
esac
rm -rf "$work"
mkdir -p "$work"

echo "-- meson install into a staging prefix"
meson install -C "$build" --destdir "$work/stage" >/dev/null
prefix=$(meson introspect "$build" --buildoptions |
  python3 -c 'import json,sys; print([o["value"] for o in json.load(sys.stdin) if o["name"]=="prefix"][0])')
libdir=$(meson introspect "$build" --buildoptions |
  python3 -c 'import json,sys; print([o["value"] for o in json.load(sys.stdin) if o["name"]=="libdir"][0])')
root="$work/stage$prefix"
so="$root/$libdir/libtrack.so"
test -f "$root/include/libtrack/libtrack.h"
test -f "$root/$libdir/pkgconfig/libtrack.pc"

# Only lt_ symbols may be exported.
bad=$(nm -D --defined-only "$so" | awk '$2 ~ /[TDBR]/ {print $3}' | grep -v '^lt_' || true)
if [ -n "$bad" ]; then
  echo "libtrack.so exports symbols outside its API:" >&2
  echo "$bad" >&2
  exit 1
fi
echo "   exports $(nm -D --defined-only "$so" | awk '$2 ~ /T/' | wc -l) functions, all lt_*"

echo "-- a program built with pkg-config against the installed copy"
PKG_CONFIG_SYSROOT_DIR="$work/stage" PKG_CONFIG_PATH="$root/$libdir/pkgconfig" \
  cc -std=c99 -pedantic -Werror -o "$work/consumer-pc" "$top/tests/consumer/consumer.c" \
  $(PKG_CONFIG_SYSROOT_DIR="$work/stage" PKG_CONFIG_PATH="$root/$libdir/pkgconfig" pkg-config --cflags --libs libtrack)
LD_LIBRARY_PATH="$root/$libdir" "$work/consumer-pc"

echo "-- the same program with libtrack as a Meson subproject"
mkdir -p "$work/sub/subprojects"
cp "$top/tests/consumer/meson.build" "$top/tests/consumer/consumer.c" "$work/sub/"
ln -s "$top" "$work/sub/subprojects/libtrack"
meson setup "$work/sub/build" "$work/sub" -Dlibtrack:tests=disabled \
  -Dlibtrack:opencv=disabled -Dlibtrack:bench=disabled -Dlibtrack:tools=disabled >/dev/null
meson compile -C "$work/sub/build" >/dev/null
"$work/sub/build/consumer"
