#!/bin/sh
# Installs the Debian 12 packages that libtrack needs and that are missing.
# Usage: scripts/deps.sh GROUP...          installs what is missing
#        scripts/deps.sh --list GROUP...   prints the packages, one a line
#        scripts/deps.sh --groups          prints the groups
# with groups:
#   build  compiler (and its C library: libc6-dev is only a recommends of
#          gcc), Meson, ninja, pkg-config, libusb (the Maestro's USB)
#   test   cmocka, OpenCV (the tests' oracle), a C++ compiler, umockdev
#          (an emulated Maestro for the USB servo test), Xvfb and xdotool
#          (the click test, in a real X display), valgrind (the
#          reliability tests' memcheck run), python3-onnx (the small
#          ONNX nets that vehicledetect's test makes), python3-opencv (the
#          project's model checked in OpenCV's importer), locales (the
#          sources from which test-roi builds a decimal-comma locale),
#          mosquitto, libmosquitto-dev, libjson-glib-dev and openssl
#          (trackpublish and its test against a real broker with TLS)
#   bench  OpenCV (the benchmarks' peer), python3 (bench/check-results.py,
#          bench/run's last step), matplotlib for tools/plot.py,
#          libpng and libjpeg (tools/hover reads the photographs),
#          python3-venv (bench/mot-peers.sh's venv for the peer tracker),
#          mosquitto (the broker of bench/mqtt.sh), gstreamer1.0-opencv
#          (cvtracker and templatematch, bench/peers.sh's peers)
#   gst    GStreamer 1.22 development files, base and good plugins, the
#          gst-launch-1.0 / gst-inspect-1.0 tools (the plugin and its tests);
#          for pipelines/: x264enc (ugly) and avdec_h264 (libav) for H.264,
#          ximagesink (gstreamer1.0-x), gst-discoverer-1.0 (base-apps: a
#          video's length, for the main job's progress), and GStreamer from
#          /usr/bin/python3 (python3-gi, python3-gst-1.0) for
#          examples/track-app.py; libmosquitto and json-glib for
#          trackpublish (MQTT, JSON), mosquitto for its example;
#          python3-matplotlib for the main job's summary.json and
#          counts.png (scripts/summary.py)
#   dnn    OpenCV's development files (its DNN module) and a C++ compiler:
#          vehicledetect, the learned detector of the main job
#   fuzz   clang, its libFuzzer and sanitizer runtimes, llvm-symbolizer
#          (.ci/fuzz)
#   aarch64  the cross compiler with the arm64 C library it links against
#          (libc6-dev-arm64-cross, only a recommends of the compiler),
#          qemu-user, cmocka for arm64 (multiarch: the arm64 architecture
#          is added when missing), Meson (.ci/cross-aarch64)
#   fresh  mmdebstrap and git (scripts/fresh-check.sh)
# Packages are installed with --no-install-recommends, so every group names
# all it needs; tests/scripts checks each group against an empty system.
set -eu

groups="build test bench gst dnn fuzz aarch64 fresh"
if [ "${1:-}" = --groups ]; then
  echo "$groups"
  exit 0
fi
list=0
if [ "${1:-}" = --list ]; then
  list=1
  shift
fi

pkgs=""
for group in "$@"; do
  case "$group" in
    build) pkgs="$pkgs gcc libc6-dev meson ninja-build pkg-config libusb-1.0-0-dev" ;;
    test) pkgs="$pkgs g++ libcmocka-dev libopencv-dev libusb-1.0-0-dev libumockdev-dev umockdev xvfb xdotool valgrind python3-onnx python3-opencv locales mosquitto libmosquitto-dev libjson-glib-dev openssl" ;;
    bench) pkgs="$pkgs g++ libopencv-dev python3 python3-matplotlib libpng-dev libjpeg62-turbo-dev python3-venv mosquitto gstreamer1.0-opencv" ;;
    gst) pkgs="$pkgs libgstreamer1.0-dev libgstreamer-plugins-base1.0-dev gstreamer1.0-plugins-base gstreamer1.0-plugins-good gstreamer1.0-tools"
      pkgs="$pkgs gstreamer1.0-plugins-ugly gstreamer1.0-libav gstreamer1.0-x gstreamer1.0-plugins-base-apps python3-gi python3-gst-1.0"
      pkgs="$pkgs libmosquitto-dev libjson-glib-dev mosquitto python3-matplotlib" ;;
    dnn) pkgs="$pkgs g++ libopencv-dev" ;;
    fuzz) pkgs="$pkgs clang libclang-rt-14-dev llvm-14" ;;
    fresh) pkgs="$pkgs mmdebstrap git" ;;
    aarch64) pkgs="$pkgs gcc-aarch64-linux-gnu libc6-dev-arm64-cross qemu-user meson ninja-build pkg-config libcmocka-dev:arm64" ;;
    *) echo "deps.sh: unknown group '$group' (groups: $groups)" >&2; exit 2 ;;
  esac
done

if [ "$list" = 1 ]; then
  for p in $pkgs; do echo "$p"; done | awk '!seen[$0]++'
  exit 0
fi

missing=""
for p in $pkgs; do
  # dpkg-query prints "install ok installed" for a package that is there.
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed"; then
    case " $missing " in *" $p "*) ;; *) missing="$missing $p" ;; esac
  fi
done
[ -z "$missing" ] && exit 0

echo "Installing missing Debian packages:$missing"
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
# Multiarch packages (name:arch) need their architecture added first.
for arch in $(printf '%s\n' $missing | sed -n 's/^[^:]*://p' | sort -u); do
  if ! dpkg --print-foreign-architectures | grep -qx "$arch"; then
    $sudo dpkg --add-architecture "$arch"
  fi
done
# apt-get, waiting while another apt or dpkg holds its lock (on a machine
# just booted, apt's daily timer often does): dpkg's lock by its own
# DPkg::Lock::Timeout, the package lists' lock (which apt-get update takes,
# and which that option does not cover in Debian 12's apt) by trying again
# every 10 s, for up to 10 minutes in all.  Any other failure is final.
apt_get() {
  tries=0
  while :; do
    if $sudo apt-get -o DPkg::Lock::Timeout=600 "$@" 2>"$tmp_err"; then
      cat "$tmp_err" >&2
      return 0
    fi
    cat "$tmp_err" >&2
    if ! grep -q 'Could not get lock' "$tmp_err" || [ "$tries" -ge 60 ]; then
      return 1
    fi
    tries=$((tries + 1))
    echo "deps.sh: apt is busy (its lock is held); trying again in 10 s" >&2
    sleep 10
  done
}
tmp_err=$(mktemp)
trap 'rm -f "$tmp_err"' EXIT
apt_get update -qq
# shellcheck disable=SC2086
apt_get install -y -qq --no-install-recommends $missing
