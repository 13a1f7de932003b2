#!/usr/bin/env bash
# The main job of the README: experiment 1 of the thesis (new goals, §5.1)
# end to end on the simulated NAO, on a fresh machine. Installs what is
# missing (Debian packages), builds, then runs scripts/experiment.sh exp1:
# for seeds 0-4, idra-sim + idra-core over LCM in a private
# network namespace, ICA training on board A, then phases A / B / A of
# 1,000 steps; idra-report computes R1, R2, R3 and tools/plot draws the
# figures. About two minutes on 2 cores. Extra options go to
# experiment.sh (e.g. --seed 0, --short, --set module:im1.creation_gate=0.7).
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/lib/common.sh

started=$(date +%s)
ensure_packages
echo "building (meson, ninja -C build)"
meson_configure build
ninja -C build >/dev/null
echo "built in $(elapsed $started); experiment 1, seeds 0-4: training, then phases A / B / A"
out=build/demo/exp1
scripts/experiment.sh exp1 --out "$out" "$@"
echo
echo "IDRA demo, experiment 1, $(elapsed $started) in all (targets: median R1 >= 3, R2 >= 2, R3 >= 1.5):"
grep "median over" "$out/metrics.txt" | sed "s/^/  /" || true
echo "  metrics:  $out/metrics.json (per seed, median, min, max; commit, build variant, config hash)"
echo "  figures:  $(ls "$out"/*_gaze.png | head -1) (gaze points on each board, per phase)"
echo "            $(ls "$out"/*_signals.png | head -1) (phylogenetic red, ontogenetic blue)"
echo "  logs:     $out/seed*/run.lcmlog (seed 0 with camera frames: replay it with idra-core --replay)"
