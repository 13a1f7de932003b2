#!/usr/bin/env bash
# A net placed on nodes gives the commands of one process, byte for byte
# (issue 16): one recorded sensor log of each experiment is replayed from
# scratch by one idra-core (the reference), then by separate idra-core
# --node processes, one per node, exchanging their link messages over udpm
# inside this test's own network namespace (ttl=0, loopback only):
#   experiment 1 (scripts/experiment.sh exp1 --short, seed 0; im1 trains on
#   the log's first 500 frames): 1 node (every part), 2 nodes (im1 with the
#   phylogenetic module | the gaze), 3 nodes (im1 | phylogenetic | gaze);
#   experiment 2 (idra-run, seed 0: im1 on 1,100 samples, im2, im3 and the
#   motor on 300, then running), with two feedback links added (im3's
#   vector into im1, im3's relevant signal into im2): 1 node, 2 nodes
#   (im1 + phylogenetic | im2, im3, behavior), 3 nodes (im1 | im2, im3 +
#   phylogenetic | behavior), through layer-by-layer and motor training and
#   running; then the 2 and 3 nodes again with link_messages = node, with
#   batches of 8 steps, with the camera's views sent from one node ([net]
#   view_node, both experiments), and with behaviors on different nodes (a second
#   arm behavior and the gaze added: each dynamic behavior draws from its
#   own generator, so the first arm's movements are the one process's).
# Each node's commands (idra-report commands of its --out log) must equal
# the reference's; each node's link counters must show nothing dropped.
# Then a node that stops mid-log must be reported silent by the other.
# usage: dist_test.sh BUILD SRC
set -u
if [ "${IDRA_NETNS:-}" != 1 ]; then
  exec env IDRA_NETNS=1 unshare -rn bash "$0" "$@"
fi
ip link set lo up && ip route add 224.0.0.0/4 dev lo || { echo "no multicast route in the namespace"; exit 1; }
build=$(cd "$1" && pwd) src=$(cd "$2" && pwd)
core=$build/tools/idra-core/idra-core report=$build/tools/idra-report/idra-report run=$build/tools/idra-run/idra-run
. "$src/test/core/dist_lib.sh"
tmp=$(mktemp -d); trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$tmp"' EXIT
cd "$src"
fail=0
url='udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304'
robot=config/robots/nao_sim.ini

# replay NAME LOG NET SETS... -- PLACEMENT: the reference, then the nodes of each placement
# (a placement: "node=part,part node=part" with parts module:NAME, phylogenetic, behavior:NAME);
# NODE_SETS: settings of the nodes only (keys of a placed net).
replay() {
  local name=$1 log=$2 net=$3; shift 3
  local sets=()
  while [ "$1" != -- ]; do sets+=(--set "$1"); shift; done
  shift
  local nsets=() x
  for x in ${NODE_SETS:-}; do nsets+=(--set "$x"); done
  local robot=${ROBOT:-$robot}
  "$core" --robot "$robot" --net "$net" "${sets[@]}" --replay "$log" --out "$tmp/$name.ref.lcmlog" --quiet \
    > "$tmp/$name.ref.txt" 2>&1 || { echo "FAIL: $name: the reference replay:"; tail -5 "$tmp/$name.ref.txt"; fail=1; return; }
  "$report" commands "$tmp/$name.ref.lcmlog" > "$tmp/$name.ref.cmds"
  local want; want=$(wc -l < "$tmp/$name.ref.cmds")
  [ "$want" -gt 100 ] || { echo "FAIL: $name: the reference gave only $want commands"; fail=1; return; }
  for placement in "$@"; do
    local place=() nodes=() pids=() tag
    for group in $placement; do
      local node=${group%%=*}
      nodes+=("$node")
      IFS=, read -ra parts <<< "${group#*=}"
      for p in "${parts[@]}"; do
        case $p in
          phylogenetic) place+=(--set "phylogenetic.node=$node") ;;
          *) place+=(--set "$p.node=$node") ;;
        esac
      done
    done
    tag="$name.${#nodes[@]}nodes"
    local t0; t0=$(date +%s.%N)
    for node in "${nodes[@]}"; do
      "$core" --robot "$robot" --net "$net" "${sets[@]}" "${nsets[@]}" "${place[@]}" --node "$node" --link-url "$url" \
        --replay "$log" --out "$tmp/$tag.$node.lcmlog" > "$tmp/$tag.$node.txt" 2>&1 &
      pids+=($!)
    done
    local rc=0
    for pid in "${pids[@]}"; do wait "$pid" || rc=1; done
    local secs; secs=$(echo "$(date +%s.%N) - $t0" | bc)
    if [ $rc -ne 0 ]; then
      echo "FAIL: $tag: a node failed"; for node in "${nodes[@]}"; do tail -3 "$tmp/$tag.$node.txt"; done; fail=1; continue
    fi
    # the commands come from one node (the first dynamic behavior's, else the gaze's); the others send none
    cat "$tmp/$tag".*.lcmlog > /dev/null
    : > "$tmp/$tag.cmds"
    for node in "${nodes[@]}"; do "$report" commands "$tmp/$tag.$node.lcmlog" >> "$tmp/$tag.cmds"; done
    local got; got=$(wc -l < "$tmp/$tag.cmds")
    if ! cmp -s "$tmp/$name.ref.cmds" "$tmp/$tag.cmds"; then
      echo "FAIL: $tag ($placement): $got commands, the reference $want; first differences:"
      diff "$tmp/$name.ref.cmds" "$tmp/$tag.cmds" | cut -c1-80 | head -4
      for node in "${nodes[@]}"; do tail -2 "$tmp/$tag.$node.txt"; done
      [ -z "${KEEP:-}" ] || cp -r "$tmp" "$KEEP"
      fail=1
      continue
    fi
    if ! links_clean "$tmp/$tag".*.txt; then echo "FAIL: $tag: link messages dropped"; fail=1; continue; fi
    printf 'ok: %s (%s): %d commands equal the single process byte for byte (%.1f s)\n' "$tag" "$placement" "$got" "$secs"
  done
}

