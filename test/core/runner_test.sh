#!/usr/bin/env bash
# idra-run (one process, memq://) against the three processes over udpm
# (scripts/multicast_session.sh, in a private network namespace): one short
# seed of experiment 1 (train-net, then 300 run steps over the three
# phases) and one of experiment 2 (train-net, train-motor, 300 run steps),
# small trainings (200-600 samples). Asserts that the two paths' trained states and the
# command payloads of their logs are byte-identical. args: BUILD SRC [exp1|exp2] (default both)
set -eu
build=$(cd "$1" && pwd) src=$(cd "$2" && pwd) which=${3:-both}
out=$(mktemp -d); trap 'rm -rf "$out"' EXIT
cd "$src"
run=$build/tools/idra-run/idra-run report=$build/tools/idra-report/idra-report
robot=config/robots/nao_sim.ini steps=300 fail=0
# session NAME PATH ARGS...: one session through PATH (fast or multicast), output in $out/NAME.txt
session() {
  local name=$1 path=$2
  shift 2
  if [ $path = fast ]; then
    "$run" --quiet "$@" > "$out/$name.txt" 2>&1
  else
    env IDRA_NETNS=1 unshare -rn scripts/multicast_session.sh "$build" --quiet "$@" > "$out/$name.txt" 2>&1
  fi || { echo "FAIL: $name"; cat "$out/$name.txt"; exit 1; }
}
# same_commands EXP: the commands of the two run logs, a step the multicast
# path answered twice (idra-sim repeated it) counted once
same_commands() {
  local f
  for f in fast multicast; do "$report" commands "$out/$1_$f/run.lcmlog" | uniq > "$out/$1_$f.cmds"; done
  local n
  n=$(wc -l < "$out/$1_fast.cmds")
  if [ "$n" -ge $steps ] && cmp -s "$out/$1_fast.cmds" "$out/$1_multicast.cmds"; then
    echo "ok: $1: $n command payloads byte-identical"
  else
    echo "FAIL: $1: commands differ ($n fast, $(wc -l < "$out/$1_multicast.cmds") multicast)"
    diff "$out/$1_fast.cmds" "$out/$1_multicast.cmds" | cut -c1-120 | head -5
    fail=1
  fi
}
same_state() { # EXP STAGE: the states saved by the trainings
  cmp -s "$out/$1_fast/$2/state.bin" "$out/$1_multicast/$2/state.bin" && echo "ok: $1: states after $2 identical" ||
    { echo "FAIL: $1: states after $2 differ"; fail=1; }
}

if [ $which != exp2 ]; then
# Experiment 1: the training scene shows board A only; the run scene has the
# three phases, 100 steps each (as scripts/experiment.sh rescales them).
awk 'BEGIN{p=0} /^\[phase\]/{p++} p<=1{print}' config/scenes/exp1.ini > "$out/exp1_train.ini"
awk -v L=100 '/^from_step *=/ { split($0, a, "="); n = a[2] + 0; if (n > 0) { print "from_step = " (n / 1000) * L; next } } {print}' \
  config/scenes/exp1.ini > "$out/exp1_run.ini"
net=(--robot $robot --net config/nets/exp1.ini --set module:im1.train_samples=200 --seed 0)
for p in fast multicast; do
  d=$out/exp1_$p
  mkdir -p "$d"
  session exp1_${p}_train $p --scene "$out/exp1_train.ini" --session 1000 "${net[@]}" --state "$d/state" --mode train-net
  cp -r "$d/state" "$d/trained"
  session exp1_${p}_run $p --scene "$out/exp1_run.ini" --session 2000 "${net[@]}" --state "$d/state" --mode run \
    --steps $steps --log "$d/run.lcmlog" --log-channels 'IDRA_(JOINT_STATE|SIM_TRUTH|STATUS|JOINT_COMMAND|MOTOR_COMMAND)'
done
same_state exp1 trained
same_commands exp1
fi
[ $which != exp1 ] || exit $fail

# Experiment 2: net training, motor training, the run.
net=(--robot $robot --net config/nets/exp2.ini --seed 0 --set behavior:right_arm.train_samples=200)
# the fewest samples that train here: im1 sees 1,024 pixels, im3 the 20 category values
net+=(--set module:im1.train_samples=600 --set module:im2.train_samples=200 --set module:im3.train_samples=400)
for p in fast multicast; do
  d=$out/exp2_$p
  mkdir -p "$d"
  for m in train-net train-motor; do
    session exp2_${p}_$m $p --scene config/scenes/exp2.ini --session 1000 "${net[@]}" --state "$d/state" --mode $m
    cp -r "$d/state" "$d/$m"
  done
  session exp2_${p}_run $p --scene config/scenes/exp2.ini --session 2000 "${net[@]}" --state "$d/state" --mode run \
    --steps $steps --log "$d/run.lcmlog" --log-channels 'IDRA_(JOINT_STATE|SIM_TRUTH|STATUS|MOTOR_COMMAND)'
done
same_state exp2 train-net
same_state exp2 train-motor
same_commands exp2
exit $fail
