#!/usr/bin/env bash
# idra-sim in real time (--realtime: frames at a fixed rate whatever the
# controller does, commands applied as they come, no lockstep) driving
# idra-core, in a private network namespace. After a quick lockstep
# training of the experiment-2 net (500 ICA samples for im1, 200 for im2,
# im3 and the motor clusters, instead of 2,000; im1's ICA fails with 200),
# a logged run of N frames at R Hz checks that
# the loop keeps up and nothing is lost:
#   idra-sim: N + 1 frames published, a command for each of the first N,
#     every one before the next frame (none late), none malformed/refused;
#   idra-core: N steps, 0 dropped (malformed), 0 stale, 0 incomplete sets
#     (sensor sets that timed out);
#   the log: N statuses (seq 0..N-1, no gap) and N motor commands.
# "Keeps up" is not a benchmark: the step takes a few ms of the 50 ms
# period (20 Hz), so the mean delay from a frame's publication to its
# command must stay under a quarter of the period, at most 5 % of the
# commands may come after the next frame (a process descheduled on a shared
# machine), and none may come so late that a backlog builds (1 s).
# usage: realtime_test.sh BUILD SRC [FRAMES [RATE]]
set -u
if [ "${IDRA_NETNS:-}" != 1 ]; then
  exec env IDRA_NETNS=1 unshare -rn bash "$0" "$@"
fi
ip link set lo up && ip route add 224.0.0.0/4 dev lo || { echo "no multicast route in the namespace"; exit 1; }
build=$(cd "$1" && pwd) src=$(cd "$2" && pwd)
. "$src/scripts/lib/common.sh"
frames=${3:-300} rate=${4:-20}
core=$build/tools/idra-core/idra-core sim=$build/sim/idra-sim report=$build/tools/idra-report/idra-report
tmp=$(mktemp -d); trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$tmp"' EXIT
cd "$src"
robot=config/robots/nao_sim.ini net=config/nets/exp2.ini scene=config/scenes/exp2.ini
sets=(--set module:im1.train_samples=500 --set module:im2.train_samples=200 --set module:im3.train_samples=200
      --set behavior:right_arm.train_samples=200)
# The default socket receive buffer (~208 KB) holds about three camera
# frames: a process descheduled for 150 ms on a loaded machine would lose
# messages, so the receivers ask for 2 MB (NOTES.md: recv_buf_size).
url='udpm://239.255.76.67:7667?ttl=0&recv_buf_size=2097152'
fail=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fail=1; }
# field LOGFILE REGEX: the number in front of the text REGEX on the log's summary line.
field() { grep -o "[0-9]* $2" "$1" | tail -1 | awk '{print $1}'; }

# 1. training, lockstep (fast, deterministic)
for m in train-net train-motor; do
  "$sim" --scene $scene --lockstep --session 1 --lcm-url "$url" > "$tmp/sim_$m.log" 2>&1 & simpid=$!
  timeout 120 "$core" --robot $robot --net $net "${sets[@]}" --state "$tmp/st" --mode $m --lcm-url "$url" --quiet \
    > "$tmp/core_$m.log" 2>&1
  rc=$?; kill $simpid; wait $simpid 2>/dev/null
  [ $rc -eq 0 ] || { bad "$m (rc $rc)"; tail -5 "$tmp/core_$m.log"; exit 1; }
done
ok "trained (net and motor clusters, lockstep)"

# 2. the realtime run, logged
lcm-logger --lcm-url="$url" -q -c 'IDRA_(JOINT_STATE|STATUS|MOTOR_COMMAND)' -f "$tmp/rt.lcmlog" > /dev/null 2>&1 & logpid=$!
"$core" --robot $robot --net $net "${sets[@]}" --state "$tmp/st" --mode run --steps $frames --lcm-url "$url" \
  > "$tmp/core.log" 2>&1 & corepid=$!
sleep 1
t0=$(date +%s.%N)
"$sim" --scene $scene --realtime --rate $rate --steps $((frames + 1)) --session 2 --lcm-url "$url" > "$tmp/sim.log" 2>&1
simrc=$?
t1=$(date +%s.%N)
for i in $(seq 1 30); do kill -0 $corepid 2>/dev/null || break; sleep 0.1; done
if kill -0 $corepid 2>/dev/null; then
  bad "idra-core still waiting after the simulator stopped (frames lost?)"
  kill -TERM $corepid
fi
wait $corepid; corerc=$?
stop_logger "$report" "$tmp/rt.lcmlog" $((frames - 1)) $logpid
cat "$tmp/sim.log" "$tmp/core.log" | grep -E 'idra-(sim|core): .*(steps|realtime)'
awk -v a="$t0" -v b="$t1" -v n=$((frames + 1)) -v r=$rate 'BEGIN{printf "simulator ran %.1f s for %d frames at %d Hz\n", b - a, n, r}'

# 3. the checks
[ $simrc -eq 0 ] && [ $corerc -eq 0 ] && ok "both exited 0" ||
  { bad "exit status: idra-sim $simrc, idra-core $corerc"; tail -n 40 "$tmp/sim.log" "$tmp/core.log"; }
rt=$(grep 'realtime at' "$tmp/sim.log")
[ "$(field "$tmp/sim.log" 'frames published')" = $((frames + 1)) ] && ok "$((frames + 1)) frames published" ||
  bad "frames published: $rt"
ontime=$(field "$tmp/sim.log" 'commands on time') late=$(field "$tmp/sim.log" 'late')
[ $((ontime + late)) = $frames ] && [ "$(field "$tmp/sim.log" 'for no recent frame')" = 0 ] &&
  ok "a command for each of the $frames frames ($late after the next frame)" || bad "commands: $rt"
read -r mean max < <(echo "$rt" | sed -E 's/.*mean ([0-9.]+) ms, max ([0-9.]+) ms.*/\1 \2/')
awk -v m="$mean" -v x="$max" -v l="$late" -v n=$frames -v r=$rate 'BEGIN{exit !(m < 250 / r && l <= 0.05 * n && x < 1000)}' &&
  ok "keeps up: frame to command mean $mean ms, max $max ms, $late of $frames late (period $((1000 / rate)) ms)" ||
  bad "falls behind: mean $mean ms (limit $((250 / rate))), max $max ms (limit 1000), $late late (limit 5 %)"
[ "$(field "$tmp/sim.log" 'dropped (malformed)')" = 0 ] && [ "$(field "$tmp/sim.log" 'refused')" = 0 ] &&
  ok "simulator: 0 malformed, 0 refused" || bad "simulator counters: $(grep 'commands accepted' "$tmp/sim.log")"
line=$(grep 'incomplete sets' "$tmp/core.log")
[ "$(field "$tmp/core.log" 'steps,')" = $frames ] && [ "$(field "$tmp/core.log" 'dropped (malformed)')" = 0 ] &&
  [ "$(field "$tmp/core.log" 'stale')" = 0 ] && [ "$(field "$tmp/core.log" 'incomplete sets')" = 0 ] &&
  ok "idra-core: $frames steps, 0 dropped, 0 stale, 0 incomplete (timed-out) sets" || bad "idra-core counters: $line"
read -r ns nlast < <("$report" count "$tmp/rt.lcmlog" IDRA_STATUS)
read -r nm mlast < <("$report" count "$tmp/rt.lcmlog" IDRA_MOTOR_COMMAND)
[ "$ns" = $frames ] && [ "$nlast" = $((frames - 1)) ] && [ "$nm" = $frames ] &&
  ok "log: $ns statuses (last seq $nlast), $nm motor commands" || bad "log: $ns statuses (last $nlast), $nm motor commands"
exit $fail
