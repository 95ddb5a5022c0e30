#!/bin/sh
# The install lists, against a system on which nothing is installed: each
# group of scripts/deps.sh (through which scripts/main.sh, scripts/test.sh,
# .ci/cross-aarch64, .ci/fuzz and bench/run install) goes through
# `apt-get install --print-uris --no-install-recommends` (what it would
# fetch), as deps.sh installs it, with an empty dpkg status and package lists of its own (fetched from
# this machine's apt sources, for its architecture and arm64).  Fails when
#   - a package is not found or cannot be installed (a wrong name, a
#     conflict, a multiarch package of an architecture not there);
#   - a package that a group brings recommends a lib*-dev package that the
#     group does not bring: a compiler's C library is only a recommends
#     (gcc's libc6-dev, the cross gcc's libc6-dev-arm64-cross), so that
#     --no-install-recommends leaves a compiler that cannot link;
#   - a script installs packages other than through scripts/deps.sh.
# What no simulation shows, a build on a fresh system does:
# scripts/fresh-check.sh runs both commands in a fresh Debian 12 root.
# Environment: LT_SCRIPTS_TEST_DIR (a directory for apt's lists).
# Exit status: 0 pass, 1 fail, 77 skip (no apt-get, no Debian mirror).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/../.." && pwd)
deps=$top/scripts/deps.sh

fail() {
  echo "FAIL: $*"
  exit 1
}

# Every install goes through deps.sh (so that this test sees every list):
# no apt-get or apt install in a command (not in a comment or a message).
bad=$(cd "$top" && grep -rlE '^[^#"'\'']*\<apt(-get)? +([^|;&#"]* )?install\>' \
  scripts pipelines .ci bench tools tests 2>/dev/null |
  grep -vx 'scripts/deps.sh' | grep -vx 'tests/scripts/check-deps.sh' || true)
[ -z "$bad" ] || fail "packages installed other than by scripts/deps.sh in: $bad"

command -v apt-get >/dev/null 2>&1 || { echo "SKIP: no apt-get"; exit 77; }

native=$(dpkg --print-architecture)
dir=${LT_SCRIPTS_TEST_DIR:-${TMPDIR:-/tmp}}/check-deps
mkdir -p "$dir/lists/partial" "$dir/cache/archives/partial"
: >"$dir/status"
# apt with this directory for its state: an empty dpkg status, lists and
# caches of its own (the package cache kept there, whatever apt.conf says).
apt_() {
  tool_=$1
  shift
  "$tool_" -o Dir::State::status="$dir/status" \
    -o Dir::State::Lists="$dir/lists" -o Dir::Cache="$dir/cache" \
    -o Dir::Cache::pkgcache=pkgcache.bin \
    -o Dir::Cache::srcpkgcache=srcpkgcache.bin \
    -o APT::Architecture="$native" \
    -o APT::Architectures::="$native" -o APT::Architectures::=arm64 \
    -o Acquire::Languages=none "$@"
}
if ! apt_ apt-get -qq update >"$dir/update.log" 2>&1; then
  if ls "$dir/lists/"*_Packages* >/dev/null 2>&1; then
    echo "note: apt-get update failed; the lists of an earlier run are used"
    cat "$dir/update.log"
  else
    cat "$dir/update.log"
    echo "SKIP: the Debian mirror of this machine's apt sources is not reachable"
    exit 77
  fi
fi

failed=0
for group in $("$deps" --groups); do
  if [ "$group" = aarch64 ] && [ "$native" != amd64 ]; then
    echo "$group: left out ($native is not the build machine of .ci/cross-aarch64)"
    continue
  fi
  # shellcheck disable=SC2046
  set -- $("$deps" --list "$group")
  [ $# -gt 0 ] || fail "deps.sh --list $group lists nothing"
  # --print-uris: what apt-get would fetch, the resolver's answer without
  # --simulate's ordering of the unpacking (four times the work).  Every
  # package is fetched, nothing being installed: "'URI' NAME_VERSION_ARCH.deb
  # SIZE HASH" for each, NAME:ARCH for another architecture's.
  sim=$dir/$group.uris
  if ! apt_ apt-get install -qq --print-uris --no-install-recommends "$@" \
      >"$sim" 2>&1; then
    cat "$sim"
    echo "FAIL: $group: apt-get cannot install $* on an empty system"
    failed=1
    continue
  fi
  inst=$(awk -v native="$native" '
    $2 ~ /[.]deb$/ {
      n = split($2, f, "_")
      a = f[n]
      sub(/[.]deb$/, "", a)
      print f[1] (a == native || a == "all" ? "" : ":" a)
    }' "$sim")
  [ -n "$inst" ] || { cat "$sim"; fail "$group: apt-get would fetch nothing"; }
  # Each package's recommends, one group of alternatives a line.
  # shellcheck disable=SC2086
  missing=$(apt_ apt-cache depends --no-depends --no-pre-depends --no-suggests \
    --no-conflicts --no-breaks --no-replaces --no-enhances $inst 2>/dev/null |
    awk -v set="$inst" '
      BEGIN { n = split(set, s, "\n"); for (i = 1; i <= n; i++) have[s[i]] = 1 }
      function check(   i, ok, dev) {
        for (i = 1; i <= na; i++) {
          if (alt[i] in have) ok = 1
          if (alt[i] ~ /^lib[^ ]*-dev($|[-:])/) dev = alt[i]
        }
        if (!ok && dev != "") print pkg " recommends " dev
        na = 0
      }
      /^[^ ]/ { pkg = $1; na = 0; next }
      $1 == "|Recommends:" && $2 !~ /^</ { alt[++na] = $2; next }
      $1 == "Recommends:" { if ($2 !~ /^</) alt[++na] = $2; check(); next }
    ' | sort -u)
  if [ -n "$missing" ]; then
    echo "$missing" | sed 's/^/  /'
    echo "FAIL: $group: --no-install-recommends leaves out the development" \
      "files above; name them in scripts/deps.sh's group $group"
    failed=1
    continue
  fi
  echo "$group: $# packages, $(echo "$inst" | wc -l) with what they need," \
    "each lib*-dev that they recommend among them"
done
[ "$failed" -eq 0 ] || exit 1
echo "PASS: every install list of scripts/deps.sh, on an empty system"
