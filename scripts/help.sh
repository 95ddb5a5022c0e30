# Sourced by scripts/main.sh and pipelines/common.sh: --help for a script,
# from the comment at its top (what it does, its usage and its settings),
# so that the text a person reads there and the text --help prints are one.

# script_help SCRIPT [COMMON]: prints SCRIPT's header comment (the lines
# after #! up to the first that is no comment), without the leading "# ";
# then, with COMMON, the settings that COMMON's header gives every script
# (from its "Environment, for every script:" line on).
script_help() {
  awk 'NR == 1 { next } !/^#/ { exit } { sub(/^# ?/, ""); print }' "$1"
  [ $# -lt 2 ] && return 0
  echo
  awk '!/^#/ { exit } /^# Environment, for every script:/ { on = 1 }
    on { sub(/^# ?/, ""); print }' "$2"
}
