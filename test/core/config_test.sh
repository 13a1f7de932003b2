#!/usr/bin/env bash
# idra-core configuration: every shipped robot/net pair binds (--check exit
# 0, --dot is a digraph); a table of bad files, each refused with exit 2
# and its expected `file:line: [section] key: what is wrong` line; all
# problems of a file are reported, not just the first.
set -u
core=$1 src=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
robot=$src/config/robots/nao_sim.ini
for n in exp1 exp1_spectrum exp2; do
  if ! "$core" --check --robot "$robot" --net "$src/config/nets/$n.ini" > "$tmp/out" 2>&1; then
    echo "FAIL: $n does not bind:"; cat "$tmp/out"; fail=1
  elif ! grep -q '^bind: ok' "$tmp/out"; then echo "FAIL: $n: no 'bind: ok'"; fail=1; fi
  "$core" --dot --robot "$robot" --net "$src/config/nets/$n.ini" | head -1 | grep -q '^digraph' || { echo "FAIL: $n --dot"; fail=1; }
done

# case NAME, net text (appended to a valid exp1 net unless it starts with [net]), expected message (grep -F)
check() {
  local name=$1 text=$2 want=$3 set=${4:-}
  printf '%s\n' "$text" > "$tmp/$name.ini"
  local args=(--check --robot "$robot" --net "$tmp/$name.ini")
  [ -n "$set" ] && args+=(--set "$set")
  "$core" "${args[@]}" > "$tmp/out" 2>&1
  local rc=$?
  if [ $rc -ne 2 ]; then echo "FAIL: $name: exit $rc, expected 2"; cat "$tmp/out"; fail=1; return; fi
  if ! grep -qF -- "$want" "$tmp/out"; then echo "FAIL: $name: expected '$want', got:"; cat "$tmp/out"; fail=1; return; fi
  echo "ok: $name: $(grep -F -- "$want" "$tmp/out" | head -1)"
}
base='[net]
name = t
[phylogenetic]
instincts = saturation
[module im1]
inputs = gray
[behavior gaze]
signal = im1'
check unknown_section "$base
[modul im2]
inputs = gray" "/unknown_section.ini:9: [modul im2] unknown section"
check unknown_key "$base
colour = red" "unknown_key.ini:9: [behavior gaze] colour: unknown key"
check bad_type "${base/inputs = gray/inputs = gray
creation_gate = high}" "bad_type.ini:7: [module im1] creation_gate: 'high' is not a number"
check bad_range "${base/inputs = gray/inputs = gray
creation_gate = 1.5}" "bad_range.ini:7: [module im1] creation_gate: 1.5 is out of range [0, 1]"
check not_a_number "${base/inputs = gray/inputs = gray
kmeans_max_clusters = many}" "not_a_number.ini:7: [module im1] kmeans_max_clusters: 'many' is not an integer"
check bad_enum "${base/inputs = gray/inputs = gray
normalise = l3}" "bad_enum.ini:7: [module im1] normalise: 'l3' is not one of: l2, none"
check bad_when_full "${base/inputs = gray/inputs = gray
when_full = always}" "bad_when_full.ini:7: [module im1] when_full: 'always' is not one of: join, stop"
printf '%s\n' "${base/inputs = gray/inputs = gray
when_full = stop}" > "$tmp/when_full.ini"
"$core" --check --robot "$robot" --net "$tmp/when_full.ini" 2>&1 | grep -q '^bind: ok' || { echo "FAIL: when_full = stop does not bind"; fail=1; }
check dangling_filter "${base/inputs = gray/inputs = grey}" "dangling_filter.ini:6: [module im1] inputs: 'grey' is neither a filter"
check dangling_module "${base/signal = im1/signal = im7}" "dangling_module.ini:8: [behavior gaze] signal: no [module im7] in the net"
check dangling_instinct "${base/instincts = saturation/instincts = curiosity}" "dangling_instinct.ini:4: [phylogenetic] instincts: no [instinct curiosity] in the robot"
check duplicate_section "$base
[module im1]
inputs = gray" "duplicate_section.ini:9: [module im1] duplicate section (first at"
check duplicate_key "${base/inputs = gray/inputs = gray
inputs = saturation}" "duplicate_key.ini:7: [module im1] inputs: duplicate key (first at line 6)"
check unknown_behavior "$base
[behavior wave]" "unknown_behavior.ini:9: [behavior wave] the robot"
check backward_link "$base
[module im0]
layer = 2
inputs = gray
[module im2]
layer = 1
inputs = im0" "[module im2] inputs: 'im0' is in layer 2, not below layer 1"
check cycle "$base
[module a]
layer = 2
inputs = im1 b
[module b]
layer = 2
inputs = a" "is in a cycle of forward links"
check feedback_filter "${base/inputs = gray/inputs = gray
feedback = saturation}" "'saturation' is a filter: only modules make feedback links"
check set_range "$base" "--set module:im1.creation_gate=2: [module im1] creation_gate: 2 is out of range [0, 1]" "module:im1.creation_gate=2"
check set_alias_range "$base" "--set module:im1.gate=2: [module im1] creation_gate: 2 is out of range [0, 1]" "module:im1.gate=2"
check set_no_section "$base" "--set module:im9.creation_gate=0.5: no section [module im9]" "module:im9.creation_gate=0.5"
check set_did_you_mean "$base" "--set module:im1.kmeans_widht=1: [module im1] kmeans_widht: unknown key; did you mean 'kmeans_width'?" "module:im1.kmeans_widht=1"
check did_you_mean "${base/inputs = gray/inputs = gray
creaton_gate = 0.5}" "did_you_mean.ini:7: [module im1] creaton_gate: unknown key; did you mean 'creation_gate'?"
check no_suggestion "${base/inputs = gray/inputs = gray
zzz = 0.5}" "no_suggestion.ini:7: [module im1] zzz: unknown key"
grep -q "did you mean" "$tmp/out" && { echo "FAIL: a suggestion for zzz"; fail=1; }
check alias_and_name "${base/inputs = gray/inputs = gray
gate = 0.5
creation_gate = 0.5}" "alias_and_name.ini:7: [module im1] gate: given with its new name creation_gate (line 8): keep one"
check hebbian_moved "${base/inputs = gray/inputs = gray
hebbian = relevant}" "hebbian_moved.ini:7: [module im1] hebbian: set once for every module, in [net] hebbian"
check kind_only "$base
preset = best" "kind_only.ini:9: [behavior gaze] preset: only for dynamic behavior sections"
check kind_only_table "$base
epsilon = 0.2" "kind_only_table.ini:9: [behavior gaze] epsilon: only for dynamic behavior sections"
# A deprecated name still works, and --check says so.
printf '%s\n' "${base/inputs = gray/inputs = gray
gate = 0.5}" > "$tmp/alias.ini"
"$core" --check --robot "$robot" --net "$tmp/alias.ini" > "$tmp/out" 2>&1 && grep -q "alias.ini:7: \[module im1\] gate: deprecated name: use creation_gate" "$tmp/out" &&
  grep -q "\[module im1\] creation_gate = 0.5  (.*alias.ini:7)" "$tmp/out" && echo "ok: deprecated alias read and reported" ||
  { echo "FAIL: deprecated alias:"; cat "$tmp/out"; fail=1; }
