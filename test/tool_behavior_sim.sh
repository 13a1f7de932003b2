#!/bin/sh
# Runs idra-behavior-sim the way a user would: Appendix D's session from a
# script on standard input, argument pairs, bad arguments, and the Fig. D.1 plot.
# usage: tool_behavior_sim.sh MODE TOOL [PYTHON PLOT_SCRIPT]
#   MODE: help | session | args | bad-args | plot
set -u
mode=$1 tool=$2
name=idra-behavior-sim
. "$(dirname "$0")/tool_test_lib.sh"
# Appendix D.2: a state with a good signal, the same state again, a new
# state with a poor signal, that state again. Each of the policy's three
# branches is taken: new movement, best above 0.8, untried, then new.
session() {
  printf '%s\n' '# Appendix D session' '1,1,1,1,1 0.9' '1,1,1,1,1 0.9' '0,0,0,0,0 0.2' '0,0,0,0,0 0.1' |
    "$tool" "$@" >"$tmp/out" 2>"$tmp/err" || { echo "exit $? for the session"; cat "$tmp/err"; failures=$((failures + 1)); }
}
case $mode in
help)
  "$tool" --help >"$tmp/out" || failures=$((failures + 1))
  grep -q '^usage: idra-behavior-sim ' "$tmp/out" || { echo "no usage line"; failures=$((failures + 1)); }
  for opt in --shape --count --sigma --threshold --max-clusters --max-points --policy --out; do
    grep -q -- "$opt" "$tmp/out" || { echo "--help does not mention $opt"; failures=$((failures + 1)); }
  done
  ;;
session)
  session
  expect_line "$tmp/out" "input 0: state (1,1,1,1,1) signal 0.9 -> cluster 0 (founded)"
  grep -q '^chosen movement 0 (new): weights' "$tmp/out" || { echo "input 0 is not a new movement"; failures=$((failures + 1)); }
  expect_line "$tmp/out" "input 1: state (1,1,1,1,1) signal 0.9 -> cluster 0 (joined)"
  grep -q '^chosen movement 0 (best): weights' "$tmp/out" || { echo "input 1 is not the best movement"; failures=$((failures + 1)); }
  expect_line "$tmp/out" "input 2: state (0,0,0,0,0) signal 0.2 -> cluster 1 (founded)"
  grep -q '^chosen movement 0 (untried): weights' "$tmp/out" || { echo "input 2 is not untried"; failures=$((failures + 1)); }
  grep -q '^chosen movement 1 (new): weights' "$tmp/out" || { echo "input 3 is not a new movement"; failures=$((failures + 1)); }
  expect_line "$tmp/out" "table: 2 states x 2 movements ('-' untried)"
  expect_line "$tmp/out" "    0   0.200       -"
  expect_line "$tmp/out" "    1   0.100       -"
  # cosine primitives, a cluster limit: the second state joins cluster 0
  session --shape cosine --max-clusters 1
  expect_line "$tmp/out" "input 2: state (0,0,0,0,0) signal 0.2 -> cluster 0 (assigned, no room for a new cluster)"
  ;;
args)
  "$tool" 1,2 0.5 1,2 0.95 >"$tmp/out" 2>"$tmp/err" || { cat "$tmp/err"; failures=$((failures + 1)); }
  expect_line "$tmp/out" "input 1: state (1,2) signal 0.95 -> cluster 0 (joined)"
  expect_line "$tmp/out" "    0   0.950"
  ;;
bad-args)
  run_bad --count 0
  run_bad --shape square
  run_bad --policy greedy
  run_bad --sigma
  run_bad 1,1 1.5
  run_bad 1,x 0.5
  run_bad 1,1
  run_bad 1,1 0.5 1,1,1 0.5
  printf 'only-one-field\n' | "$tool" >/dev/null 2>"$tmp/err"; [ $? -eq 2 ] || { echo "bad stdin line accepted"; failures=$((failures + 1)); }
  ;;
plot)
  python=$3 script=$4
  session --out "$tmp/csv"
  head -1 "$tmp/csv/primitives.csv" | grep -qx 't,p_0,p_1,p_2,p_3,p_4' || { echo "primitives.csv header"; failures=$((failures + 1)); }
  [ "$(wc -l <"$tmp/csv/movement.csv")" -eq 102 ] || { echo "movement.csv rows"; failures=$((failures + 1)); }
  "$python" "$script" "$tmp/csv" >"$tmp/plot" 2>&1 || { cat "$tmp/plot"; failures=$((failures + 1)); }
  expect_png "$tmp/csv/behavior.png"
  ;;
*)
  echo "unknown mode $mode"; exit 1 ;;
esac
tool_test_finish "$mode"
