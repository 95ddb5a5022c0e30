#!/bin/sh
# libtrack's whole test suite, as CI runs it: installs what is missing,
# builds with -Werror, and runs every test
#   1. with the fastest SIMD kernels this CPU has,
#   2. again with the C reference kernels forced (LIBTRACK_SIMD=c),
#   3. a check that it installs and works as a Meson subproject,
#   4. in an AddressSanitizer + UndefinedBehaviorSanitizer build,
#   5. the ThreadSanitizer test (suite tsan) in a -Db_sanitize=thread
#      build of only the plugin and that test,
#   6. cross-built for aarch64 (NEON) and run under qemu-user,
#   7. libFuzzer targets (fuzz/, clang), FUZZ_SECONDS each (default 60),
#   8. on CI (CI=true) or with LIBTRACK_FRESH_CHECK=1 (as root),
#      scripts/fresh-check.sh: both of the README's commands in a fresh
#      Debian 12 root (long: it installs the packages and builds everything
#      again; LIBTRACK_FRESH_CHECK=0 skips it on CI),
# and last, a check that /dev/null is still the character device it was.
# Usage: scripts/test.sh      (build directories go under ./build-ci/)
set -eu
top=$(cd "$(dirname "$0")/.." && pwd)
cd "$top"
scripts/deps.sh build test gst

out="$top/build-ci"
mkdir -p "$out"

setup() {
  dir=$1; shift
  if [ ! -f "$dir/build.ninja" ]; then
    meson setup "$dir" -Dwerror=true "$@"
  fi
  meson compile -C "$dir"
}

echo "== native build, fastest kernels"
setup "$out/native"
meson test -C "$out/native" --print-errorlogs

echo "== native build, C kernels forced"
# The scripts suite (install lists, file helpers) runs no kernel: once is
# enough.
LIBTRACK_SIMD=c meson test -C "$out/native" --no-suite scripts --print-errorlogs

echo "== install, pkg-config and Meson subproject use"
scripts/check-install.sh "$out/native" "$out/install-check"

echo "== AddressSanitizer + UndefinedBehaviorSanitizer"
setup "$out/asan" -Db_sanitize=address,undefined -Db_lundef=false
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export ASAN_OPTIONS UBSAN_OPTIONS
if ! meson test -C "$out/asan" --print-errorlogs; then
  # A test whose only failure is a crash of LeakSanitizer's own tracer at
  # exit (seen once in the fresh root, in vehicledetect's test, all its
  # cases passed) runs once more; any other failure fails here.
  again=$(/usr/bin/python3 scripts/lsan-retry.py "$out/asan")
  for t in $again; do
    echo "WARNING: $t: LeakSanitizer's tracer crashed, not the test; running it again"
    meson test -C "$out/asan" --no-rebuild --print-errorlogs "$t"
  done
fi
unset ASAN_OPTIONS UBSAN_OPTIONS

echo "== ThreadSanitizer: the pipeline while other threads change it"
if [ ! -f "$out/tsan/build.ninja" ]; then
  meson setup "$out/tsan" -Dwerror=true -Db_sanitize=thread -Db_lundef=false \
    -Dopencv=disabled -Dbench=disabled
fi
meson compile -C "$out/tsan" gstlibtrack test-tsan
meson test -C "$out/tsan" --no-rebuild --suite tsan --print-errorlogs

echo "== aarch64 cross build under qemu-user"
.ci/cross-aarch64 "$out/aarch64"

echo "== libFuzzer targets, ${FUZZ_SECONDS:-60} s each"
.ci/fuzz "$out/fuzz"

# The fresh root: on CI (CI=true) unless LIBTRACK_FRESH_CHECK=0, elsewhere
# only with LIBTRACK_FRESH_CHECK=1.  Its own run fuzzes each target for
# FRESH_FUZZ_SECONDS (default 10): the fuzzers ran in full just above.
fresh=${LIBTRACK_FRESH_CHECK:-0}
if [ "${CI:-}" = true ] && [ -z "${LIBTRACK_FRESH_CHECK:-}" ]; then
  fresh=1
fi
if [ "$fresh" = 1 ]; then
  echo "== the two commands in a fresh Debian 12 root"
  FUZZ_SECONDS=${FRESH_FUZZ_SECONDS:-10} scripts/fresh-check.sh "$out/fresh"
fi

# Nothing above may have removed or replaced a device: /dev/null is still
# the null device (character device 1:3), not a file that took its place.
echo "== /dev/null is still the null device"
if [ ! -c /dev/null ] || [ "$(stat -c %t:%T /dev/null)" != 1:3 ]; then
  ls -l /dev/null >&2
  echo "test.sh: FAIL: /dev/null is no longer the null device" \
    "(character device 1:3): something removed or replaced it" >&2
  exit 1
fi
