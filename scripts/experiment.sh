#!/usr/bin/env bash
# Runs one experiment end to end on the simulated NAO:
#   scripts/experiment.sh FILE|exp1|exp1_spectrum|exp2 [--short] [--out DIR] [--seed "S ..."] [--build DIR]
#                         [--set S.K=V ...] [--preset best|faithful|thesis] [--fast] [--no-figures]
# FILE is an experiment file (config/experiments/*.ini: robot, net, scene,
# protocol, target, seeds); a bare name is config/experiments/NAME.ini.
# For each seed (the file's, or the ones given) it starts idra-sim (lockstep)
# and idra-core over LCM in a private network namespace (unshare -rn:
# nothing can leave the machine; ttl=0 otherwise), runs the thesis
# protocol with each process recording what it received and sent (--log),
# merges the two logs (idra-report merge), then idra-report computes the
# metrics and tools/plot draws the
# figures into DIR. With --fast each session runs in one process instead,
# idra-run (the simulator and idra-core on one in-process memq:// handle,
# the log written by idra-run itself: same commands, nothing lost, several
# times faster); the three-process path stays the default because it is
# the one the robot uses. --no-figures skips the matplotlib figures (the
# per-step CSVs they are drawn from are still written; scripts/suite.sh
# draws its own).
#
# exp1 (§5.1): train-net session (ICA on views of the black board A at
# uniformly random gazes), then the three phases of the scene
# (A, B, A; 1,000 steps each, 400 with --short and 500 ICA samples).
#
# exp2 (§5.2): one scene (config/scenes/exp2.ini: head fixed, white
# background, red ball in the right hand). Sessions: train-net (the three
# IMs collect and train while the arm moves randomly), train-motor (the
# motor clusters), then the logged run of 5,000 iterations (2,000 with
# --short) and, from the same trained state and seed, the logged
# random-movement baseline (idra-core --mode random). --preset
# best|faithful|thesis chooses the behavior preset (default: the net
# file's, best). idra-report exp2 computes the metrics over the last 1,000
# iterations of each.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
. scripts/lib/common.sh # progress_start, elapsed

exp=${1:-}
shift || true
short=0 out="" seeds="" build=build extra=() preset="" fast=0 figures=1
while [ $# -gt 0 ]; do
  case $1 in
    --short) short=1 ;;
    --out) out=$2; shift ;;
    --seed) seeds=$2; shift ;;
    --build) build=$2; shift ;;
    --set) extra+=(--set "$2"); shift ;;
    --preset) preset=$2; shift ;;
    --fast) fast=1 ;;
    --no-figures) figures=0 ;;
    *) echo "experiment.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done
