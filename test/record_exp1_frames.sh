#!/usr/bin/env bash
# Records an experiment-1 log and keeps its camera frames, the inputs of the
# replay test replay_exp1_log (test/meson.build): scripts/experiment.sh exp1
# --fast --short --seed 0 (training, then the phases A, B, A of 400 steps,
# idra-run logging every channel), then test/log_frames writes STEPS frames,
# every STRIDE-th step, to OUT. The 70 MB log is removed.
# usage: record_exp1_frames.sh SOURCE_ROOT BUILD_ROOT LOG_FRAMES OUT STEPS STRIDE
set -euo pipefail
src=$1 build=$2 log_frames=$3 out=$4 steps=$5 stride=$6
tmp=$(mktemp -d "$build/exp1_log.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
"$src/scripts/experiment.sh" exp1 --fast --short --seed 0 --no-figures --out "$tmp" --build "$build" \
  >"$tmp/experiment.txt" 2>&1 || { cat "$tmp/experiment.txt" >&2; exit 1; }
"$log_frames" "$tmp/seed0/run.lcmlog" "$out" "$steps" "$stride"