# Presets come from the library's table; an override of one key wins and --check says where each value came from.
"$core" --check --robot "$robot" --net "$src/config/nets/exp2.ini" --set behavior:right_arm.preset=faithful \
  --set behavior:right_arm.epsilon=0.25 > "$tmp/out" 2>&1
grep -q "\[behavior right_arm\] epsilon = 0.25  (--set behavior:right_arm.epsilon=0.25)" "$tmp/out" &&
  grep -q "\[behavior right_arm\] explore = epsilon  (preset faithful)" "$tmp/out" &&
  grep -q "\[behavior right_arm\] n_clusters = 25  (preset faithful)" "$tmp/out" &&
  grep -q "\[net\] hebbian = phylogenetic  (preset faithful)" "$tmp/out" &&
  grep -q "explore epsilon (random untried), select > 0.8, K 5 / 0.3, epsilon 0.25" "$tmp/out" &&
  echo "ok: preset values and an override, with their sources" || { echo "FAIL: preset override:"; cat "$tmp/out"; fail=1; }
# Placement on nodes (issue 16): a placed net binds, --check lists each node's part and the links
# between nodes and which node sends the commands, --dot draws a cluster per node; behaviors on
# different nodes bind (the first dynamic behavior's node sends the commands); a part left unplaced,
# a bad node name and an unknown --node are refused with exit 2 and file:line: [section] node.
placed=${base/inputs = gray/inputs = gray
node = eye}
placed=${placed/instincts = saturation/instincts = saturation
node = eye}
placed="$placed
node = body"
printf '%s\n' "$placed" > "$tmp/placed.ini"
"$core" --check --robot "$robot" --net "$tmp/placed.ini" > "$tmp/out" 2>&1 && grep -q '^placement: 2 node(s)' "$tmp/out" &&
  grep -q '^  node eye: \[module im1\] \[phylogenetic\]; receives 0 link(s)' "$tmp/out" &&
  grep -q '^  node body: \[behavior gaze\] (sends the commands); receives 2 link(s), 520 payload bytes a step' "$tmp/out" &&
  echo "ok: a placed net binds and --check lists its nodes" || { echo "FAIL: placed net --check:"; cat "$tmp/out"; fail=1; }
