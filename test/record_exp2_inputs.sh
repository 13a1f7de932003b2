#!/usr/bin/env bash
# Records an experiment-2 log and keeps its camera frames and right-arm joint
# states, the inputs of the replay test replay_exp2_log (test/meson.build):
# the sessions of `scripts/experiment.sh exp2 --fast --seed 0` up to a
# trained state (idra-run train-net, then train-motor: session 1000, seed 0),
# shortened to stay cheap at build time (each module and the motor on 500
# samples, im1 on 1,100 as its 1,024 inputs need: 2,100 steps, about 6 s,
# instead of the experiment's 6,000 steps, 13 s), then 1,500 steps in run
# mode (session 1500, not logged: the daemon's motor keeps learning from the
# instinct as in a real run; 3-7 s), then a run-mode session of STEPS steps
# (session 2000) in RUN_SCENE (test/exp2_ball_in_view.ini: the arm starts
# with the ball in view) logging every channel (the experiment's run logs
# omit IDRA_CAMERA). Straight after train-motor the daemon's movements took
# the ball out of view within 2 steps from any start tried; after the 1,500
# steps they bring it back, and the replayed instinct fires on 22 of 300
# steps. test/log_frames
# --joints writes each step's frame to OUT and its 4 arm joints to JOUT. The
# log and the state are removed.
# usage: record_exp2_inputs.sh SOURCE_ROOT BUILD_ROOT LOG_FRAMES OUT JOUT STEPS RUN_SCENE
set -euo pipefail
src=$1 build=$2 log_frames=$3 out=$4 jout=$5 steps=$6 run_scene=$7
tmp=$(mktemp -d "$build/exp2_log.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
# The recording's policy only decides where the arm goes, so which frames the replay gets: it keeps the
# counted schedule for rows with nothing learned (unrewarded = schedule, the 22 of 300 above); preset
# best's unrewarded = always explores those rows at every visit and, after these short trainings, kept
# the ball in view on 2 of the 300 steps.
run=("$build/tools/idra-run/idra-run" --scene "$src/config/scenes/exp2.ini" --robot "$src/config/robots/nao_sim.ini"
     --net "$src/config/nets/exp2.ini" --set module:im1.train_samples=1100 --set module:im2.train_samples=500
     --set module:im3.train_samples=500 --set behavior:right_arm.train_samples=500
     --set behavior:right_arm.unrewarded=schedule --seed 0 --state "$tmp/state")
for m in train-net train-motor; do
  "${run[@]}" --session 1000 --mode $m > "$tmp/run_$m.log" 2>&1 || { cat "$tmp/run_$m.log" >&2; exit 1; }
done
"${run[@]}" --session 1500 --mode run --steps 1500 > "$tmp/run_warm.log" 2>&1 || { cat "$tmp/run_warm.log" >&2; exit 1; }
"${run[@]}" --scene "$run_scene" --session 2000 --mode run --steps "$steps" --log "$tmp/run.lcmlog" > "$tmp/run_run.log" 2>&1 ||
  { cat "$tmp/run_run.log" >&2; exit 1; }
"$log_frames" --joints "$jout" "$tmp/run.lcmlog" "$out" "$steps" 1
