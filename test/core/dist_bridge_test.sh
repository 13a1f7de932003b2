#!/usr/bin/env bash
# A placed net on three "hosts" (issue 16): three network namespaces joined
# by a private bridge, one idra-core node in each, the simulator on the
# bridge itself, LCM with ttl=1 so the link and sensor messages really cross
# a network (veth pairs and a bridge) instead of the loopback. Experiment 1
# of the default feed, short (exp1_spectrum --short: im1 trained once on 500
# samples, seed 0, then 1,200 run steps over the three phases) in
# synchronous mode: the commands must be the single process's byte for
# byte, and R1-R4 the same.
#
# Nothing leaves this machine: the test runs in its own user and network
# namespace (unshare -rn), whose only links are lo, the bridge and the veth
# pairs to the three children (unshare -n, moved in with ip link set ...
# netns PID; no ip netns, which needs a private /run). Before any packet is
# sent the test checks every namespace's routes: the bridge's subnet and
# its multicast route, nothing else (no default route, no other link).
# usage: dist_bridge_test.sh BUILD SRC
set -u
if [ "${IDRA_NETNS:-}" != 1 ]; then
  exec env IDRA_NETNS=1 unshare -rn bash "$0" "$@"
fi
build=$(cd "$1" && pwd) src=$(cd "$2" && pwd)
core=$build/tools/idra-core/idra-core sim=$build/sim/idra-sim run=$build/tools/idra-run/idra-run
report=$build/tools/idra-report/idra-report
. "$src/test/core/dist_lib.sh"
tmp=$(mktemp -d)
hosts=()
cleanup() { kill $(jobs -p) "${hosts[@]}" 2>/dev/null; rm -rf "$tmp"; }
trap cleanup EXIT
cd "$src"
fail=0
subnet=10.77.0 nodes=(eye instinct body)

# The bridge and one child namespace per node, each holding one end of a veth pair.
ip link set lo up
ip link add idra-br type bridge && ip link set idra-br type bridge mcast_snooping 0 &&
  ip addr add $subnet.1/24 dev idra-br && ip link set idra-br up && ip route add 224.0.0.0/4 dev idra-br ||
  { echo "FAIL: no bridge in the test's namespace"; exit 1; }
for i in 0 1 2; do
  unshare -n sleep 1000 & hosts+=($!)
  for _ in $(seq 1 50); do [ "$(readlink /proc/${hosts[i]}/ns/net)" != "$(readlink /proc/self/ns/net)" ] && break; sleep 0.02; done
  ip link add idra-h$i type veth peer name idra-n$i && ip link set idra-n$i netns ${hosts[i]} &&
    ip link set idra-h$i master idra-br && ip link set idra-h$i up &&
    nsenter -t ${hosts[i]} -n sh -c "ip link set lo up && ip link set idra-n$i up &&
      ip addr add $subnet.$((i + 2))/24 dev idra-n$i && ip route add 224.0.0.0/4 dev idra-n$i" ||
    { echo "FAIL: no veth pair for ${nodes[i]}"; exit 1; }
done
# in_host I CMD...: runs CMD in node I's namespace
in_host() { local i=$1; shift; nsenter -t ${hosts[i]} -n "$@"; }

# No route beyond the bridge's subnet, anywhere: exactly the subnet and the multicast route.
routes_ok() { # NAME ROUTES
  local bad; bad=$(echo "$2" | awk -v s="$subnet.0/24" '$1 != s && $1 != "224.0.0.0/4"')
  if [ -n "$bad" ] || [ "$(echo "$2" | wc -l)" -ne 2 ] || ip -4 route show table all 2>/dev/null | grep -q '^default'; then
    echo "FAIL: $1 has a route beyond $subnet.0/24: $(echo "$2" | tr '\n' ';')"; return 1
  fi
}
routes_ok bridge "$(ip -4 route show)" || exit 1
links=$(ip -o link show | awk -F': ' '{print $2}' | sed 's/@.*//' | sort | tr '\n' ' ')
[ "$links" = "idra-br idra-h0 idra-h1 idra-h2 lo " ] || { echo "FAIL: unexpected links in the test's namespace: $links"; exit 1; }
for i in 0 1 2; do
  routes_ok "${nodes[i]}" "$(in_host $i ip -4 route show)" || exit 1
  [ -z "$(in_host $i ip -4 route show table all | grep '^default')" ] || { echo "FAIL: ${nodes[i]} has a default route"; exit 1; }
done
echo "ok: three namespaces on one bridge ($subnet.0/24), no route beyond it"

# ttl=1 crosses the bridge and stops there: the only exception to ttl=0, in this namespace only.
url='udpm://239.255.76.67:7667?ttl=1&recv_buf_size=4194304'
# the short experiment 1 of the default feed (exp1_spectrum --short: 500 ICA samples, phases of 400 steps)
robot=config/robots/nao_sim.ini xp=config/experiments/exp1_spectrum.ini
"$report" experiment $xp --scenes "$tmp" --short > /dev/null || { echo "FAIL: the experiment's scenes"; exit 1; }
cp "$tmp/scene_train.ini" "$tmp/train.ini" && cp "$tmp/scene_run.ini" "$tmp/run.ini"
steps=$((3 * $("$report" experiment $xp --get short_phase_steps)))
net=(--robot $robot --net config/nets/exp1_spectrum.ini
     --set module:im1.train_samples=$("$report" experiment $xp --get short_train_samples) --seed 0)