"$core" --dot --robot "$robot" --net "$tmp/placed.ini" > "$tmp/out" 2>&1 && grep -q 'subgraph "cluster_node_eye"' "$tmp/out" &&
  grep -q 'subgraph "cluster_node_body"' "$tmp/out" && ! grep -q cluster_layer "$tmp/out" &&
  echo "ok: --dot of a placed net: one cluster per node" || { echo "FAIL: placed net --dot:"; cat "$tmp/out"; fail=1; }
"$core" --check --robot "$robot" --net "$src/config/nets/exp1.ini" 2>&1 | grep -q '^placement: not placed' &&
  echo "ok: an unplaced net says so" || { echo "FAIL: unplaced net placement line"; fail=1; }
sed -e 's/^\[behavior right_arm\]/&\nnode = arm/' -e 's/^\[module im[123]\]/&\nnode = net/' -e 's/^\[phylogenetic\]/&\nnode = net/' \
  "$src/config/nets/exp2.ini" > "$tmp/behaviors.ini"
printf '\n[behavior gaze]\nsignal = im3\nnode = head\n' >> "$tmp/behaviors.ini"
"$core" --check --robot "$robot" --net "$tmp/behaviors.ini" > "$tmp/out" 2>&1 && grep -q '^placement: 3 node(s)' "$tmp/out" &&
  grep -q '^  node arm: \[behavior right_arm\] (sends the commands);' "$tmp/out" &&
  grep -q '^  node head: \[behavior gaze\];' "$tmp/out" &&
  echo "ok: behaviors on two nodes bind; the dynamic behavior's node sends the commands" ||
  { echo "FAIL: behaviors on two nodes --check:"; cat "$tmp/out"; fail=1; }
