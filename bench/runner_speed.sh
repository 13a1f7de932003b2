#!/usr/bin/env bash
# Steps per second of one logged run session through the two paths, in the
# same run: idra-run (one process, memq://) and the three processes over
# udpm (scripts/multicast_session.sh in a private network namespace, as
# scripts/experiment.sh runs a seed). Never pass/fail on timing.
#   bench/runner_speed.sh [--build DIR] [--exp exp1|exp2] [--steps N] [--repeat R]
# Both start from one trained state (a short training by idra-run first).
# The multicast wall time includes the fixed waits of that path (0.5 s for
# lcm-logger to listen, 0.3 s before stopping it); the "loop" figure leaves
# them out.
set -eu
cd "$(dirname "$0")/.."
build=build exp=exp1 steps=1000 repeat=3
while [ $# -gt 0 ]; do
  case $1 in
    --build) build=$2; shift ;;
    --exp) exp=$2; shift ;;
    --steps) steps=$2; shift ;;
    --repeat) repeat=$2; shift ;;
    *) echo "runner_speed.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done
build=$(cd "$build" && pwd)
run=$build/tools/idra-run/idra-run
out=$(mktemp -d); trap 'rm -rf "$out"' EXIT
robot=config/robots/nao_sim.ini
if [ $exp = exp1 ]; then
  awk 'BEGIN{p=0} /^\[phase\]/{p++} p<=1{print}' config/scenes/exp1.ini > "$out/train.ini"
  L=$(( (steps + 2) / 3 ))
  awk -v L=$L '/^from_step *=/ { split($0, a, "="); n = a[2] + 0; if (n > 0) { print "from_step = " (n / 1000) * L; next } } {print}' \
    config/scenes/exp1.ini > "$out/run.ini"
  net=(--robot $robot --net config/nets/exp1.ini --seed 0 --set module:im1.train_samples=500)
  "$run" --quiet --scene "$out/train.ini" --session 1000 "${net[@]}" --state "$out/state" --mode train-net 2> "$out/train.txt"
  chan='IDRA_(JOINT_STATE|SIM_TRUTH|STATUS|JOINT_COMMAND|MOTOR_COMMAND)'
else
  cp config/scenes/exp2.ini "$out/run.ini"
  net=(--robot $robot --net config/nets/exp2.ini --seed 0 --set behavior:right_arm.train_samples=200
       --set module:im1.train_samples=600 --set module:im2.train_samples=200 --set module:im3.train_samples=400)
  for m in train-net train-motor; do
    "$run" --quiet --scene "$out/run.ini" --session 1000 "${net[@]}" --state "$out/state" --mode $m 2> "$out/train.txt"
  done
  chan='IDRA_(JOINT_STATE|SIM_TRUTH|STATUS|MOTOR_COMMAND)'
fi
args=(--scene "$out/run.ini" --session 2000 "${net[@]}" --mode run --steps $steps --log-channels "$chan" --quiet)
now() { date +%s.%N; }
echo "$exp: $steps run steps per session, $repeat repeats, $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
fast_sum=0 multi_sum=0
for r in $(seq 1 "$repeat"); do
  rm -rf "$out/s_fast" "$out/s_multi" && cp -r "$out/state" "$out/s_fast" && cp -r "$out/state" "$out/s_multi"
  t0=$(now)
  "$run" "${args[@]}" --state "$out/s_fast" --log "$out/fast.lcmlog" 2> "$out/fast.txt"
  t1=$(now)
  env IDRA_NETNS=1 unshare -rn scripts/multicast_session.sh "$build" "${args[@]}" --state "$out/s_multi" \
    --log "$out/multi.lcmlog" 2> "$out/multi.txt"
  t2=$(now)
  awk -v n=$steps -v a=$t0 -v b=$t1 -v c=$t2 -v r=$r 'BEGIN {
    f = n / (b - a); m = n / (c - b); ml = n / (c - b - 0.8)
    printf "repeat %d: idra-run %.0f steps/s (%.2f s); multicast %.0f steps/s (%.2f s), loop %.0f steps/s; ratio %.2fx (%.2fx on the loop)\n",
      r, f, b - a, m, c - b, ml, f / m, f / ml }'
  fast_sum=$(awk -v s=$fast_sum -v a=$t0 -v b=$t1 'BEGIN{print s + b - a}')
  multi_sum=$(awk -v s=$multi_sum -v b=$t1 -v c=$t2 'BEGIN{print s + c - b}')
done
awk -v n=$((steps * repeat)) -v f=$fast_sum -v m=$multi_sum -v r=$repeat 'BEGIN {
  printf "total: idra-run %.0f steps/s, multicast %.0f steps/s (loop %.0f), ratio %.2fx (%.2fx on the loop)\n",
    n / f, n / m, n / (m - 0.8 * r), m / f, (m - 0.8 * r) / f }'
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
