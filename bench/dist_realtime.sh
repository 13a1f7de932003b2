#!/usr/bin/env bash
# Experiment 1 in real time on a placed net, synchronous against
# asynchronous links (issue 16): idra-sim --realtime publishes frames at
# RATE Hz whatever the controller does and applies commands as they come.
# Per seed, from the lockstep training of scripts/experiment.sh --fast
# (the same trained state for every run):
#   one    one idra-core process;
#   sync   three idra-core nodes (eye: im1, instinct: the phylogenetic
#          module, body: the gaze), [net] link_mode = sync;
#   async  the same nodes, link_mode = async (newest values, no waiting).
# Each run goes through the experiment's three phases in real time; R1-R4
# come from idra-report exp1 (eye's status for the placed runs), the
# frame-to-command latency and the late commands from the simulator, which
# times both ends with its own clock (no clock sync between hosts needed).
# Everything runs in its own network namespace (ttl=0). Writes OUT/table.md.
# usage: bench/dist_realtime.sh [--build B] [--seeds "0 1 2 3 4"] [--rate HZ] [--short] [--out DIR]
set -u
if [ "${IDRA_NETNS:-}" != 1 ]; then
  exec env IDRA_NETNS=1 unshare -rn bash "$0" "$@"
fi
ip link set lo up && ip route add 224.0.0.0/4 dev lo || { echo "no multicast route in the namespace"; exit 1; }
src=$(cd "$(dirname "$0")/.." && pwd)
build=build seeds="0 1 2 3 4" rate=30 short=() out=
while [ $# -gt 0 ]; do
  case $1 in
    --build) build=$2; shift 2 ;;
    --seeds) seeds=$2; shift 2 ;;
    --rate) rate=$2; shift 2 ;;
    --short) short=(--short); shift ;;
    --out) out=$2; shift 2 ;;
    *) echo "usage: $0 [--build B] [--seeds \"0 1 ...\"] [--rate HZ] [--short] [--out DIR]" >&2; exit 2 ;;
  esac
done
cd "$src"
build=$(cd "$build" && pwd)
[ -n "$out" ] || out=$build/dist_realtime
mkdir -p "$out"
out=$(cd "$out" && pwd)
core=$build/tools/idra-core/idra-core sim=$build/sim/idra-sim report=$build/tools/idra-report/idra-report
url='udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304'
robot=config/robots/nao_sim.ini net=config/nets/exp1_spectrum.ini
place=(--set module:im1.node=eye --set phylogenetic.node=instinct --set behavior:gaze.node=body)
trap 'kill $(jobs -p) 2>/dev/null' EXIT

# 1. lockstep training of every seed (and the lockstep metrics, for reference); kept from an earlier
# run into the same OUT with the same seeds
have=1
for s in $seeds; do [ -d "$out/lockstep/seed$s/trained" ] || have=0; done
grep -q "^median over $(echo $seeds | wc -w) seed" "$out/lockstep/metrics.txt" 2>/dev/null || have=0
if [ $have = 0 ]; then
  scripts/experiment.sh exp1_spectrum --fast --no-figures --build "$build" --seed "$seeds" ${short[@]+"${short[@]}"} \
    --out "$out/lockstep" > "$out/lockstep.txt" 2>&1 || { tail -5 "$out/lockstep.txt"; exit 1; }
