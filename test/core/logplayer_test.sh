#!/usr/bin/env bash
# Stock LCM tools: lcm-logplayer plays only the sensor channels of a
# recorded experiment-1 log (scripts/experiment.sh exp1 --short, seed 0,
# the multicast path) into a live idra-core started from the state saved
# after training, over udpm in a private network namespace; the commands
# idra-core sends (its own log, --log) are byte-identical to the recorded
# ones (idra-report commands). usage: logplayer_test.sh BUILD SRC
set -u
if [ "${IDRA_NETNS:-}" != 1 ]; then
  exec env IDRA_NETNS=1 unshare -rn bash "$0" "$@"
fi
ip link set lo up && ip route add 224.0.0.0/4 dev lo || { echo "no multicast route in the namespace"; exit 1; }
build=$(cd "$1" && pwd) src=$(cd "$2" && pwd)
core=$build/tools/idra-core/idra-core report=$build/tools/idra-report/idra-report
tmp=$(mktemp -d); trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$tmp"' EXIT
cd "$src"
command -v lcm-logplayer > /dev/null || { echo "FAIL: lcm-logplayer missing (liblcm-bin)"; exit 1; }
scripts/experiment.sh exp1 --short --seed 0 --no-figures --build "$(realpath --relative-to="$src" "$build")" --out "$tmp/e" \
  > "$tmp/e.txt" 2>&1 || { cat "$tmp/e.txt"; exit 1; }
rec=$tmp/e/seed0/run.lcmlog
steps=$("$report" count "$rec" IDRA_STATUS | awk '{print $1}')
cp -r "$tmp/e/seed0/trained" "$tmp/st"
url='udpm://239.255.76.67:7667?ttl=0'
"$core" --robot config/robots/nao_sim.ini --net config/nets/exp1.ini --seed 0 --set module:im1.train_samples=500 \
  --state "$tmp/st" --mode run --steps "$steps" --lcm-url "$url&recv_buf_size=4194304" --log "$tmp/live.lcmlog" \
  > "$tmp/core.txt" 2>&1 & corepid=$!
sleep 0.5 # idra-core subscribes before the first frame is played
# UDP drops what a busy reader leaves in its socket: a 4 MB buffer (some 70 frames) and half the recorded
# pace give idra-core room on a loaded machine; a lost frame shows below as fewer messages accepted
lcm-logplayer --lcm-url="$url" --speed=0.5 --regexp='IDRA_(CAMERA|JOINT_STATE)' "$rec" > "$tmp/player.txt" 2>&1
for _ in $(seq 1 50); do kill -0 $corepid 2>/dev/null || break; sleep 0.1; done
kill -TERM $corepid 2>/dev/null; wait $corepid
"$report" commands "$rec" > "$tmp/recorded.cmds" && "$report" commands "$tmp/live.lcmlog" > "$tmp/live.cmds"
n=$(wc -l < "$tmp/recorded.cmds")
if [ "$n" -ge "$steps" ] && cmp -s "$tmp/recorded.cmds" "$tmp/live.cmds"; then
  echo "ok: lcm-logplayer's sensor messages into a live idra-core: its $n commands equal the recorded ones byte for byte"
else
  echo "FAIL: the live commands differ from the recorded ones ($n recorded, $(wc -l < "$tmp/live.cmds") live)"
  diff "$tmp/recorded.cmds" "$tmp/live.cmds" | cut -c1-60 | head -6
  tail -3 "$tmp/core.txt"
  [ -z "${KEEP:-}" ] || cp -r "$tmp" "$KEEP"
  exit 1
fi