# experiment 1: a recorded log of the short experiment
scripts/experiment.sh exp1 --short --seed 0 --no-figures --build "$(realpath --relative-to="$src" "$build")" --out "$tmp/e1" \
  > "$tmp/e1.txt" 2>&1 || { cat "$tmp/e1.txt"; exit 1; }
# The gaze returns to its learned goal (exp1_spectrum's return_gain and return_after): on another node
# than im1 it walks on im1's ontogenetic signal from the link message.
replay exp1 "$tmp/e1/seed0/run.lcmlog" config/nets/exp1.ini net.seed=0 module:im1.train_samples=500 \
  behavior:gaze.return_gain=3 behavior:gaze.return_after=20 -- \
  "all=module:im1,phylogenetic,behavior:gaze" \
  "eye=module:im1,phylogenetic body=behavior:gaze" \
  "eye=module:im1 instinct=phylogenetic body=behavior:gaze"

# ... and with the camera on one node ([net] view_node = cam): cam filters the frames for the
# phylogenetic module and sends im1's node the gray view, so that eye reads no frames and steps on the
# links (training im1 on the views it receives); once with a message per module, once with batches.
NODE_SETS=net.view_node=cam replay exp1-views "$tmp/e1/seed0/run.lcmlog" config/nets/exp1.ini net.seed=0 \
  module:im1.train_samples=500 behavior:gaze.return_gain=3 behavior:gaze.return_after=20 -- \
  "cam=phylogenetic eye=module:im1 body=behavior:gaze"
if grep -q "node eye of .*no sensors (steps on its links)" "$tmp/exp1-views.3nodes.eye.txt" &&
   grep -q "node cam of .*sensors from the log" "$tmp/exp1-views.3nodes.cam.txt"; then
  echo "ok: exp1-views: eye reads no frames, its gray view comes from cam"
else
  echo "FAIL: exp1-views: eye should read no frames:"; head -3 "$tmp/exp1-views.3nodes.eye.txt"; fail=1
fi
NODE_SETS=net.view_node=cam replay exp1-views-batches "$tmp/e1/seed0/run.lcmlog" config/nets/exp1.ini net.seed=0 \
  module:im1.train_samples=500 behavior:gaze.return_gain=3 behavior:gaze.return_after=20 net.link_messages=node \
  net.link_batch=8 -- "cam=phylogenetic eye=module:im1,behavior:gaze"

# ... and the return changed the walk: the thesis walk's commands differ from that reference's.
"$core" --robot "$robot" --net config/nets/exp1.ini --set net.seed=0 --set module:im1.train_samples=500 \
  --replay "$tmp/e1/seed0/run.lcmlog" --out "$tmp/exp1.thesis.lcmlog" --quiet > "$tmp/exp1.thesis.txt" 2>&1
