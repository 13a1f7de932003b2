#!/usr/bin/env bash
# A placed net live, with the simulator in lockstep (issue 16): experiment 1
# (im1 on 200 samples, seed 0) is trained once in one process (idra-run),
# then 300 run steps over the three phases (100 steps each) go through
#   one process: idra-run (memq), and
#   two nodes:   idra-sim --lockstep + idra-core --node eye (im1, phylogenetic:
#                the camera) + idra-core --node body (the gaze), each node
#                loading its own copy of the trained state, over udpm in this
#                test's own network namespace,
# and the command payloads of the two must be byte-identical (a step the
# simulator sent twice counted once): the same metrics follow. The nodes
# start on the simulator's repeats of step 0 once their handshake is over.
# The two nodes run again with node messages of up to 8 steps (link_batch):
# fed frame by frame, a node still sends each step as it ends; and with the
# camera's gray view sent from one node to the other ([net] view_node), the
# links once on the robot's URL and once on a multicast group of their own.
# usage: dist_live_test.sh BUILD SRC
set -u
if [ "${IDRA_NETNS:-}" != 1 ]; then
  exec env IDRA_NETNS=1 unshare -rn bash "$0" "$@"
fi
ip link set lo up && ip route add 224.0.0.0/4 dev lo || { echo "no multicast route in the namespace"; exit 1; }
build=$(cd "$1" && pwd) src=$(cd "$2" && pwd)
core=$build/tools/idra-core/idra-core sim=$build/sim/idra-sim run=$build/tools/idra-run/idra-run
report=$build/tools/idra-report/idra-report
. "$src/test/core/dist_lib.sh"
tmp=$(mktemp -d); trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$tmp"' EXIT
cd "$src"
robot=config/robots/nao_sim.ini steps=300 fail=0
url='udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304'
awk 'BEGIN{p=0} /^\[phase\]/{p++} p<=1{print}' config/scenes/exp1.ini > "$tmp/train.ini"
awk -v L=100 '/^from_step *=/ { split($0, a, "="); n = a[2] + 0; if (n > 0) { print "from_step = " (n / 1000) * L; next } } {print}' \
  config/scenes/exp1.ini > "$tmp/run.ini"
net=(--robot $robot --net config/nets/exp1.ini --set module:im1.train_samples=200 --seed 0)
"$run" --quiet --scene "$tmp/train.ini" --session 1000 "${net[@]}" --state "$tmp/trained" --mode train-net \
  > "$tmp/train.txt" 2>&1 || { echo "FAIL: training"; cat "$tmp/train.txt"; exit 1; }
cp -r "$tmp/trained" "$tmp/st.one"
"$run" --quiet --scene "$tmp/run.ini" --session 2000 "${net[@]}" --state "$tmp/st.one" --mode run --steps $steps \
  --log "$tmp/one.lcmlog" --log-channels 'IDRA_JOINT_COMMAND' > "$tmp/one.txt" 2>&1 ||
  { echo "FAIL: the single process"; cat "$tmp/one.txt"; exit 1; }