check unplaced_part "${placed/node = body/}" "unplaced_part.ini:9: [behavior gaze] node: the net places its parts on nodes ([behavior gaze] is not placed)"
check batch_needs_node_messages "${placed/name = t/name = t
link_batch = 8}" "batch_needs_node_messages.ini:3: [net] link_batch: 8 steps a message need link_messages = node"
check view_node_unplaced "${base/name = t/name = t
view_node = eye}" "view_node_unplaced.ini:3: [net] view_node: 'eye': the net is not placed on nodes"
check view_node_unknown "${placed/name = t/name = t
view_node = cam}" "view_node_unknown.ini:3: [net] view_node: 'cam' runs no part of the net (its nodes: eye, body)"
# [net] view_node: the camera node sends the gray view to im1's node, which then reads no frames
viewed=${base/inputs = gray/inputs = gray
node = body}
viewed=${viewed/instincts = saturation/instincts = saturation
node = eye}
viewed="${viewed/name = t/name = t
view_node = eye}
node = body"
printf '%s\n' "$viewed" > "$tmp/viewed.ini"
"$core" --check --robot "$robot" --net "$tmp/viewed.ini" > "$tmp/out" 2>&1 &&
  grep -q '^  node body: \[module im1\] \[behavior gaze\] (sends the commands); receives 2 link(s), 4100 payload bytes a step' "$tmp/out" &&
  grep -q '^  view gray: node eye -> node body, 1024 values' "$tmp/out" &&
  "$core" --dot --robot "$robot" --net "$tmp/viewed.ini" | grep -A3 'cluster_node_eye' | grep -q '"f_gray";' &&
  echo "ok: view_node: --check lists the view link and its bytes, --dot draws the view on the camera's node" ||
  { echo "FAIL: view_node --check:"; cat "$tmp/out"; fail=1; }
check bad_node_name "${placed/node = body/node = a.b}" "bad_node_name.ini:11: [behavior gaze] node: 'a.b': a node name is letters, digits, '_' and '-'"
check duplicate_node_key "${placed/node = body/node = body
node = eye}" "duplicate_node_key.ini:12: [behavior gaze] node: duplicate key (first at line 11)"
check exp2_partly_placed "$(sed 's/^\[behavior right_arm\]/&\nnode = a/' "$src/config/nets/exp2.ini")" \
  "the net places its parts on nodes ([module im1] is not placed)"
"$core" --check --robot "$robot" --net "$tmp/placed.ini" --node nose > "$tmp/out" 2>&1
rc=$?
[ $rc -eq 2 ] && grep -q "placed.ini:0: --node nose: no part of the net is placed on this node" "$tmp/out" &&
  grep -q "the net's nodes: eye, body" "$tmp/out" && echo "ok: --node nose refused" || { echo "FAIL: --node nose (exit $rc):"; cat "$tmp/out"; fail=1; }
"$core" --check --robot "$robot" --net "$src/config/nets/exp1.ini" --node eye > "$tmp/out" 2>&1
[ $? -eq 2 ] && grep -q -- "--node eye: the net is not placed on nodes" "$tmp/out" && echo "ok: --node on an unplaced net refused" ||
  { echo "FAIL: --node on an unplaced net:"; cat "$tmp/out"; fail=1; }
# The README's configuration reference is the key tables' (idra-core --reference).
"$core" --reference > "$tmp/ref.md"
awk '/<!-- keys:begin/{f=1;next} /<!-- keys:end/{f=0} f' "$src/README.md" > "$tmp/readme.md"
if cmp -s "$tmp/ref.md" "$tmp/readme.md"; then echo "ok: README reference matches the key tables"
else echo "FAIL: README reference differs from idra-core --reference (regenerate it):"; diff "$tmp/readme.md" "$tmp/ref.md" | head -20; fail=1; fi
# A device or an endless pipe as the net file ends with file:line, at once; a pipe of a real file still works.
timeout 20 "$core" --check --robot "$robot" --net /dev/zero > "$tmp/out" 2>&1
rc=$?
[ $rc -eq 2 ] && grep -q "^/dev/zero:1: more than 1048576 bytes: not a configuration file" "$tmp/out" &&
  echo "ok: --net /dev/zero: $(head -1 "$tmp/out")" || { echo "FAIL: --net /dev/zero (exit $rc):"; head -3 "$tmp/out"; fail=1; }