if "$report" commands "$tmp/exp1.thesis.lcmlog" | cmp -s - "$tmp/exp1.ref.cmds"; then
  echo "FAIL: exp1: the returning gaze gave the thesis walk's commands (the learned signal never steered it)"; fail=1
else
  echo "ok: exp1: the returning gaze's commands differ from the thesis walk's"
fi

# A node that stops (eye, after 300 of the log's steps, without saying its log ended) is reported by
# the other: body, which steps on eye's links, says eye has been silent past [net] link_timeout_ms,
# counts it, and exits on SIGTERM with its summary.
dead=(--robot "$robot" --net config/nets/exp1.ini --set net.seed=0 --set module:im1.train_samples=500
      --set net.link_timeout_ms=300 --set module:im1.node=eye --set phylogenetic.node=eye --set behavior:gaze.node=body
      --link-url "$url" --replay "$tmp/e1/seed0/run.lcmlog")
"$core" "${dead[@]}" --node body --out "$tmp/dead.body.lcmlog" > "$tmp/dead.body.txt" 2>&1 & body=$!
"$core" "${dead[@]}" --node eye --steps 300 --out "$tmp/dead.eye.lcmlog" > "$tmp/dead.eye.txt" 2>&1
for _ in $(seq 1 100); do grep -q "node eye silent" "$tmp/dead.body.txt" && break; sleep 0.1; done
kill -TERM $body; wait $body
rc=$?
if [ $rc -eq 0 ] && grep -q "^idra-core: node body: node eye silent for [0-9]* ms (link timeout 1)" "$tmp/dead.body.txt" &&
   grep -q "^idra-core: 300 steps" "$tmp/dead.body.txt" &&
   grep -q "^idra-core: node body: [1-9][0-9]* link timeout(s); node eye last heard [0-9.]* s ago" "$tmp/dead.body.txt"; then
  echo "ok: a stopped node is reported: $(grep -m1 "node eye silent" "$tmp/dead.body.txt")"
else
  echo "FAIL: the stopped node eye (body exit $rc):"; tail -5 "$tmp/dead.body.txt"; fail=1
fi

# A lost link message (eye does not send step 500's im1 link: IDRA_TEST_DROP_LINK, fault injection):
# body's step 500 waits link_timeout_ms, says WAITING for it, eye sends it again, and the commands are
# still the single process's byte for byte. With link_messages = node the lost datagram is eye's
# node_links_t of the step, which carries im1 with the phylogenetic signal.
# With link_batch = 8 the lost datagram carries the steps around 500: body waits for the last of them
# (the next message's prev_seq says it was sent), asks for it, and gets the whole batch again.
lost_link() {
  local messages=$1 chan=$2 batch=${3:-1} waited=500
  [ "$batch" -gt 1 ] && waited='[0-9]*'
  local lost=(--robot "$robot" --net config/nets/exp1.ini --set net.seed=0 --set module:im1.train_samples=500
        --set behavior:gaze.return_gain=3 --set behavior:gaze.return_after=20 --set net.link_timeout_ms=300
        --set net.link_messages="$messages" --set net.link_batch="$batch" --set module:im1.node=eye --set phylogenetic.node=eye
        --set behavior:gaze.node=body --link-url "$url" --replay "$tmp/e1/seed0/run.lcmlog")
  timeout 60 "$core" "${lost[@]}" --node body --out "$tmp/lost.body.lcmlog" > "$tmp/lost.body.txt" 2>&1 & body=$!
  IDRA_TEST_DROP_LINK=500 timeout 60 "$core" "${lost[@]}" --node eye --out "$tmp/lost.eye.lcmlog" > "$tmp/lost.eye.txt" 2>&1
  local rc=$?
  wait $body || rc=1
  local resent; resent=$(grep -o '([0-9]* sent again)' "$tmp/lost.eye.txt" | grep -o '[0-9]*')
  if [ $rc -eq 0 ] && grep -q "IDRA_TEST_DROP_LINK: step 500's $chan not sent" "$tmp/lost.eye.txt" &&
     grep -q "step $waited has waited [0-9]* ms for \[module im1\] of node eye" "$tmp/lost.body.txt" &&
     [ "${resent:-0}" -ge 1 ] && "$report" commands "$tmp/lost.body.lcmlog" | cmp -s - "$tmp/exp1.ref.cmds"; then
    echo "ok: link_messages = $messages, link_batch = $batch: a lost link message is sent again when its receiver says it waits: the commands equal the single process's"
  else
    echo "FAIL: link_messages = $messages, link_batch = $batch: the lost link message (exit $rc, resent ${resent:-0}):"; tail -n 3 "$tmp"/lost.*.txt; fail=1
  fi
}
lost_link module IDRA_LINK_im1
lost_link node IDRA_LINKS_eye
lost_link node IDRA_LINKS_eye 8