place=(--set module:im1.node=eye --set phylogenetic.node=eye --set behavior:gaze.node=body)
# live WIRE...: the run steps on two nodes with the link settings WIRE (--set arguments)
live() {
  local wire=("$@") tag=${TAG:-two${1:+.batch}}
  rm -rf "$tmp/st.eye" "$tmp/st.body"
  cp -r "$tmp/trained" "$tmp/st.eye"
  cp -r "$tmp/trained" "$tmp/st.body"
  "$sim" --scene "$tmp/run.ini" --lockstep --session 2000 --steps $((steps + 1)) --lcm-url "$url" > "$tmp/sim.txt" 2>&1 & simpid=$!
  "$core" "${net[@]}" "${place[@]}" "${wire[@]}" --node eye --state "$tmp/st.eye" --mode run --steps $steps --lcm-url "$url" \
    > "$tmp/eye.txt" 2>&1 & eye=$!
  "$core" "${net[@]}" "${place[@]}" "${wire[@]}" --node body --state "$tmp/st.body" --mode run --steps $steps --lcm-url "$url" \
    --log "$tmp/$tag.lcmlog" --log-channels 'IDRA_JOINT_COMMAND' > "$tmp/body.txt" 2>&1 & body=$!
  [ -z "${PROBE:-}" ] || "$PROBE"
  local rc=0
  wait $body || rc=1
  wait $eye || rc=1
  kill -TERM $simpid 2>/dev/null; wait $simpid # it waits for a command of the step after the last
  [ $rc -eq 0 ] || { echo "FAIL: $tag: a process failed"; tail -3 "$tmp/sim.txt" "$tmp/eye.txt" "$tmp/body.txt"; exit 1; }
  commands "$tmp/$tag.cmds" "$tmp/$tag.lcmlog"
  local n; n=$(wc -l < "$tmp/one.cmds")
  if [ "$n" -ge $steps ] && same_commands "$tmp/one.cmds" "$tmp/$tag.cmds"; then
    echo "ok: experiment 1 live on two nodes with the simulator${1:+ ($*)}: $n command payloads equal the single process's"
  else
    echo "FAIL: live commands differ from the single process's on two nodes${1:+ ($*)}"
    tail -2 "$tmp/eye.txt" "$tmp/body.txt" "$tmp/sim.txt"
    fail=1
  fi
  links_clean "$tmp/eye.txt" "$tmp/body.txt" && echo "ok: no link message dropped (a stale one is only a copy sent again)" ||
    { echo "FAIL: link messages dropped"; fail=1; }
}
commands "$tmp/one.cmds" "$tmp/one.lcmlog"
live
# With batches of up to 8 steps, a node that waits for every frame of a lockstep robot sends each step as
# it ends: eye sends a message a step (the robot's next frame waits for the command, which waits for it).
live --set net.link_messages=node --set net.link_batch=8
sent=$(grep -o "node eye: [0-9]* link messages sent" "$tmp/eye.txt" | grep -o '[0-9]*' | head -1)
if [ "${sent:-0}" -ge $steps ]; then
  echo "ok: live with link_batch = 8: eye sent $sent messages for $steps steps (each step as it ended)"
else
  echo "FAIL: live with link_batch = 8: eye sent ${sent:-no} messages for $steps steps"; fail=1
fi

# The camera on one node ([net] view_node = eye): eye runs the phylogenetic module on the frames and sends
# body the gray view; body, with im1 and the gaze, subscribes to no camera (its first line says it reads
# no sensors) and still answers every frame with the single process's command.
all_place=("${place[@]}")
place=(--set module:im1.node=body --set phylogenetic.node=eye --set behavior:gaze.node=body)
TAG=views live --set net.view_node=eye
place=("${all_place[@]}")
if grep -q "node body of .*no sensors (steps on its links)" "$tmp/body.txt"; then
  echo "ok: live with view_node = eye: body read no frames"
else
  echo "FAIL: live with view_node = eye: body should read no frames:"; head -2 "$tmp/body.txt"; fail=1
fi
# ... and with the links on a multicast group of their own (--link-url): eye takes the frames on the
# robot's group and sends body the view on the links' group; body, which reads no sensor, joins only the
# links' group (its process has no socket on the robot's port: no frame reaches it) and publishes the
# gaze commands on the robot's URL; the commands are still the single process's.
lurl='udpm://239.255.76.68:7668?ttl=0&recv_buf_size=4194304'
# udp_sockets PID PORT: the sockets of process PID bound to UDP port PORT
udp_sockets() {
  local hex n=0 ino; hex=$(printf '%04X' "$2")
  for ino in $(ls -l "/proc/$1/fd" 2>/dev/null | grep -o 'socket:\[[0-9]*\]' | grep -o '[0-9]*'); do
    awk -v p=":$hex" -v i="$ino" '$2 ~ p"$" && $10 == i {f = 1} END {exit !f}' /proc/net/udp && n=$((n + 1))
  done
  echo $n
}
probe_groups() { # once body has joined the links' group
  for _ in $(seq 1 200); do [ "$(udp_sockets $body 7668)" -ge 1 ] && break; sleep 0.01; done
  groups="eye: $(udp_sockets $eye 7667) on the robot's port, $(udp_sockets $eye 7668) on the links'; body: $(udp_sockets $body 7667), $(udp_sockets $body 7668)"
}
place=(--set module:im1.node=body --set phylogenetic.node=eye --set behavior:gaze.node=body)
groups=''
PROBE=probe_groups TAG=groups live --set net.view_node=eye --link-url "$lurl"
place=("${all_place[@]}")
if [ "$groups" = "eye: 1 on the robot's port, 1 on the links'; body: 0, 1" ]; then
  echo "ok: links on their own group: $groups"
