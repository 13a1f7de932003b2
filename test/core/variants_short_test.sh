#!/usr/bin/env bash
# Two variants of the suite, short, through the file-driven in-process path
# (scripts/experiment.sh FILE --fast --short): one development, one
# held-out, each with a target other than the thesis's star. Asserts that
# the metrics exist (R1-R4), that the target scored is the one the
# experiment file names, and that idra-report suite tabulates both.
set -eu
build=$(cd "$1" && pwd) src=$(cd "$2" && pwd)
out=$(mktemp -d); trap 'rm -rf "$out"' EXIT
cd "$src"
rel=$(realpath --relative-to="$src" "$build")
fail=0
for name in other_target_circle_gray layout_7_hexagon_gray; do
  file=config/experiments/variants/$name.ini
  want=$("$build/tools/idra-report/idra-report" experiment "$file" --get target)
  split=$("$build/tools/idra-report/idra-report" experiment "$file" --get split)
  scripts/experiment.sh "$file" --fast --short --seed 0 --build "$rel" --out "$out/$name" > "$out/$name.txt" 2>&1 ||
    { cat "$out/$name.txt"; exit 1; }
  grep -q "\"target\": \"$want\"" "$out/$name/metrics.json" && grep -q '"r4"' "$out/$name/metrics.json" &&
    grep -q "^seed 0: .*($want share" "$out/$name.txt" &&
    echo "ok: $name ($split): target $want from the file; $(grep '^median' "$out/$name.txt")" ||
    { echo "FAIL: $name: target or metrics"; cat "$out/$name.txt"; fail=1; }
done
"$build/tools/idra-report/idra-report" suite "$out" > "$out/suite.txt" || { cat "$out/suite.txt"; fail=1; }
[ "$(tail -n +2 "$out/suite.tsv" | wc -l)" -eq 2 ] && grep -q held-out "$out/suite.tsv" && grep -q development "$out/suite.tsv" &&
  echo "ok: idra-report suite tabulates both" || { echo "FAIL: suite table"; cat "$out/suite.txt"; fail=1; }
# one summary line per split and feed, in the text and in the JSON
grep -q "^development .* 1 runs: median R1 .* below 1.2: " "$out/suite.txt" &&
  grep -q "^held-out .* 1 runs: median R1 .* below 1.2: " "$out/suite.txt" &&
  python3 -c 'import json, sys; d = json.load(open(sys.argv[1])); assert len(d["runs"]) == 2 and len(d["splits"]) == 2' \
    "$out/suite.json" && echo "ok: split summaries" || { echo "FAIL: split summaries"; cat "$out/suite.txt"; fail=1; }
exit $fail
