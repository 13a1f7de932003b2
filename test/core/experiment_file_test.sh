#!/usr/bin/env bash
# Experiment files (config/experiments): every shipped one loads; broken
# ones are refused with exit 2 and `file:line: [section] key: what is wrong`;
# the target comes from the scene when the instinct board has one kind.
set -u
report=$1 src=$(cd "$2" && pwd)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
for f in "$src"/config/experiments/*.ini; do
  "$report" experiment "$f" > "$tmp/out" 2>&1 || { echo "FAIL: $f does not load:"; cat "$tmp/out"; fail=1; }
done
t=$("$report" experiment "$src/config/experiments/exp1.ini" --get target)
[ "$t" = star ] && echo "ok: exp1's target is the star of board B, read from the scene" || { echo "FAIL: exp1 target '$t'"; fail=1; }
# case NAME TEXT EXPECTED: TEXT as an experiment file next to the shipped ones is refused with EXPECTED
check() {
  mkdir -p "$tmp/experiments"
  printf '%s\n' "$2" > "$tmp/experiments/$1.ini"
  ln -sfn "$src/config/robots" "$tmp/robots"; ln -sfn "$src/config/nets" "$tmp/nets"; ln -sfn "$src/config/scenes" "$tmp/scenes"
  "$report" experiment "$tmp/experiments/$1.ini" > "$tmp/out" 2>&1
  local rc=$?
  if [ $rc -ne 2 ]; then echo "FAIL: $1: exit $rc, expected 2"; cat "$tmp/out"; fail=1; return; fi
  grep -qF -- "$3" "$tmp/out" && echo "ok: $1: $(grep -F -- "$3" "$tmp/out" | head -1)" || { echo "FAIL: $1: expected '$3', got:"; cat "$tmp/out"; fail=1; }
}
head='[experiment]
kind = new_goals
robot = ../robots/nao_sim.ini
net = ../nets/exp1.ini
scene = ../scenes/exp1.ini'
check no_kind '[experiment]
robot = ../robots/nao_sim.ini' "no_kind.ini:1: [experiment] kind: missing (required)"
check bad_kind "${head/new_goals/new_gaols}" "bad_kind.ini:2: [experiment] kind: 'new_gaols' is not one of: new_goals, new_movements"
check bad_board "$head
[protocol]
phases = A C A" "bad_board.ini:6: [protocol] phases: no board C in"
check bad_target "$head
target = dodecahedron" "bad_target.ini:6: [experiment] target: 'dodecahedron' is not a shape kind"
check target_absent "$head
target = hexagon" "[experiment] target: no hexagon on board A of the test phase"
check several_kinds "$head
[protocol]
phases = A A A" "[experiment] target: missing (required): board A of the instinct phase holds several shape kinds"
check misspelt "$head
[protocol]
phase_step = 10" "misspelt.ini:7: [protocol] phase_step: unknown key; did you mean 'phase_steps'?"
check range "$head
[protocol]
instinct_phase = 0" "range.ini:7: [protocol] instinct_phase: 0 is out of range [1, 8]"
check seeds "$head
seeds = 0 x" "[experiment] seeds: '0 x' is not a list of seeds >= 0"
check wrong_kind "${head/new_goals/new_movements}
target = star" "wrong_kind.ini:6: [experiment] target: only for new_goals experiment sections"
# The README's reference of experiment-file keys is the key tables' (idra-report reference).
"$report" reference > "$tmp/ref.md"
awk '/<!-- experiment-keys:begin/{f=1;next} /<!-- experiment-keys:end/{f=0} f' "$src/README.md" > "$tmp/readme.md"
cmp -s "$tmp/ref.md" "$tmp/readme.md" && echo "ok: README experiment keys match the key tables" ||
  { echo "FAIL: README experiment keys differ from idra-report reference:"; diff "$tmp/readme.md" "$tmp/ref.md" | head; fail=1; }
exit $fail