# Asynchronous mode ([net] link_mode = async): nobody waits. The phylogenetic node stops after 300 of
# the log's steps (without saying its log ended); eye, which reads the camera too, goes on over the whole
# log on the last phylogenetic value it had (in sync mode it would wait at step 300, as body does above),
# and body, which steps on eye's links, exits once it has stepped the log's last step (it may skip
# steps: it takes the newest).
asy=(--robot "$robot" --net config/nets/exp1.ini --set net.seed=0 --set module:im1.train_samples=500
     --set net.link_mode=async --set module:im1.node=eye --set phylogenetic.node=instinct
     --set behavior:gaze.node=body --link-url "$url" --replay "$tmp/e1/seed0/run.lcmlog")
# async_run TAG ARGS -- INSTINCT_ARGS: body and eye (60 s at most each) in the background, instinct with
# its own arguments; rc 0 when all three exited 0; their files $tmp/TAG.NODE.*
async_run() {
  local tag=$1 args=() b e; shift
  while [ "$1" != -- ]; do args+=("$1"); shift; done
  shift
  timeout 60 "$core" "${args[@]}" --node body --out "$tmp/$tag.body.lcmlog" > "$tmp/$tag.body.txt" 2>&1 & b=$!
  timeout 60 "$core" "${args[@]}" --node eye --out "$tmp/$tag.eye.lcmlog" > "$tmp/$tag.eye.txt" 2>&1 & e=$!
  "$core" "${args[@]}" --node instinct "$@" --out "$tmp/$tag.instinct.lcmlog" > "$tmp/$tag.instinct.txt" 2>&1
  rc=$?
  wait $e || rc=1
  wait $b || rc=1
}
async_run async "${asy[@]}" -- --steps 300
want=$(grep -o '^idra-core: [0-9]* steps' "$tmp/exp1.1nodes.all.txt" | head -1) # the one-node replay's
phylo_in=$(grep -o "node eye: [0-9]* link messages sent ([0-9]* sent again), [0-9]* accepted" "$tmp/async.eye.txt" | grep -o '[0-9]* accepted' | awk '{print $1}')
body_steps=$(grep -o '^idra-core: [0-9]* steps' "$tmp/async.body.txt" | awk '{print $2}')
if [ $rc -eq 0 ] && [ -n "$want" ] && grep -q "^$want" "$tmp/async.eye.txt" && [ -n "$phylo_in" ] &&
   [ "$phylo_in" -le 300 ] && ! grep -q "has waited" "$tmp/async.eye.txt" "$tmp/async.body.txt" &&
   [ "${body_steps:-0}" -gt 300 ]; then
  echo "ok: async: eye ran the whole log ($want) on $phylo_in phylogenetic values from the node that stopped at 300; body stepped $body_steps"
else
  echo "FAIL: async with a dead node (exit $rc; reference: $want; eye took $phylo_in phylogenetic values):"
  tail -n 4 "$tmp"/async.*.txt; fail=1
fi

# ... and with the camera on the phylogenetic node ([net] view_node = instinct): eye steps on the newest
# gray view it has (none before the first: that step is left out), never waits, and covers the log.
async_run asyncv "${asy[@]}" --set net.view_node=instinct --
eye_steps=$(grep -o '^idra-core: [0-9]* steps' "$tmp/asyncv.eye.txt" | awk '{print $2}')
body_steps=$(grep -o '^idra-core: [0-9]* steps' "$tmp/asyncv.body.txt" | awk '{print $2}')
if [ $rc -eq 0 ] && grep -q "node eye of .*no sensors (steps on its links)" "$tmp/asyncv.eye.txt" &&
   ! grep -q "has waited" "$tmp/asyncv.eye.txt" "$tmp/asyncv.body.txt" && [ "${eye_steps:-0}" -gt 300 ] &&
   [ "${body_steps:-0}" -gt 300 ]; then
  echo "ok: async with views: eye stepped $eye_steps steps on the gray views from instinct, body $body_steps"
else
  echo "FAIL: async with views (exit $rc; eye $eye_steps steps, body $body_steps):"; tail -n 4 "$tmp"/asyncv.*.txt; fail=1
fi

