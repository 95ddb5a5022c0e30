#!/bin/sh
# scripts/files.sh, the move-into-place helpers of pipelines/file-track.sh
# and scripts/main.sh: a new result replaces a regular file (or takes an
# absent one's place) whole, by a rename in its directory, with the mode a
# new file gets; anything else (a fifo, a symbolic link, a directory, a
# device such as /dev/null, any path under /dev) is written in place and
# never renamed over or removed.
# Environment: LT_SCRIPTS_TEST_DIR (a directory for the files).
# Exit status: 0 pass, 1 fail.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
. "$here/../../scripts/files.sh"

fail() {
  echo "FAIL: $*"
  exit 1
}

d=${LT_SCRIPTS_TEST_DIR:-${TMPDIR:-/tmp}}/check-files
rm -rf "$d"
mkdir -p "$d"
umask 022

# A regular target: a temporary file beside it, 0644 under umask 022, then
# renamed over it; nothing else left in the directory.
echo old >"$d/result.txt"
t=$(out_tmp "$d/result.txt")
[ "$t" != "$d/result.txt" ] || fail "out_tmp of a regular file gave the file itself"
[ "$(dirname "$t")" = "$d" ] || fail "out_tmp's file $t is not beside its target"
[ -f "$t" ] && [ ! -s "$t" ] || fail "out_tmp's file $t is not a new empty file"
[ "$(stat -c %a "$t")" = 644 ] || fail "out_tmp's file has mode $(stat -c %a "$t"), not 644"
[ "$(cat "$d/result.txt")" = old ] || fail "out_tmp changed its target"
echo new >"$t"
out_commit "$t" "$d/result.txt" || fail "out_commit refused a regular target"
[ "$(cat "$d/result.txt")" = new ] || fail "out_commit did not move the new content into place"
[ "$(ls -A "$d")" = result.txt ] || fail "left in $d: $(ls -A "$d")"
echo "a regular file: replaced whole, mode 644, nothing left beside it"

# An absent target likewise; out_discard removes the temporary file.
t=$(out_tmp "$d/absent.csv")
[ -f "$t" ] && [ "$t" != "$d/absent.csv" ] || fail "out_tmp of an absent file"
out_discard "$t" "$d/absent.csv"
[ ! -e "$t" ] && [ ! -e "$d/absent.csv" ] || fail "out_discard left $t or made the target"
echo "an absent file: a temporary file beside it, removed by out_discard"

# non_regular NAME: out_tmp gives the target itself, out_commit refuses to
# rename over it (status 1, the target and the new file as they were), and
# out_discard leaves both.
non_regular() {
  target=$1
  what=$2
  was=$(stat -c %F "$target")
  [ "$(out_tmp "$target")" = "$target" ] ||
    fail "$what: out_tmp did not give the target itself"
  echo new >"$d/new"
  st=0
  out_commit "$d/new" "$target" 2>"$d/err" || st=$?
  [ "$st" -eq 1 ] || fail "$what: out_commit exited $st, not 1"
  grep -q "is not a regular file; not replaced" "$d/err" ||
    fail "$what: out_commit said: $(cat "$d/err")"
  [ "$(stat -c %F "$target")" = "$was" ] ||
    fail "$what: it is now a $(stat -c %F "$target"), was a $was"
  [ "$(cat "$d/new")" = new ] || fail "$what: the new content is gone"
  out_discard "$target" "$d/other"
  [ "$(stat -c %F "$target")" = "$was" ] || fail "$what: out_discard removed it"
  rm -f "$d/new" "$d/err"
  echo "$what ($was): written in place, never renamed over or removed"
}

mkfifo "$d/fifo"
non_regular "$d/fifo" "a fifo"
echo kept >"$d/real.txt"
ln -s "$d/real.txt" "$d/link.txt"
non_regular "$d/link.txt" "a symbolic link"
[ "$(cat "$d/real.txt")" = kept ] || fail "the link's target changed"
mkdir "$d/dir"
non_regular "$d/dir" "a directory"
[ -z "$(ls -A "$d/dir")" ] || fail "out_commit moved something into the directory"
non_regular /dev/null /dev/null
[ -c /dev/null ] || fail "/dev/null is no longer a character device"

# Any path under /dev, even an absent one, even through a link to /dev:
# no temporary file is made there, no rename happens there.
for p in /dev/lt-absent-$$ "$d/devlink/lt-absent-$$"; do
  ln -sfn /dev "$d/devlink"
  [ "$(out_tmp "$p")" = "$p" ] || fail "$p: out_tmp made a temporary file under /dev"
  [ ! -e "$p" ] || fail "$p: out_tmp created it"
  echo new >"$d/new"
  st=0
  out_commit "$d/new" "$p" 2>/dev/null || st=$?
  [ "$st" -eq 1 ] && [ ! -e "$p" ] || fail "$p: out_commit moved a file under /dev"
  rm -f "$d/new"
done
echo "under /dev (also through a link): nothing made, nothing renamed"
echo "PASS: scripts/files.sh"
