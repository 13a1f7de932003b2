#!/usr/bin/env bash
# Experiment 1, short (scripts/experiment.sh exp1 --short --seed 0): 500
# ICA samples, phases of 400 steps, end to end over LCM. Asserts that
# categories are created only in phase 2 and R1 >= 2.
set -eu
build=$(cd "$1" && pwd) src=$(cd "$2" && pwd)
out=$(mktemp -d); trap 'rm -rf "$out"' EXIT
cd "$src"
scripts/experiment.sh exp1 --short --seed 0 --build "$(realpath --relative-to="$src" "$build")" --out "$out" > "$out/run.txt" 2>&1 ||
  { cat "$out/run.txt"; exit 1; }
grep '^seed 0:' "$out/run.txt"
line=$(grep '^seed 0: .* steps;' "$out/run.txt")
read -r c1 c2 c3 < <(echo "$line" | sed -E 's/.*categories per phase ([0-9]+) ([0-9]+) ([0-9]+).*/\1 \2 \3/')
r1=$(echo "$line" | sed -E 's/.*R1 ([0-9.]+).*/\1/')
fail=0
[ "$c1" -eq 0 ] && [ "$c2" -gt 0 ] && [ "$c3" -eq 0 ] && echo "ok: categories only in phase 2 ($c1 $c2 $c3)" || { echo "FAIL: categories $c1 $c2 $c3"; fail=1; }
awk -v r="$r1" 'BEGIN{exit !(r >= 2)}' && echo "ok: R1 $r1 >= 2" || { echo "FAIL: R1 $r1 < 2"; fail=1; }
grep -q '"commit"' "$out/metrics.json" && grep -q '"config_hash"' "$out/metrics.json" && echo "ok: metrics.json with provenance" || { echo "FAIL: metrics.json"; fail=1; }
exit $fail