# experiment 2: a session of idra-run from scratch (training on fewer samples, then running), all channels logged
e2=(--set module:im1.train_samples=1100 --set module:im2.train_samples=300 --set module:im3.train_samples=300
    --set behavior:right_arm.train_samples=300)
"$run" --scene config/scenes/exp2.ini --robot "$robot" --net config/nets/exp2.ini "${e2[@]}" --seed 0 --steps 2200 \
  --log "$tmp/e2.lcmlog" > "$tmp/e2.txt" 2>&1 || { cat "$tmp/e2.txt"; exit 1; }
replay exp2 "$tmp/e2.lcmlog" config/nets/exp2.ini net.seed=0 module:im1.train_samples=1100 module:im2.train_samples=300 \
  module:im3.train_samples=300 behavior:right_arm.train_samples=300 module:im1.feedback=im3 \
  module:im2.feedback_signals=im3 -- \
  "all=module:im1,module:im2,module:im3,phylogenetic,behavior:right_arm" \
  "eye=module:im1,phylogenetic arm=module:im2,module:im3,behavior:right_arm" \
  "eye=module:im1 arm=module:im2,module:im3,phylogenetic top=behavior:right_arm"
# ... and with one message per node and step ([net] link_messages = node): each node sends what it has
# before it waits and the rest at the step's end; once the net is trained a node steps without the
# modules it does not read (eye: im2; im1 reads im3 by its feedback link).
replay exp2-node-messages "$tmp/e2.lcmlog" config/nets/exp2.ini net.seed=0 module:im1.train_samples=1100 \
  module:im2.train_samples=300 module:im3.train_samples=300 behavior:right_arm.train_samples=300 \
  module:im1.feedback=im3 module:im2.feedback_signals=im3 net.link_messages=node -- \
  "eye=module:im1,phylogenetic arm=module:im2,module:im3,behavior:right_arm" \
  "eye=module:im1 arm=module:im2,module:im3,phylogenetic top=behavior:right_arm"
# ... and with messages of up to 8 steps ([net] link_batch = 8): a node that runs ahead sends a batch
# when it is full or before it waits (for a link, the log's next step, a slower node)
replay exp2-batches "$tmp/e2.lcmlog" config/nets/exp2.ini net.seed=0 module:im1.train_samples=1100 \
  module:im2.train_samples=300 module:im3.train_samples=300 behavior:right_arm.train_samples=300 \
  module:im1.feedback=im3 module:im2.feedback_signals=im3 net.link_messages=node net.link_batch=8 -- \
  "eye=module:im1,phylogenetic arm=module:im2,module:im3,behavior:right_arm" \
  "eye=module:im1 arm=module:im2,module:im3,phylogenetic top=behavior:right_arm"
# ... and with the camera on the phylogenetic module's node ([net] view_node = eye): im1's node gets the
# gray view from eye and reads only the joints (arm: for im2 and the behavior), or nothing (top)
NODE_SETS=net.view_node=eye replay exp2-views "$tmp/e2.lcmlog" config/nets/exp2.ini net.seed=0 \
  module:im1.train_samples=1100 module:im2.train_samples=300 module:im3.train_samples=300 \
  behavior:right_arm.train_samples=300 module:im1.feedback=im3 module:im2.feedback_signals=im3 -- \
  "eye=phylogenetic arm=module:im1,module:im2,module:im3,behavior:right_arm" \
  "eye=phylogenetic top=module:im1 arm=module:im2,module:im3,behavior:right_arm"
# Behaviors on different nodes: a robot with a second dynamic behavior on the same arm, the net with
# it and the gaze (on the output, im3) beside right_arm. One process sends right_arm's movements, the
# first dynamic behavior's; second_arm and the gaze still step and draw. With one generator for
# both arms, a node running right_arm alone would draw other movements than the one process.
ROBOT=$tmp/two_arms.ini
{ cat "$robot"; printf '\n[behavior second_arm]\nkind = dynamic\nactuators = RShoulderPitch RShoulderRoll RElbowYaw RElbowRoll\n'
  printf 'channel = MOTOR_COMMAND\njoints_filter = arm_joints\nprimitives_count = 5\nprimitives_sigma = 6.7\n'
  printf 'primitives_samples = 20\nduration = 1.0\nstroke = 1.0\n'; } > "$ROBOT"
{ cat config/nets/exp2.ini; printf '\n[behavior second_arm]\npreset = best\nsignal = im3\n\n[behavior gaze]\nsignal = im3\n'; } \
  > "$tmp/exp2_behaviors.ini"
