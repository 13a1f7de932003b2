# Helpers of the placed-net tests (sourced; $report is idra-report).

# commands OUT LOG...: the command payloads of the logs in order, a step the robot repeated counted once.
commands() {
  local out=$1 log
  shift
  for log in "$@"; do "$report" commands "$log"; done | uniq > "$out"
}

# same_commands WANT GOT: 0 when GOT holds WANT's commands (at least one); else prints the first differences.
same_commands() {
  [ -s "$1" ] && cmp -s "$1" "$2" && return 0
  echo "  $(wc -l < "$1") commands wanted, $(wc -l < "$2") got; first differences:"
  diff "$1" "$2" | cut -c1-100 | head -4
  return 1
}

# links_clean NODE_OUTPUT...: 0 when no node dropped a link message as malformed, beyond its window or
# foreign, and every stale one can be a copy a node sent again (a repeated or waited-for step: each resent
# message reaches the other nodes); else prints the nodes' link lines.
links_clean() {
  local lines stale resent
  lines=$(grep -h "link messages sent" "$@")
  stale=$(echo "$lines" | grep -o '[0-9]* stale' | awk '{s += $1} END {print s + 0}')
  resent=$(echo "$lines" | grep -o '([0-9]* sent again' | tr -d '(' | awk '{s += $1} END {print s + 0}')
  if [ "$(echo "$lines" | wc -l)" -eq $# ] && ! echo "$lines" | grep -v " 0 malformed, [0-9]* stale, 0 beyond the window, 0 foreign" |
     grep -q . && [ "$stale" -le $((resent * ($# - 1))) ]; then
    return 0
  fi
  echo "$lines"
  return 1
}
