#!/bin/sh
# Checks that libtrack and libtrack-servo install (headers, shared libraries
# exporting only their API, pkg-config files; libtrack itself free of
# libusb) and work as a Meson subproject, by building two small consumers
# both ways.  Usage: scripts/check-install.sh BUILD_DIR WORK_DIR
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
servo_so="$root/$libdir/libtrack-servo.so"
test -f "$root/include/libtrack/libtrack.h"
test -f "$root/include/libtrack/lt-servo.h"
test -f "$root/$libdir/pkgconfig/libtrack.pc"
test -f "$root/$libdir/pkgconfig/libtrack-servo.pc"

# Only lt_ symbols may be exported.
for lib in "$so" "$servo_so"; do
  bad=$(nm -D --defined-only "$lib" | awk '$2 ~ /[TDBR]/ {print $3}' | grep -v '^lt_' || true)
  if [ -n "$bad" ]; then
    echo "$(basename "$lib") exports symbols outside its API:" >&2
    echo "$bad" >&2
    exit 1
  fi
  # ... and each is declared in an installed header: no undocumented ABI.
  for sym in $(nm -D --defined-only "$lib" | awk '$2 ~ /[TDBR]/ {print $3}'); do
    if ! grep -qw -- "$sym" "$root"/include/libtrack/*.h; then
      echo "$(basename "$lib") exports $sym, which no installed header declares" >&2
      exit 1
    fi
  done
  echo "   $(basename "$lib") exports $(nm -D --defined-only "$lib" | awk '$2 ~ /T/' | wc -l) functions, all lt_* and in the installed headers"
done

# The compute library does no device I/O: no libusb, no servo symbol.
if readelf -d "$so" | grep -q 'NEEDED.*libusb' ||
    grep -q usb "$root/$libdir/pkgconfig/libtrack.pc" ||
    nm -D --defined-only "$so" | grep -q ' lt_servo_'; then
  echo "libtrack.so links libusb or carries the servo drivers" >&2
  exit 1
fi
echo "   libtrack.so needs $(readelf -d "$so" | sed -n 's/.*NEEDED.*\[\(.*\)\]/\1/p' | tr '\n' ' ')"

echo "-- programs built with pkg-config against the installed copy"
for p in consumer:libtrack consumer-servo:libtrack-servo; do
  PKG_CONFIG_SYSROOT_DIR="$work/stage" PKG_CONFIG_PATH="$root/$libdir/pkgconfig" \
    cc -std=c99 -pedantic -Werror -o "$work/${p%%:*}-pc" "$top/tests/consumer/${p%%:*}.c" \
    $(PKG_CONFIG_SYSROOT_DIR="$work/stage" PKG_CONFIG_PATH="$root/$libdir/pkgconfig" pkg-config --cflags --libs "${p#*:}")
  LD_LIBRARY_PATH="$root/$libdir" "$work/${p%%:*}-pc"
done

echo "-- the same programs with libtrack as a Meson subproject"
mkdir -p "$work/sub/subprojects"
cp "$top/tests/consumer/meson.build" "$top/tests/consumer/consumer.c" \
  "$top/tests/consumer/consumer-servo.c" "$work/sub/"
ln -s "$top" "$work/sub/subprojects/libtrack"
meson setup "$work/sub/build" "$work/sub" -Dlibtrack:tests=disabled \
  -Dlibtrack:opencv=disabled -Dlibtrack:bench=disabled -Dlibtrack:tools=disabled >/dev/null
meson compile -C "$work/sub/build" >/dev/null
"$work/sub/build/consumer"
"$work/sub/build/consumer-servo"
