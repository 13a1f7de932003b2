#!/usr/bin/env bash
# The variant suite of experiment 1 (issue 13): every experiment file of
# config/experiments/variants (a variant scene x a feed), through
# scripts/experiment.sh --fast (idra-run: one process, nothing lost;
# --multicast for the three-process path), JOBS at a time, then `idra-report suite` prints and
# writes the R1-R4 table (OUT/suite.tsv, suite.json) and tools/plot/suite.py
# draws OUT/suite.png.
#   scripts/suite.sh [--short] [--split development|held-out] [--feed gray|spectrum] [--jobs N] [--multicast]
#                    [--out DIR] [--seed "S ..."] [--set S.K=V ...] [--build DIR] [--figures]
# --figures also draws each experiment's own figures (off by default: a
# fifth of the suite's time; tools/plot/exp1.py draws them later from the
# per-step CSVs each experiment keeps).
# One configuration for every variant: --set applies to all of them.
set -euo pipefail
cd "$(dirname "$0")/.."
short=() split="" feed="" jobs=2 path=(--fast) figures=(--no-figures) out=build/suite seeds=() sets=() build=build
while [ $# -gt 0 ]; do
  case $1 in
    --short) short=(--short) ;;
    --split) split=$2; shift ;;
    --feed) feed=$2; shift ;;
    --jobs) jobs=$2; shift ;;
    --out) out=$2; shift ;;
    --seed) seeds=(--seed "$2"); shift ;;
    --set) sets+=(--set "$2"); shift ;;
    --build) build=$2; shift ;;
    --multicast) path=() ;;
    --figures) figures=() ;;
    *) echo "suite.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done
report=$build/tools/idra-report/idra-report
[ -x "$report" ] || { echo "suite.sh: $report is not built (ninja -C $build)" >&2; exit 2; }
mkdir -p "$out"
files=()
for f in config/experiments/variants/*.ini; do
  [ -z "$split" ] || [ "$("$report" experiment "$f" --get split)" = "$split" ] || continue
  [ -z "$feed" ] || [[ $f == *_$feed.ini ]] || continue
  files+=("$f")
done
[ ${#files[@]} -gt 0 ] || { echo "suite.sh: no experiment file matches" >&2; exit 2; }
echo "suite: ${#files[@]} experiments, $jobs at a time, into $out"
t0=$(date +%s)
export out build
# one experiment: its log in OUT/NAME.log, its results in OUT/NAME/
run_one() {
  local f=$1; shift
  local name; name=$(basename "$f" .ini)
  if scripts/experiment.sh "$f" --build "$build" --out "$out/$name" "$@" > "$out/$name.log" 2>&1; then
    echo "  $name: $(grep '^median' "$out/$name.log")"
  else
    echo "  $name: FAILED (see $out/$name.log)"
  fi
}
export -f run_one
printf '%s\n' "${files[@]}" |
  xargs -P "$jobs" -I{} bash -c 'run_one "$@"' _ {} ${path[@]+"${path[@]}"} ${figures[@]+"${figures[@]}"} ${short[@]+"${short[@]}"} ${seeds[@]+"${seeds[@]}"} ${sets[@]+"${sets[@]}"}
echo "suite: $(( $(date +%s) - t0 )) s for ${#files[@]} experiments"
status=0
"$report" suite "$out" || status=1
py=/usr/bin/python3
[ -x $py ] || py=python3
if $py -c 'import matplotlib' 2>/dev/null; then $py tools/plot/suite.py "$out" || status=1; fi
exit $status
