# Sourced (not run) by pipelines/common.sh and scripts/main.sh: results
# that appear whole, or not at all, and never in place of anything that is
# not a regular file.
#
# out_tmp TARGET: prints where to write TARGET's new content, for
# out_commit to move into place: a new empty file beside TARGET (the same
# directory, so that the move is a rename) with the mode that a new file
# gets under the umask.  When TARGET is not an absent or regular file (a
# device such as /dev/null, a fifo, a symbolic link, a directory) or lies
# under /dev, it prints TARGET itself: such a target is written in place,
# never replaced.
out_tmp() {
  if out_in_place_ "$1"; then
    echo "$1"
    return 0
  fi
  t_=$(mktemp "$(dirname "$1")/.$(basename "$1").XXXXXX") || return 1
  chmod "$(printf '%o' $((0666 & ~0$(umask))))" "$t_"
  echo "$t_"
}

# out_commit TMP TARGET: moves TMP (from out_tmp) over TARGET; nothing when
# TMP is TARGET.  Refuses (status 1, TMP left where it is) when TARGET is
# not an absent or regular file: a rename would replace a device node or a
# link, or move TMP into a directory.
out_commit() {
  [ "$1" = "$2" ] && return 0
  if out_in_place_ "$2"; then
    echo "$(basename "$0"): $2 is not a regular file; not replaced" \
      "(the new content is in $1)" >&2
    return 1
  fi
  mv -f -- "$1" "$2"
}

# out_discard TMP TARGET: removes TMP (from out_tmp), unless it is TARGET
# itself or not a regular file.
out_discard() {
  if [ "$1" != "$2" ] && [ -f "$1" ] && [ ! -L "$1" ]; then
    rm -f -- "$1"
  fi
}

# Whether PATH is to be written in place: it exists as something other
# than a regular file, or it is under /dev.
out_in_place_() {
  d_=$(cd -P -- "$(dirname -- "$1")" 2>/dev/null && pwd) || d_=$(dirname -- "$1")
  case "$d_/" in
    /dev/*) return 0 ;;
  esac
  [ -L "$1" ] && return 0
  [ -e "$1" ] && [ ! -f "$1" ] && return 0
  return 1
}
