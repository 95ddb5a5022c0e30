#!/bin/sh
# Installs the Debian 12 packages that libtrack needs and that are missing.
# Usage: scripts/deps.sh GROUP...   with groups:
#   build  compiler, Meson, ninja, pkg-config
#   test   cmocka, OpenCV (the tests' oracle), a C++ compiler
#   bench  OpenCV (the benchmarks' peer)
set -eu

pkgs=""
for group in "$@"; do
  case "$group" in
    build) pkgs="$pkgs gcc meson ninja-build pkg-config" ;;
    test) pkgs="$pkgs g++ libcmocka-dev libopencv-dev" ;;
    bench) pkgs="$pkgs g++ libopencv-dev" ;;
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
