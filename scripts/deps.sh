#!/bin/sh
# Installs the Debian 12 packages that libtrack needs and that are missing.
# Usage: scripts/deps.sh GROUP...   with groups:
#   build  compiler, Meson, ninja, pkg-config, libusb (the Maestro's USB)
#   test   cmocka, OpenCV (the tests' oracle), a C++ compiler, umockdev
#          (an emulated Maestro for the USB servo test), Xvfb and xdotool
#          (the click test, in a real X display), valgrind (the
#          reliability tests' memcheck run)
#   bench  OpenCV (the benchmarks' peer), matplotlib for bench/plot.py; mosquitto
#          (the broker of bench/mqtt.sh)
#   gst    GStreamer 1.22 development files, base and good plugins, the
#          gst-launch-1.0 / gst-inspect-1.0 tools (the plugin and its tests);
#          for pipelines/: x264enc (ugly) and avdec_h264 (libav) for H.264,
#          ximagesink (gstreamer1.0-x), gst-discoverer-1.0 (base-apps: a
#          video's length, for the main job's progress), and GStreamer from
#          /usr/bin/python3 (python3-gi, python3-gst-1.0) for
#          examples/track-app.py; libmosquitto and json-glib for
#          trackpublish (MQTT, JSON), mosquitto for its example
#   fuzz   clang, its libFuzzer and sanitizer runtimes, llvm-symbolizer
#          (.ci/fuzz)
set -eu

pkgs=""
for group in "$@"; do
  case "$group" in
    build) pkgs="$pkgs gcc meson ninja-build pkg-config libusb-1.0-0-dev" ;;
    test) pkgs="$pkgs g++ libcmocka-dev libopencv-dev libusb-1.0-0-dev libumockdev-dev umockdev xvfb xdotool valgrind mosquitto libmosquitto-dev libjson-glib-dev openssl" ;;
    bench) pkgs="$pkgs g++ libopencv-dev python3-matplotlib mosquitto" ;;
    gst) pkgs="$pkgs libgstreamer1.0-dev libgstreamer-plugins-base1.0-dev gstreamer1.0-plugins-base gstreamer1.0-plugins-good gstreamer1.0-tools"
      pkgs="$pkgs gstreamer1.0-plugins-ugly gstreamer1.0-libav gstreamer1.0-x gstreamer1.0-plugins-base-apps python3-gi python3-gst-1.0"
      pkgs="$pkgs libmosquitto-dev libjson-glib-dev mosquitto" ;;
    fuzz) pkgs="$pkgs clang libclang-rt-14-dev llvm-14" ;;
    *) echo "deps.sh: unknown group '$group'" >&2; exit 2 ;;
  esac
done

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
$sudo apt-get update -qq
# shellcheck disable=SC2086
$sudo apt-get install -y -qq --no-install-recommends $missing