else
  echo "FAIL: links on their own group: want eye on both ports and body on the links' only, got '$groups'"; fail=1
fi
# Training across nodes, live: with the simulator in lockstep on the training scene, eye collects im1's
# 200 samples and trains it while body draws the training gazes; the training session's commands are
# idra-run's byte for byte, and both nodes stop once the net is trained.
"$run" --quiet --scene "$tmp/train.ini" --session 1000 "${net[@]}" --state "$tmp/tr.one" --mode train-net \
  --log "$tmp/tr.one.lcmlog" --log-channels 'IDRA_JOINT_COMMAND' > "$tmp/tr.one.txt" 2>&1
"$sim" --scene "$tmp/train.ini" --lockstep --session 1000 --lcm-url "$url" > "$tmp/tr.sim.txt" 2>&1 & simpid=$!
timeout 120 "$core" "${net[@]}" "${place[@]}" --node eye --state "$tmp/tr.eye" --mode train-net --lcm-url "$url" \
  > "$tmp/tr.eye.txt" 2>&1 & eye=$!
timeout 120 "$core" "${net[@]}" "${place[@]}" --node body --state "$tmp/tr.body" --mode train-net --lcm-url "$url" \
  --log "$tmp/tr.two.lcmlog" --log-channels 'IDRA_JOINT_COMMAND' > "$tmp/tr.body.txt" 2>&1
rc=$?
wait $eye || rc=1
kill -TERM $simpid 2>/dev/null; wait $simpid
commands "$tmp/tr.one.cmds" "$tmp/tr.one.lcmlog"
commands "$tmp/tr.two.cmds" "$tmp/tr.two.lcmlog"
n=$(wc -l < "$tmp/tr.one.cmds")
if [ $rc -eq 0 ] && [ "$n" -ge 200 ] && same_commands "$tmp/tr.one.cmds" "$tmp/tr.two.cmds"; then
  echo "ok: training across two nodes, live: $n training commands equal idra-run's"
else
  echo "FAIL: live training on two nodes (exit $rc)"; tail -n 3 "$tmp"/tr.*.txt; fail=1
fi

# A node that stops and restarts: body runs 150 steps and exits (saving its part of the state), then a
# new body loads that state. The simulator, which got no command for step 150, sends it again; eye
# answers the repeat with that step's link messages again (it does not learn it twice), and the new body
# steps it: the session goes on, and its commands are still the single process's byte for byte.
cp -r "$tmp/trained" "$tmp/rs.eye"
cp -r "$tmp/trained" "$tmp/rs.body"
"$sim" --scene "$tmp/run.ini" --lockstep --session 2000 --steps $((steps + 1)) --lcm-url "$url" > "$tmp/rs.sim.txt" 2>&1 & simpid=$!
"$core" "${net[@]}" "${place[@]}" --node eye --state "$tmp/rs.eye" --mode run --steps $steps --lcm-url "$url" \
  > "$tmp/rs.eye.txt" 2>&1 & eye=$!
timeout 60 "$core" "${net[@]}" "${place[@]}" --node body --state "$tmp/rs.body" --mode run --steps 150 --lcm-url "$url" \
  --log "$tmp/rs.body1.lcmlog" --log-channels 'IDRA_JOINT_COMMAND' > "$tmp/rs.body1.txt" 2>&1
rc=$?
sleep 1 # the simulator waits, then sends step 150 again; eye answers each repeat
timeout 60 "$core" "${net[@]}" "${place[@]}" --node body --state "$tmp/rs.body" --mode run --steps $((steps - 150)) \
  --lcm-url "$url" --log "$tmp/rs.body2.lcmlog" --log-channels 'IDRA_JOINT_COMMAND' > "$tmp/rs.body2.txt" 2>&1 || rc=1