replay exp2-behaviors "$tmp/e2.lcmlog" "$tmp/exp2_behaviors.ini" net.seed=0 module:im1.train_samples=1100 \
  module:im2.train_samples=300 module:im3.train_samples=300 behavior:right_arm.train_samples=300 \
  behavior:second_arm.train_samples=300 net.link_messages=node -- \
  "eye=module:im1,phylogenetic arm=module:im2,module:im3,behavior:right_arm other=behavior:second_arm,behavior:gaze" \
  "net=module:im1,module:im2,module:im3,phylogenetic,behavior:second_arm,behavior:gaze arm=behavior:right_arm"
# ... and each node resumes from its own saved part: the arm node's state has no clusters for
# second_arm, the other's none for right_arm (each places its part before it loads). Both the one
# process and the nodes save after the replay above's training, then run the log once more (--mode
# run: a node whose part has no module knows the net trained from its saved part).
b2=(--net "$tmp/exp2_behaviors.ini" --set net.seed=0 --set module:im1.train_samples=1100 --set module:im2.train_samples=300
    --set module:im3.train_samples=300 --set behavior:right_arm.train_samples=300 --set behavior:second_arm.train_samples=300
    --set net.link_messages=node)
bplace=(--set module:im1.node=net --set module:im2.node=net --set module:im3.node=net --set phylogenetic.node=net
        --set behavior:second_arm.node=net --set behavior:gaze.node=net --set behavior:right_arm.node=arm)
for pass in train run; do
  mode=(); [ $pass = run ] && mode=(--mode run)
  "$core" --robot "$ROBOT" "${b2[@]}" "${mode[@]}" --state "$tmp/bs.one" --replay "$tmp/e2.lcmlog" \
    --out "$tmp/bs.one.$pass.lcmlog" --step-times "$tmp/bs.one.$pass.times" --quiet > "$tmp/bs.one.$pass.txt" 2>&1 || { echo "FAIL: one process, $pass:"; tail -3 "$tmp/bs.one.$pass.txt"; fail=1; }
  pids=()
  for node in net arm; do
    timeout 120 "$core" --robot "$ROBOT" "${b2[@]}" "${bplace[@]}" "${mode[@]}" --node $node --state "$tmp/bs.$node" --link-url "$url" \
      --replay "$tmp/e2.lcmlog" --out "$tmp/bs.$node.$pass.lcmlog" --step-times "$tmp/bs.$node.$pass.times" \
      > "$tmp/bs.$node.$pass.txt" 2>&1 &
    pids+=($!)
  done
  wait "${pids[0]}" && wait "${pids[1]}" || { echo "FAIL: nodes, $pass:"; tail -n 3 "$tmp"/bs.*.$pass.txt; fail=1; }
done
"$report" commands "$tmp/bs.one.run.lcmlog" > "$tmp/bs.one.cmds"
cat "$tmp/bs.net.run.lcmlog" > /dev/null
{ "$report" commands "$tmp/bs.net.run.lcmlog"; "$report" commands "$tmp/bs.arm.run.lcmlog"; } > "$tmp/bs.nodes.cmds"
if [ "$(wc -l < "$tmp/bs.one.cmds")" -gt 100 ] && cmp -s "$tmp/bs.one.cmds" "$tmp/bs.nodes.cmds" &&
   grep -q "loaded" "$tmp/bs.arm.run.txt"; then
  echo "ok: exp2-behaviors resumed: each node loads its own part; $(wc -l < "$tmp/bs.one.cmds") commands equal the one process's"
else
  echo "FAIL: exp2-behaviors resumed: $(wc -l < "$tmp/bs.one.cmds") commands against $(wc -l < "$tmp/bs.nodes.cmds")"
  tail -n 2 "$tmp"/bs.*.run.txt; fail=1
fi
# --step-times: a line per answered step, seq in order, started before answered, one clock for all
for f in one net arm; do
  if awk -v want="$(wc -l < "$tmp/bs.one.cmds")" 'NF != 3 || $1 != NR - 1 || $3 < $2 {bad = 1} END {exit bad || NR != want}' \
     "$tmp/bs.$f.run.times"; then echo "ok: --step-times of $f: $(wc -l < "$tmp/bs.$f.run.times") steps"
  else echo "FAIL: --step-times of $f:"; head -n 3 "$tmp/bs.$f.run.times"; fail=1; fi
done
unset ROBOT
exit $fail
