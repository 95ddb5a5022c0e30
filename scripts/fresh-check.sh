#!/bin/sh
# Proves the README's two commands on a fresh system: makes a minimal
# Debian 12 root with mmdebstrap (variant minbase, about what the debian:12
# container image holds: nothing of libtrack's needs installed), copies the
# checkout's HEAD into it (git archive: no build directories, no
# uncommitted changes), and runs scripts/main.sh and then scripts/test.sh
# inside it, as root in a chroot of a mount namespace of its own.  Each
# installs what it needs from Debian, as on a new machine.  Prints PASS or
# FAIL and the time of each; exits 0 only when both passed.
#
# The root sees /proc, a read-only /sys, and a /dev of its own (a tmpfs
# with null, zero, full, random, urandom, tty and a private devpts): never
# this machine's /dev, so that nothing run inside can replace a device
# here.  The packages come from this machine's own apt sources
# (/etc/apt/sources.list and sources.list.d), as apt uses them here.
#
# Usage: scripts/fresh-check.sh [WORKDIR]      (root; default ./build-fresh)
# Environment:
#   FRESH_KEEP=1     keep the root (WORKDIR/root) afterwards
#   FUZZ_SECONDS     passed on to scripts/test.sh (default 60 there)
# Logs: WORKDIR/mmdebstrap.log, WORKDIR/main.log, WORKDIR/test.log.
set -eu
top=$(cd "$(dirname "$0")/.." && pwd)
work=${1:-$top/build-fresh}
suite=bookworm

if [ "$(id -u)" -ne 0 ]; then
  echo "fresh-check.sh: needs root (mmdebstrap, chroot, mounts)" >&2
  exit 2
fi
"$top/scripts/deps.sh" fresh

# This machine's apt sources: the files apt reads (others, such as
# *.disabled, are not sources).
sources=""
for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list \
  /etc/apt/sources.list.d/*.sources; do
  [ -f "$f" ] && grep -q '^[^#]' "$f" && sources="$sources $f"
done
if [ -z "$sources" ]; then
  echo "fresh-check.sh: no apt sources in /etc/apt" >&2
  exit 1
fi

mkdir -p "$work"
work=$(cd "$work" && pwd)
root=$work/root

# remove_root: deletes the root, but only one that this script made
# (WORKDIR/made-root says so: WORKDIR may be anything) and only when
# nothing is mounted in it (rm -r must never reach a bound directory).
remove_root() {
  [ -e "$root" ] || return 0
  if [ ! -f "$work/made-root" ]; then
    echo "fresh-check.sh: $root was not made by fresh-check.sh; not removed" >&2
    return 1
  fi
  if awk -v r="$root" '$2 == r || index($2, r "/") == 1 { found = 1 }
      END { exit !found }' /proc/self/mounts; then
    echo "fresh-check.sh: $root still has mounts; not removed" >&2
    return 1
  fi
  rm -rf --one-file-system "$root"
  rm -f "$work/made-root"
}
remove_root || exit 1

if ! git -C "$top" diff --quiet HEAD 2>/dev/null; then
  echo "fresh-check.sh: note: uncommitted changes are not checked (HEAD is)"
fi

start=$(date +%s)
echo "== a minimal Debian 12 root (mmdebstrap --variant=minbase $suite)"
: >"$work/made-root"
# shellcheck disable=SC2086
if ! mmdebstrap --variant=minbase --mode=root "$suite" "$root" $sources \
  >"$work/mmdebstrap.log" 2>&1; then
  tail -n 20 "$work/mmdebstrap.log" >&2
  echo "fresh-check.sh: mmdebstrap failed (its log: $work/mmdebstrap.log)" >&2
  exit 1
fi
echo "   $(du -sh --one-file-system "$root" | cut -f1), $(($(date +%s) - start)) s"

mkdir -p "$root/src/libtrack"
git -C "$top" archive --format=tar HEAD | tar -x -C "$root/src/libtrack"
cp /etc/resolv.conf "$root/etc/resolv.conf" 2>/dev/null || true
echo "   checkout: $(git -C "$top" rev-parse --short HEAD) in /src/libtrack"

# in_root LOG COMMAND: runs COMMAND (sh) in the root as root, in a mount
# namespace whose mounts end with it.  The environment is a login's, not
# this machine's.
in_root() {
  log=$1
  shift
  unshare --mount --propagation private sh -eu -c '
    root=$1; shift
    mount -t proc proc "$root/proc"
    mount -t sysfs -o ro sysfs "$root/sys"
    mount -t tmpfs -o mode=755,nosuid tmpfs "$root/dev"
    mknod -m 666 "$root/dev/null" c 1 3
    mknod -m 666 "$root/dev/zero" c 1 5
    mknod -m 666 "$root/dev/full" c 1 7
    mknod -m 666 "$root/dev/random" c 1 8
    mknod -m 666 "$root/dev/urandom" c 1 9
    mknod -m 666 "$root/dev/tty" c 5 0
    mkdir "$root/dev/pts" "$root/dev/shm"
    mount -t devpts -o newinstance,ptmxmode=0666,mode=620 devpts "$root/dev/pts"
    ln -s pts/ptmx "$root/dev/ptmx"
    mount -t tmpfs -o mode=1777,nosuid,nodev tmpfs "$root/dev/shm"
    ln -s /proc/self/fd "$root/dev/fd"
    ln -s /proc/self/fd/0 "$root/dev/stdin"
    ln -s /proc/self/fd/1 "$root/dev/stdout"
    ln -s /proc/self/fd/2 "$root/dev/stderr"
    exec chroot "$root" /usr/bin/env -i HOME=/root TERM=dumb LANG=C.UTF-8 \
      PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
      LIBTRACK_FRESH_CHECK=0 ${FUZZ_SECONDS:+FUZZ_SECONDS=$FUZZ_SECONDS} \
      /bin/sh -c "cd /src/libtrack && $*"
  ' in-root "$root" "$@" >"$log" 2>&1 </dev/null
}

# step NAME COMMAND: runs it in the root, prints PASS/FAIL and its time.
failed=0
step() {
  name=$1
  shift
  t0=$(date +%s)
  if in_root "$work/$name.log" "$@"; then
    r=PASS
  else
    r="FAIL (exit $?)"
    failed=1
  fi
  echo "$r: $* in a fresh root, $(($(date +%s) - t0)) s (log: $work/$name.log)"
  [ "$r" = PASS ] || tail -n 30 "$work/$name.log" | sed 's/^/   | /'
}

echo "== the README's two commands in the fresh root"
step main scripts/main.sh
step test scripts/test.sh

echo "fresh-check.sh: $(($(date +%s) - start)) s in all"
if [ "${FRESH_KEEP:-0}" != 1 ]; then
  remove_root || failed=1
fi
exit "$failed"