timeout 20 "$core" --check --robot "$robot" --net /dev/urandom > "$tmp/out" 2>&1
rc=$?
[ $rc -eq 2 ] && echo "ok: --net /dev/urandom: exit 2, $(tail -1 "$tmp/out")" || { echo "FAIL: --net /dev/urandom (exit $rc)"; fail=1; }
"$core" --check --robot "$robot" --net <(cat "$src/config/nets/exp1.ini") 2>&1 | grep -q '^bind: ok' &&
  echo "ok: --net <(cat exp1.ini) binds" || { echo "FAIL: a pipe as the net file"; fail=1; }
# The robot's lcm_url is checked by --check as by the run: ttl > 0 only with allow_network = true.
sed 's|^lcm_url = .*|lcm_url = udpm://239.255.76.67:7667?ttl=5|' "$robot" > "$tmp/robot_ttl.ini"
"$core" --check --robot "$tmp/robot_ttl.ini" --net "$src/config/nets/exp1.ini" > "$tmp/out" 2>&1
rc=$?
[ $rc -eq 2 ] && grep -q "robot_ttl.ini:9: \[robot\] lcm_url: .*ttl" "$tmp/out" && echo "ok: --check refuses the robot's ttl=5: $(tail -1 "$tmp/out")" ||
  { echo "FAIL: robot lcm_url ttl=5 (exit $rc):"; cat "$tmp/out"; fail=1; }
sed -i 's|^name = nao_sim|name = nao_sim\nallow_network = true|' "$tmp/robot_ttl.ini"
"$core" --check --robot "$tmp/robot_ttl.ini" --net "$src/config/nets/exp1.ini" > "$tmp/out" 2>&1 && grep -q '^bind: ok' "$tmp/out" &&
  echo "ok: allow_network = true opts in to ttl=5" || { echo "FAIL: allow_network = true:"; cat "$tmp/out"; fail=1; }
sed 's|^lcm_url = .*|lcm_url = udpm://239.255.76.67:99999?ttl=0|' "$robot" > "$tmp/robot_port.ini"
"$core" --check --robot "$tmp/robot_port.ini" --net "$src/config/nets/exp1.ini" > "$tmp/out" 2>&1
[ $? -eq 2 ] && grep -q "robot_port.ini:9: \[robot\] lcm_url:" "$tmp/out" && echo "ok: --check refuses port 99999" ||
  { echo "FAIL: robot lcm_url port 99999:"; cat "$tmp/out"; fail=1; }
check arena "${base/name = t/name = t
arena_mb = 1}" "arena.ini:3: [net] arena_mb: the agent needs"
check no_net "[module im1]
inputs = gray" "no [net] section"
# Every problem is reported: three independent errors, three lines.
printf '%s\n' "${base/inputs = gray/inputs = gray
creation_gate = 7
kmeans_width = -1
bogus = 1}" > "$tmp/many.ini"
"$core" --check --robot "$robot" --net "$tmp/many.ini" > "$tmp/out" 2>&1
n=$(grep -c 'many.ini:' "$tmp/out")
[ "$n" -eq 3 ] && echo "ok: all three problems reported" || { echo "FAIL: expected 3 problems, got $n:"; cat "$tmp/out"; fail=1; }
# A bad robot file is reported with its own file and line.
sed 's/^vmax = 8.27$/vmax = fast/' "$robot" > "$tmp/robot.ini"
"$core" --check --robot "$tmp/robot.ini" --net "$src/config/nets/exp1.ini" > "$tmp/out" 2>&1
grep -qE "robot.ini:[0-9]+: \[actuator HeadYaw\] vmax: 'fast' is not a number" "$tmp/out" && echo "ok: robot file diagnostics" ||
  { echo "FAIL: robot diagnostics:"; cat "$tmp/out"; fail=1; }
exit $fail
