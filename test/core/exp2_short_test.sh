#!/usr/bin/env bash
# Experiment 2, short (scripts/experiment.sh exp2 --short --seed 0 --preset
# best): net and motor training, 2,000 run iterations and the
# random-movement baseline with the same seed, end to end over LCM.
# Asserts the high-instinct share (phylogenetic > 0.8, last 1,000
# iterations) is at least 2x its random baseline, the metrics JSON, and
# (with matplotlib) the figures and the saved camera frames.
set -eu
build=$(cd "$1" && pwd) src=$(cd "$2" && pwd)
out=$(mktemp -d); trap 'rm -rf "$out"' EXIT
cd "$src"
scripts/experiment.sh exp2 --short --seed 0 --preset best --build "$(realpath --relative-to="$src" "$build")" --out "$out" \
  > "$out/run.txt" 2>&1 || { cat "$out/run.txt"; exit 1; }
line=$(grep '^seed 0: last' "$out/run.txt")
echo "$line"
read -r policy random ratio < <(echo "$line" | sed -E 's/.*high-instinct ([0-9.]+) vs random ([0-9.]+) \(([0-9.]+)x\).*/\1 \2 \3/')
fail=0
awk -v r="$ratio" 'BEGIN{exit !(r >= 2)}' && echo "ok: high-instinct share $policy >= 2x random $random (${ratio}x)" ||
  { echo "FAIL: high-instinct share $policy vs random $random: ${ratio}x < 2x"; fail=1; }
grep -q '"commit"' "$out/metrics.json" && grep -q '"config_hash"' "$out/metrics.json" && grep -q '"ratio_high_instinct"' "$out/metrics.json" &&
  echo "ok: metrics.json with provenance" || { echo "FAIL: metrics.json"; fail=1; }
if /usr/bin/python3 -c 'import matplotlib' 2>/dev/null; then
  for f in seed0_hands.png seed0_relevant.png seed0_learning.png learning_curve.png; do
    [ -s "$out/$f" ] || { echo "FAIL: figure $f not written"; fail=1; }
  done
  ls "$out"/seed0/frames/frame_*.png > /dev/null 2>&1 || { echo "FAIL: no camera frames saved"; fail=1; }
  [ $fail = 1 ] || echo "ok: figures and camera frames written"
fi
exit $fail