fi
scene=$out/lockstep/scene_run.ini
steps=$(awk -F'[ =]+' '/^from_step/ {n = $2} END {print n}' "$scene")
steps=$((steps * 3 / 2)) # three phases: the last phase starts at 2/3 of the run
sets=()
[ ${#short[@]} -gt 0 ] && sets=(--set module:im1.train_samples=$("$report" experiment config/experiments/exp1_spectrum.ini --get short_train_samples))

# run MODE SEED: one realtime session
run() {
  local mode=$1 s=$2 d=$out/$1/seed$2
  rm -rf "$d"; mkdir -p "$d"
  local args=(--robot $robot --net $net ${sets[@]+"${sets[@]}"} --seed $s --mode run --lcm-url "$url")
  local pids=()
  if [ $mode = one ]; then
    cp -r "$out/lockstep/seed$s/trained" "$d/st"
    "$core" "${args[@]}" --state "$d/st" --log "$d/core.lcmlog" --log-channels 'IDRA_(STATUS|JOINT_COMMAND)' \
      > "$d/core.txt" 2>&1 & pids+=($!)
  else
    for n in eye instinct body; do
      cp -r "$out/lockstep/seed$s/trained" "$d/st.$n"
      local log=()
      [ $n = eye ] && log=(--log "$d/eye.lcmlog" --log-channels 'IDRA_STATUS_eye')
      [ $n = body ] && log=(--log "$d/body.lcmlog" --log-channels 'IDRA_JOINT_COMMAND')
      "$core" "${args[@]}" "${place[@]}" --set net.link_mode=$mode --node $n --state "$d/st.$n" ${log[@]+"${log[@]}"} \
        > "$d/$n.txt" 2>&1 & pids+=($!)
    done
  fi
  sleep 2 # subscribed, and the nodes' handshake over, before the first frame
  "$sim" --scene "$scene" --realtime --rate $rate --steps $steps --session $((2000 + s)) --lcm-url "$url" \
    --log "$d/sim.lcmlog" --log-channels 'IDRA_(JOINT_STATE|SIM_TRUTH)' > "$d/sim.txt" 2>&1
  sleep 0.5
  kill -TERM "${pids[@]}" 2>/dev/null
  for p in "${pids[@]}"; do wait $p; done
  local logs=("$d/sim.lcmlog" "$d/core.lcmlog")
  [ $mode = one ] || logs=("$d/sim.lcmlog" "$d/eye.lcmlog" "$d/body.lcmlog")
  "$report" merge "$d/run.lcmlog" "${logs[@]}" > /dev/null
}

declare -A lat late
for mode in one sync async; do
  pairs=()
  for s in $seeds; do
    t0=$(date +%s)
    run $mode $s
    d=$out/$mode/seed$s
    line=$(grep 'frame to command' "$d/sim.txt")
    lat[$mode]+="$(echo "$line" | sed -E 's/.*mean ([0-9.]+) ms, max ([0-9.]+) ms.*/\1 \2/') "
    on=$(echo "$line" | grep -o '[0-9]* commands on time' | awk '{print $1}')
    lt=$(echo "$line" | grep -o '[0-9]* late' | awk '{print $1}')
    late[$mode]+="$lt/$((on + lt)) "
    echo "$mode seed $s: $(( $(date +%s) - t0 )) s; $line"
    pairs+=("$s=$d/run.lcmlog")
  done
  mset=(); [ $mode = one ] || mset=("${place[@]}")
  "$report" exp1 --robot $robot --net $net ${sets[@]+"${sets[@]}"} "${mset[@]}" --scene "$scene" \
    --experiment "$out/lockstep/experiment.ini" --out "$out/$mode" "${pairs[@]}" > "$out/$mode/metrics.txt" 2>&1
  grep -E '^median' "$out/$mode/metrics.txt" | sed "s/^/$mode: /"
done
{
  echo "| run | R1 | R2 | R3 | R4 | frame to command, mean ms per seed | max ms per seed | late commands per seed |"
  echo "|---|---|---|---|---|---|---|---|"
  for mode in lockstep one sync async; do
    m=$out/$mode/metrics.txt
    r=$(grep -E '^median' "$m" | grep -oE 'R[1-4] [0-9.]+' | awk '{printf "%s | ", $2}')
    if [ $mode = lockstep ]; then echo "| lockstep (experiment.sh --fast) | ${r}- | - | - |"; continue; fi
    means=$(echo ${lat[$mode]} | awk '{for (i = 1; i <= NF; i += 2) printf "%s ", $i}')
    maxes=$(echo ${lat[$mode]} | awk '{for (i = 2; i <= NF; i += 2) printf "%s ", $i}')
    echo "| $mode | ${r}$means| $maxes| ${late[$mode]}|"
  done
} > "$out/table.md"
cat "$out/table.md"