wait $eye || rc=1
kill -TERM $simpid 2>/dev/null; wait $simpid
commands "$tmp/rs.cmds" "$tmp/rs.body1.lcmlog" "$tmp/rs.body2.lcmlog"
resent=$(grep -o '([0-9]* sent again)' "$tmp/rs.eye.txt" | grep -o '[0-9]*')
if [ $rc -eq 0 ] && same_commands "$tmp/one.cmds" "$tmp/rs.cmds" && [ "${resent:-0}" -gt 0 ]; then
  echo "ok: body stopped at step 150 and restarted from its saved part: $(wc -l < "$tmp/rs.cmds") commands equal the single process's (eye sent step 150's links again $resent time(s))"
else
  echo "FAIL: the restarted node (exit $rc; eye resent ${resent:-0})"; tail -n 3 "$tmp"/rs.*.txt; fail=1
fi

# The same restart under a realtime robot (idra-sim --realtime --rate 30, 300 frames), with one message per
# node and step (link_messages = node): body answers 100 frames and exits, saving its part; for the
# second it is down the robot goes on without it; a new body loads that part, shakes hands with eye
# (which says READY every quarter of link_timeout_ms) and steps the frames eye sends from then on,
# without asking for the ones it missed. The robot takes its commands again: frames answered by the
# first body, none for the gap, then the second body's, and no step waits past link_timeout_ms.
rt=(--set net.link_messages=node --lcm-url "$url")
cp -r "$tmp/trained" "$tmp/rt.eye"
cp -r "$tmp/trained" "$tmp/rt.body"
"$sim" --scene "$tmp/run.ini" --realtime --rate 30 --session 3000 --steps $steps --lcm-url "$url" \
  > "$tmp/rt.sim.txt" 2>&1 & simpid=$!
"$core" "${net[@]}" "${place[@]}" "${rt[@]}" --node eye --state "$tmp/rt.eye" --mode run > "$tmp/rt.eye.txt" 2>&1 & eye=$!
timeout 60 "$core" "${net[@]}" "${place[@]}" "${rt[@]}" --node body --state "$tmp/rt.body" --mode run --steps 100 \
  --log "$tmp/rt.body1.lcmlog" --log-channels 'IDRA_JOINT_COMMAND' > "$tmp/rt.body1.txt" 2>&1
rc=$?
sleep 1
"$core" "${net[@]}" "${place[@]}" "${rt[@]}" --node body --state "$tmp/rt.body" --mode run \
  --log "$tmp/rt.body2.lcmlog" --log-channels 'IDRA_JOINT_COMMAND' > "$tmp/rt.body2.txt" 2>&1 & body=$!
wait $simpid || rc=1
sleep 0.5
kill -TERM $body $eye 2>/dev/null
wait $body || rc=1
wait $eye || rc=1
seqs() { "$report" commands "$1" | wc -l; }
first=$(seqs "$tmp/rt.body1.lcmlog") second=$(seqs "$tmp/rt.body2.lcmlog")
accepted=$(grep -o '[0-9]* commands accepted' "$tmp/rt.sim.txt" | awk '{print $1}')
# (the command of the robot's last frame may come after it stopped listening: one fewer accepted)
if [ $rc -eq 0 ] && [ "$first" -eq 100 ] && [ "$second" -ge 100 ] && [ "${accepted:-0}" -le $((first + second)) ] &&
   [ "${accepted:-0}" -ge $((first + second - 1)) ] &&
   [ "$((first + second))" -le $((steps - 20)) ] && ! grep -q "has waited" "$tmp/rt.eye.txt" "$tmp/rt.body2.txt"; then
  echo "ok: realtime: body answered $first frames, was down, then a restarted body answered $second; the robot accepted $accepted commands of $steps frames"
else
  echo "FAIL: the restart under a realtime robot (exit $rc; commands $first + $second, the robot accepted ${accepted:-none})"
  tail -n 3 "$tmp"/rt.*.txt; fail=1
fi
exit $fail