case $exp in
  */*|*.ini) file=$exp ;;
  "") echo "usage: scripts/experiment.sh FILE|NAME [--short] [--out DIR] [--seed \"S ...\"] [--preset P] [--fast]" >&2; exit 2 ;;
  *) file=config/experiments/$exp.ini ;;
esac
case $build in /*) bdir=$build ;; *) bdir=$root/$build ;; esac # --build: relative to the checkout, or absolute
core=$bdir/tools/idra-core/idra-core
sim=$bdir/sim/idra-sim
report=$bdir/tools/idra-report/idra-report
runner=$bdir/tools/idra-run/idra-run
for p in "$core" "$sim" "$report" $([ $fast = 1 ] && echo "$runner" || true); do
  [ -x "$p" ] || { echo "experiment.sh: $p is not built (ninja -C $build)" >&2; exit 2; }
done
# Everything about the experiment comes from its file (idra-report checks it: file:line errors, exit 2).
"$report" experiment "$file" > /dev/null || exit 2
get() { "$report" experiment "$file" --get "$1"; }
exp=$(get name) kind=$(get kind) robot=$(get robot) net=$(get net) scene=$(get scene)
seeds=${seeds:-$(get seeds)}
if [ -n "$preset" ]; then
  case $preset in best|faithful|thesis) ;; *) echo "experiment.sh: --preset best|faithful|thesis" >&2; exit 2 ;; esac
  [ $kind = new_movements ] || { echo "experiment.sh: --preset is for new-movements experiments" >&2; exit 2; }
  extra+=(--set "behavior:right_arm.preset=$preset")
fi
out=${out:-$build/experiments/$exp${preset:+-$preset}$([ $short = 1 ] && echo -short || true)}
mkdir -p "$out"
out=$(cd "$out" && pwd)
# the experiment as run (paths absolute, target resolved): idra-report suite reads it
"$report" experiment "$file" > "$out/experiment.ini"
url='udpm://239.255.76.67:7667?ttl=0'
# log_complete LOG STEPS: LOG holds STEPS statuses and ground-truth messages.
log_complete() {
  local c n
  for c in IDRA_STATUS IDRA_SIM_TRUTH; do
    n=$("$report" count "$1" $c 2>/dev/null | awk '{print $1}')
    [ "${n:-0}" -ge "$2" ] || return 1
  done
}
# run_seed SEED DIR "LOG..." [ARG...]: runs $out/run_seed.sh SEED DIR ARG...
# (in the namespace). Each process records what it received and sent and
# the logs are merged, so a LOG without its $steps steps is a defect, not
# a lost packet: the experiment stops (as a failed run does).
run_seed() {
  local s=$1 dir=$2 logs=$3 log
  shift 3
  "${ns[@]}" bash "$out/run_seed.sh" "$s" "$dir" "$@" || exit 1
  for log in $logs; do
    log_complete "$dir/$log" $steps || { echo "seed $s: $dir/$log lacks steps of the run" >&2; exit 1; }
  done
}
if unshare -rn true 2>/dev/null; then ns=(env IDRA_NETNS=1 unshare -rn); else ns=(); echo "experiment.sh: no network namespace; using ttl=0 on the host"; fi

# plot_figures SCRIPT ARGS...: draws the figures with matplotlib (Debian's
# python3-matplotlib; a PATH python such as pyenv's may lack it).
plot_figures() {
  [ $figures = 1 ] || return 0
  local py=/usr/bin/python3
  [ -x $py ] || py=python3
  if $py -c 'import matplotlib' 2>/dev/null; then
    $py "$@" || { echo "experiment.sh: $1 failed, figures incomplete"; status=1; }
  else
    echo "experiment.sh: matplotlib missing, no figures"
  fi
}

if [ $kind = new_movements ]; then
  steps=$(get run_steps) last=$(get last)
  [ $short = 1 ] && steps=$(get short_run_steps)
  sets=(${extra[@]+"${extra[@]}"})
  cp "$scene" "$out/scene.ini"
  "$core" --check --robot $robot --net $net ${sets[@]+"${sets[@]}"} > "$out/check.txt"
  # One seed inside the namespace: $1 seed, $2 seed dir.
  cat > "$out/run_seed.sh" <<EOF
set -eu
seed=\$1 dir=\$2
if [ "\${IDRA_NETNS:-}" = 1 ]; then ip link set lo up; ip route add 224.0.0.0/4 dev lo; fi
cd "$root"
. scripts/lib/common.sh
rm -rf "\$dir/state" "\$dir/trained" "\$dir/run.lcmlog" "\$dir/random.lcmlog"
core=("$core" --robot $robot --net $net ${sets[*]:-} --seed \$seed --lcm-url '$url')
# 1. net training, then 2. motor training: a simulator session each
for m in train-net train-motor; do
  "$sim" --scene "$out/scene.ini" --lockstep --session \$((1000 + seed)) --lcm-url '$url' > "\$dir/sim_\$m.log" 2>&1 &
  simpid=\$!
  "\${core[@]}" --state "\$dir/state" --mode \$m > "\$dir/core_\$m.log" 2>&1 || { kill \$simpid; cat "\$dir/core_\$m.log" >&2; exit 1; }
  kill \$simpid; wait \$simpid 2>/dev/null || true
done
cp -r "\$dir/state" "\$dir/trained"
# 3. the run (policy), then 4. the random-movement baseline from the same trained state; each logged
chan='IDRA_(JOINT_STATE|SIM_TRUTH|STATUS|MOTOR_COMMAND)'
run() { # name mode state
  "\${core[@]}" --state "\$3" --mode \$2 --steps $steps --log "\$dir/\$1.core.lcmlog" --log-channels "\$chan" \
    > "\$dir/core_\$1.log" 2>&1 &
  corepid=\$!
  snap=()
  # the policy run keeps every 10th camera frame for the figures (frames at high-signal hand positions)
  if [ \$1 = run ]; then rm -rf "\$dir/frames"; snap=(--snapshot "\$dir/frames" --snapshot-every 10); fi
  "$sim" --scene "$out/scene.ini" --lockstep --session \$((2000 + seed)) --steps $((steps + 1)) --lcm-url '$url' \\
    --log "\$dir/\$1.sim.lcmlog" --log-channels "\$chan" \${snap[@]+"\${snap[@]}"} > "\$dir/sim_\$1.log" 2>&1 &
  simpid=\$!
  wait \$corepid || { kill \$simpid 2>/dev/null; cat "\$dir/core_\$1.log" >&2; exit 1; }
  kill \$simpid 2>/dev/null; wait \$simpid 2>/dev/null || true
  # each process recorded what it received and sent: one log of the session
  "$report" merge "\$dir/\$1.lcmlog" "\$dir/\$1.core.lcmlog" "\$dir/\$1.sim.lcmlog" > /dev/null
  rm -f "\$dir/\$1.core.lcmlog" "\$dir/\$1.sim.lcmlog"
}
run run run "\$dir/state"
run random random "\$dir/trained"
EOF
  # --fast: one seed through idra-run, the sessions of run_seed.sh in the same order
  fast_seed_exp2() { # seed dir
    local s=$1 dir=$2 m
    local args=(--scene "$out/scene.ini" --robot $robot --net $net ${sets[@]+"${sets[@]}"} --seed "$s")
    rm -rf "$dir/state" "$dir/trained" "$dir/run.lcmlog" "$dir/random.lcmlog" "$dir/frames"
    for m in train-net train-motor; do
      "$runner" "${args[@]}" --session $((1000 + s)) --state "$dir/state" --mode $m > "$dir/run_$m.log" 2>&1 ||
        { cat "$dir/run_$m.log" >&2; return 1; }
    done
    cp -r "$dir/state" "$dir/trained"
    local chan='IDRA_(JOINT_STATE|SIM_TRUTH|STATUS|MOTOR_COMMAND)'
    "$runner" "${args[@]}" --session $((2000 + s)) --state "$dir/state" --mode run --steps $steps --log "$dir/run.lcmlog" \
      --log-channels "$chan" --snapshot "$dir/frames" --snapshot-every 10 > "$dir/run_run.log" 2>&1 ||
      { cat "$dir/run_run.log" >&2; return 1; }
    "$runner" "${args[@]}" --session $((2000 + s)) --state "$dir/trained" --mode random --steps $steps \
      --log "$dir/random.lcmlog" --log-channels "$chan" > "$dir/run_random.log" 2>&1 || { cat "$dir/run_random.log" >&2; return 1; }
  }
  status=0
  t0=$(date +%s)
  pairs=() kept=()
  n_seeds=$(echo $seeds | wc -w) i=0
  for s in $seeds; do
    dir=$out/seed$s
    mkdir -p "$dir"
    ts=$(date +%s) i=$((i + 1))
    progress_start "seed $s ($i of $n_seeds):" "$dir"
    if [ $fast = 1 ]; then fast_seed_exp2 "$s" "$dir" || { progress_stop; exit 1; }
    else run_seed "$s" "$dir" "run.lcmlog random.lcmlog"; fi
    progress_stop
    echo "seed $s: training, $steps run and $steps random steps in $(( $(date +%s) - ts )) s ($i of $n_seeds, $(elapsed $t0) in all)"
    pairs+=("$s=$dir/run.lcmlog,$dir/random.lcmlog")
    kept+=("$s")
  done
  commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
  "$report" exp2 --robot $robot --net $net ${sets[@]+"${sets[@]}"} --out "$out" --commit "$commit" \
    --last $last "${pairs[@]}" | tee "$out/metrics.txt" || status=1
  [ ${#kept[@]} -gt 0 ] &&
    plot_figures tools/plot/exp2.py --out "$out" --last $last $(for s in "${kept[@]}"; do echo "$out/seed${s}_steps.csv"; done)
  echo "experiment $exp: $(( $(date +%s) - t0 )) s; metrics $out/metrics.json, per-step CSV $out/seed*_steps.csv," \
    "figures $out/*.png"
  exit $status
fi

phase_len=$(get phase_steps) sets=() short_args=()
if [ $short = 1 ]; then
  phase_len=$(get short_phase_steps) short_args=(--short)
  sets+=(--set module:im1.train_samples=$(get short_train_samples))
fi
sets+=(${extra[@]+"${extra[@]}"})
n_phases=$(get phases | wc -w)
steps=$((n_phases * phase_len))
# The scenes of this run (written by idra-report from the experiment file):
# the training scene shows the training board only; the run scene has the
# experiment's phases, phase_len steps each.
"$report" experiment "$file" --scenes "$out" ${short_args[@]+"${short_args[@]}"}
"$core" --check --robot $robot --net $net "${sets[@]}" > "$out/check.txt"

# One seed inside the namespace: $1 seed, $2 seed dir.
cat > "$out/run_seed.sh" <<EOF
set -eu
seed=\$1 dir=\$2 logcam=\$3
if [ "\${IDRA_NETNS:-}" = 1 ]; then ip link set lo up; ip route add 224.0.0.0/4 dev lo; fi
cd "$root"
. scripts/lib/common.sh
rm -rf "\$dir/state" "\$dir/trained" "\$dir/run.lcmlog"
# 1. training session
"$sim" --scene "$out/scene_train.ini" --lockstep --session \$((1000 + seed)) --lcm-url '$url' > "\$dir/sim_train.log" 2>&1 &
simpid=\$!
"$core" --robot $robot --net $net ${sets[*]} --seed \$seed --state "\$dir/state" --mode train-net --lcm-url '$url' \
  > "\$dir/core_train.log" 2>&1 || { kill \$simpid; cat "\$dir/core_train.log" >&2; exit 1; }
kill \$simpid; wait \$simpid 2>/dev/null || true
cp -r "\$dir/state" "\$dir/trained" # the state the run starts from: a replay of run.lcmlog from it gives the run's commands
# 2. the three phases, logged
chan='.*'
[ "\$logcam" = 1 ] || chan='IDRA_(JOINT_STATE|SIM_TRUTH|STATUS|JOINT_COMMAND|MOTOR_COMMAND)'
"$core" --robot $robot --net $net ${sets[*]} --seed \$seed --state "\$dir/state" --mode run --steps $steps \
  --lcm-url '$url' --quiet --log "\$dir/run.core.lcmlog" --log-channels "\$chan" > "\$dir/core_run.log" 2>&1 &
corepid=\$!
"$sim" --scene "$out/scene_run.ini" --lockstep --session \$((2000 + seed)) --steps $((steps + 1)) --lcm-url '$url' \
  --log "\$dir/run.sim.lcmlog" --log-channels "\$chan" > "\$dir/sim_run.log" 2>&1 &
simpid=\$!
wait \$corepid || { kill \$simpid 2>/dev/null; cat "\$dir/core_run.log" >&2; exit 1; }
kill \$simpid 2>/dev/null; wait \$simpid 2>/dev/null || true
# 3. each process recorded what it received and sent: one log of the session
"$report" merge "\$dir/run.lcmlog" "\$dir/run.core.lcmlog" "\$dir/run.sim.lcmlog" > /dev/null
rm -f "\$dir/run.core.lcmlog" "\$dir/run.sim.lcmlog"
EOF

# --fast: one seed through idra-run (seed dir, log the camera too: 1 or 0)
fast_seed_exp1() {
  local s=$1 dir=$2 chan='.*'
  [ "$3" = 1 ] || chan='IDRA_(JOINT_STATE|SIM_TRUTH|STATUS|JOINT_COMMAND|MOTOR_COMMAND)'
  local args=(--robot $robot --net $net "${sets[@]}" --seed "$s" --state "$dir/state")
  rm -rf "$dir/state" "$dir/trained" "$dir/run.lcmlog"
  "$runner" --scene "$out/scene_train.ini" --session $((1000 + s)) "${args[@]}" --mode train-net > "$dir/run_train.log" 2>&1 ||
    { cat "$dir/run_train.log" >&2; return 1; }
  cp -r "$dir/state" "$dir/trained"
  "$runner" --scene "$out/scene_run.ini" --session $((2000 + s)) "${args[@]}" --mode run --steps $steps --quiet \
    --log "$dir/run.lcmlog" --log-channels "$chan" > "$dir/run_run.log" 2>&1 || { cat "$dir/run_run.log" >&2; return 1; }
}

pairs=()
first=1
kept=()
status=0
t0=$(date +%s)
n_seeds=$(echo $seeds | wc -w) i=0
for s in $seeds; do
  dir=$out/seed$s
  mkdir -p "$dir"
  ts=$(date +%s) i=$((i + 1))
  progress_start "seed $s ($i of $n_seeds):" "$dir"
  if [ $fast = 1 ]; then fast_seed_exp1 "$s" "$dir" "$first" || { progress_stop; exit 1; }
  else run_seed "$s" "$dir" run.lcmlog "$first"; fi
  progress_stop
  echo "seed $s: training and $((steps)) steps in $(( $(date +%s) - ts )) s ($i of $n_seeds, $(elapsed $t0) in all)"
  pairs+=("$s=$dir/run.lcmlog")
  kept+=("$s")
  first=0
done
commit=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
"$report" exp1 --robot $robot --net $net "${sets[@]}" --scene "$out/scene_run.ini" --experiment "$out/experiment.ini" \
  --out "$out" --commit "$commit" \
  "${pairs[@]}" | tee "$out/metrics.txt" || status=1
[ ${#kept[@]} -gt 0 ] &&
  plot_figures tools/plot/exp1.py --scene "$out/scene_run.ini" --out "$out" $(for s in "${kept[@]}"; do echo "$out/seed${s}_steps.csv"; done)
echo "experiment $exp: $(( $(date +%s) - t0 )) s; metrics $out/metrics.json, figures $out/*.png"
exit $status
