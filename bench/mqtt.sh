#!/bin/sh
# What publishing the tracks to MQTT costs (bench/bench-mqtt.c): trackpublish's
# CPU per message beside vehicleextract ! templatetrack's per frame at
# 640x480, and the most messages a second one local mosquitto takes from
# 1, 8 and 32 pipelines.  Starts a mosquitto of its own on 127.0.0.1 at a
# free port (no persistence, anonymous), stops it at the end.  Prints
# Markdown tables.
#
#   bench/mqtt.sh [BUILD_DIR [SECONDS]]
#
# BUILD_DIR  a meson build with -Dbench=enabled -Dgst=enabled and
#            libmosquitto, json-glib (default build-bench); it needs
#            bench/bench-mqtt and gst-plugin/.
# SECONDS    how long each N pushes (default 3).
set -eu

here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$(dirname "$here")/build-bench}
seconds=${2:-3}
prog=$build/bench/bench-mqtt
mosquitto=/usr/sbin/mosquitto

if [ ! -x "$prog" ]; then
  echo "bench/mqtt.sh: no $prog (trackpublish needs libmosquitto-dev and libjson-glib-dev)" >&2
  exit 1
fi
if [ ! -x "$mosquitto" ]; then
  echo "bench/mqtt.sh: no $mosquitto (Debian's mosquitto; scripts/deps.sh test)" >&2
  exit 1
fi

dir=$(mktemp -d)
broker=""
cleanup() {
  [ -n "$broker" ] && kill "$broker" 2>/dev/null && wait "$broker" 2>/dev/null
  rm -rf "$dir"
}
trap cleanup EXIT INT TERM

# A free port: bound by python3 to port 0, then released.
port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
cat >"$dir/mosquitto.conf" <<CONF
listener $port 127.0.0.1
persistence false
allow_anonymous true
CONF
"$mosquitto" -c "$dir/mosquitto.conf" >"$dir/mosquitto.log" 2>&1 &
broker=$!
i=0
until python3 -c "import socket; socket.create_connection(('127.0.0.1', $port), 1)" 2>/dev/null; do
  i=$((i + 1))
  if [ "$i" -gt 100 ]; then
    echo "bench/mqtt.sh: mosquitto did not take connections on port $port" >&2
    cat "$dir/mosquitto.log" >&2
    exit 1
  fi
  sleep 0.05
done
echo "mosquitto $("$mosquitto" -h 2>/dev/null | sed -n 's/^mosquitto version //p' | head -n 1) on 127.0.0.1:$port"
echo
"$prog" --port "$port" --seconds "$seconds"