"$run" --quiet --scene "$tmp/train.ini" --session 1000 "${net[@]}" --state "$tmp/trained" --mode train-net \
  > "$tmp/train.txt" 2>&1 || { echo "FAIL: training"; cat "$tmp/train.txt"; exit 1; }
cp -r "$tmp/trained" "$tmp/st.one"
chan='IDRA_(JOINT_COMMAND|JOINT_STATE|SIM_TRUTH|STATUS)'
"$run" --quiet --scene "$tmp/run.ini" --session 2000 "${net[@]}" --state "$tmp/st.one" --mode run --steps $steps \
  --log "$tmp/one.lcmlog" --log-channels "$chan" > "$tmp/one.txt" 2>&1 ||
  { echo "FAIL: the single process"; cat "$tmp/one.txt"; exit 1; }

place=(--set module:im1.node=eye --set phylogenetic.node=instinct --set behavior:gaze.node=body)
timeout 150 "$sim" --scene "$tmp/run.ini" --lockstep --session 2000 --steps $((steps + 1)) --lcm-url "$url" --allow-network \
  --log "$tmp/three.sim.lcmlog" --log-channels "$chan" > "$tmp/sim.txt" 2>&1 & simpid=$!
pids=()
for i in 0 1 2; do
  n=${nodes[i]}
  cp -r "$tmp/trained" "$tmp/st.$n"
  # what the metrics read: the body's commands, eye's status (it runs im1, whose signals they score)
  log=()
  [ $n = body ] && log=(--log "$tmp/three.body.lcmlog" --log-channels 'IDRA_JOINT_COMMAND')
  [ $n = eye ] && log=(--log "$tmp/three.eye.lcmlog" --log-channels 'IDRA_STATUS_eye')
  in_host $i timeout 120 "$core" "${net[@]}" "${place[@]}" --node $n --state "$tmp/st.$n" --mode run --steps $steps \
    --lcm-url "$url" --allow-network ${log[@]+"${log[@]}"} > "$tmp/$n.txt" 2>&1 & pids+=($!)
done
rc=0
for p in "${pids[@]}"; do wait $p || rc=1; done
kill -TERM $simpid 2>/dev/null; wait $simpid # it waits for a command of the step after the last
[ $rc -eq 0 ] || { echo "FAIL: a node failed"; tail -n 3 "$tmp/sim.txt" "$tmp"/{eye,instinct,body}.txt; exit 1; }

commands "$tmp/one.cmds" "$tmp/one.lcmlog"
commands "$tmp/three.cmds" "$tmp/three.body.lcmlog"
n=$(wc -l < "$tmp/one.cmds")
if [ "$n" -ge $steps ] && same_commands "$tmp/one.cmds" "$tmp/three.cmds"; then
  echo "ok: experiment 1 on three hosts over the bridge: $n command payloads equal the single process's"
else
  echo "FAIL: commands differ from the single process's on three hosts"
  tail -n 2 "$tmp"/{eye,instinct,body,sim}.txt
  fail=1
fi
links_clean "$tmp"/{eye,instinct,body}.txt && echo "ok: no link message dropped (a stale one is only a copy sent again)" ||
  { echo "FAIL: link messages dropped"; fail=1; }

# The same metrics (R1-R4 of idra-report exp1; for the placed net it reads eye's STATUS_eye).
"$report" merge "$tmp/three.lcmlog" "$tmp/three.body.lcmlog" "$tmp/three.eye.lcmlog" "$tmp/three.sim.lcmlog" > /dev/null
rnet=("${net[@]:0:6}") # the net without --seed (the report's SEED=LOG)
metrics() { # NAME LOG SETS...
  local name=$1 log=$2; shift 2
  mkdir -p "$tmp/m.$name"
  "$report" exp1 "${rnet[@]}" "$@" --scene "$tmp/run.ini" --experiment $xp --out "$tmp/m.$name" 0="$log" > "$tmp/m.$name.txt" 2>&1
  grep '^seed 0' "$tmp/m.$name.txt"
}
one=$(metrics one "$tmp/one.lcmlog") three=$(metrics three "$tmp/three.lcmlog" "${place[@]}")
if [ -n "$one" ] && [ "$one" = "$three" ]; then
  echo "ok: the same metrics: $one"
else
  printf 'FAIL: metrics differ:\n  one process: %s\n  three hosts: %s\n' "$one" "$three"; tail -3 "$tmp"/m.*.txt; fail=1
fi

# idra-view --node eye draws the session from eye's status (its modules, its waits and peers); without
# --node it finds no single-process status in the placed net's log.
view=$build/tools/idra-view/idra-view
if [ -x "$view" ]; then
  at=$((steps / 2))
  "$view" --log "$tmp/three.lcmlog" "${rnet[@]}" "${place[@]}" --node eye --headless --out "$tmp" --at $at \
    > "$tmp/view.txt" 2>&1
  "$view" --log "$tmp/three.lcmlog" "${rnet[@]}" "${place[@]}" --headless --out "$tmp" --at $at > "$tmp/view0.txt" 2>&1
  if grep -q "^idra-view: $steps steps drawn, 1 frames written" "$tmp/view.txt" &&
     grep -q "^idra-view: 0 steps drawn" "$tmp/view0.txt"; then
    echo "ok: idra-view --node eye: $(cat "$tmp/view.txt")"
  else
    echo "FAIL: idra-view --node eye:"; cat "$tmp/view.txt" "$tmp/view0.txt"; fail=1
  fi
fi
exit $fail
