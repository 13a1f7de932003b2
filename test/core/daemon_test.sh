#!/usr/bin/env bash
# idra-core as a daemon, with idra-sim, in a private network namespace:
# training saves; a corrupt, truncated, foreign, old-format or
# other-configuration state is refused with the reason; hostile LCM
# traffic while running is dropped and counted; the simulator disappearing
# and coming back (a new session) is survived; SIGUSR1 saves; SIGTERM saves
# and exits 0; a restart continues from the saved state; kill -9 during
# saves leaves a loadable state; two replays of a log from the same state
# give byte-identical output logs; a training that fails for good stops it
# with exit 1, naming the module; a refused or missing state.bin falls back
# to .prev and a failed final save is exit 1; a forged far-future step
# costs at most one step; signals during net training save the collected
# samples and a restart resumes; a trained state is not replaced by a less
# trained one without --overwrite-state.
# usage: daemon_test.sh BUILD SRC
set -u
if [ "${IDRA_NETNS:-}" != 1 ]; then
  exec env IDRA_NETNS=1 unshare -rn bash "$0" "$@"
fi
ip link set lo up && ip route add 224.0.0.0/4 dev lo || { echo "no multicast route in the namespace"; exit 1; }
build=$(cd "$1" && pwd) src=$(cd "$2" && pwd)
core=$build/tools/idra-core/idra-core sim=$build/sim/idra-sim junk=$build/test/core/lcm_junk forge=$build/test/core/lcm_forge
report=$build/tools/idra-report/idra-report
tmp=$(mktemp -d); trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$tmp"' EXIT
cd "$src"
robot=config/robots/nao_sim.ini net=config/nets/exp1.ini
sets=(--set module:im1.train_samples=150)
url='udpm://239.255.76.67:7667?ttl=0'
fail=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fail=1; }
awk 'BEGIN{p=0} /^\[phase\]/{p++} p<=1{print}' config/scenes/exp1.ini > "$tmp/train.ini"
statuses() { "$report" count "$1" IDRA_STATUS | awk '{print $1}'; }

# 1. training
"$sim" --scene "$tmp/train.ini" --session 1 > "$tmp/sim0.log" 2>&1 & simpid=$!
"$core" --robot $robot --net $net "${sets[@]}" --state "$tmp/st" --mode train-net > "$tmp/train.log" 2>&1
rc=$?; kill $simpid; wait $simpid 2>/dev/null; simrc=$?
[ $simrc -eq 0 ] && ! grep -q 'LCM receive failed' "$tmp/sim0.log" && ok "idra-sim stops on SIGTERM with exit 0" ||
  { bad "idra-sim on SIGTERM: exit $simrc"; tail -3 "$tmp/sim0.log"; }
[ $rc -eq 0 ] && [ -s "$tmp/st/state.bin" ] && grep -q 'after training' "$tmp/train.log" && ok "train-net saves $(stat -c %s "$tmp/st/state.bin") bytes" ||
  { bad "training (rc $rc)"; cat "$tmp/train.log"; exit 1; }

# 2. corrupt and mismatched states are refused with the reason
# refused WHAT DIR REASON [ARGS...]: a run from DIR's state fails, naming REASON
refused() {
  "$core" --robot $robot --net $net "${sets[@]}" "${@:4}" --state "$2" --mode run --steps 1 > "$tmp/o" 2>&1
  [ $? -ne 0 ] && grep -q "$3" "$tmp/o" && ok "$1 refused: $(tail -1 "$tmp/o")" || { bad "$1"; cat "$tmp/o"; }
}
mkdir -p "$tmp/bad" && cp "$tmp/st/state.bin" "$tmp/bad/state.bin"
printf '\x55' | dd of="$tmp/bad/state.bin" bs=1 seek=200 conv=notrunc 2>/dev/null
refused "corrupt state" "$tmp/bad" 'corrupt: CRC-32 mismatch'
head -c 1000 "$tmp/st/state.bin" > "$tmp/bad/state.bin"
refused "truncated state" "$tmp/bad" 'corrupt: truncated'
printf 'not a state file' > "$tmp/bad/state.bin"
: > "$tmp/bad/state.bin.tmpAAAAAA"; : > "$tmp/bad/state.bin.tmpBBBBBB"  # what a save cut short leaves
refused "foreign file" "$tmp/bad" 'bad magic'
grep -q 'removed 2 temporary file(s) of an interrupted save' "$tmp/o" && [ ! -e "$tmp/bad/state.bin.tmpAAAAAA" ] &&
  ok "start-up removes the orphans of an interrupted save" || { bad "orphan temporaries"; cat "$tmp/o"; }
printf 'IDRACORE\x02\x00\x00\x00' > "$tmp/bad/state.bin"
refused "old framed state" "$tmp/bad" 'old framed format (version 2)'
# scalar code 7 with a valid CRC (bytes 0-15 and 20-len, zlib's CRC-32)
python3 -c 'import sys, zlib, struct
b = bytearray(open(sys.argv[1], "rb").read()); b[6] = 7; n = struct.unpack_from("<I", b, 8)[0]
struct.pack_into("<I", b, 16, zlib.crc32(bytes(b[20:n]), zlib.crc32(bytes(b[:16]))))
open(sys.argv[2], "wb").write(b)' "$tmp/st/state.bin" "$tmp/bad/state.bin"
refused "unknown scalar code" "$tmp/bad" 'unknown scalar code 7'
"$core" --robot $robot --net $net "${sets[@]}" --state "$tmp/st/state.bin" --mode run --steps 1 > "$tmp/o" 2>&1
[ $? -eq 2 ] && grep -q 'not a folder' "$tmp/o" && ok "--state naming a file refused: $(tail -1 "$tmp/o")" ||
  { bad "--state naming a file"; cat "$tmp/o"; }
rm -f "$tmp/bad/state.bin" && mkfifo "$tmp/bad/state.bin"
timeout 10 "$core" --robot $robot --net $net "${sets[@]}" --state "$tmp/bad" --mode run --steps 1 > "$tmp/o" 2>&1
rc=$?; rm -f "$tmp/bad/state.bin"
[ $rc -eq 1 ] && grep -q 'not a regular file' "$tmp/o" && ok "a FIFO as state.bin refused at once" || { bad "FIFO state (rc $rc)"; cat "$tmp/o"; }
refused "mismatched state" "$tmp/st" 'another configuration (hash [0-9a-f]\{16\}, now [0-9a-f]\{16\})' --set module:im1.creation_gate=0.7

# 3. a run with hostile traffic, a simulator restart, SIGUSR1 and SIGTERM, logged
lcm-logger --lcm-url="$url" -q -f "$tmp/live.lcmlog" > /dev/null 2>&1 & logpid=$!
"$core" --robot $robot --net $net "${sets[@]}" --state "$tmp/st" --mode run --lcm-url "$url" --log "$tmp/own.lcmlog" \
  > "$tmp/run.log" 2>&1 & corepid=$!
"$sim" --scene config/scenes/exp1.ini --session 2 --timeout-ms 200 > "$tmp/sim1.log" 2>&1 & simpid=$!
sleep 2
"$junk" "$url" IDRA_ 300 7
sleep 1
kill -0 $corepid 2>/dev/null && ok "alive after 900 hostile messages" || bad "idra-core died under hostile traffic"
kill $simpid; wait $simpid 2>/dev/null
n1=$(statuses "$tmp/live.lcmlog")
sleep 2.5   # the simulator is gone
kill -0 $corepid 2>/dev/null && ok "alive while the simulator is gone" || bad "died without the simulator"
"$sim" --scene config/scenes/exp1.ini --session 3 --timeout-ms 200 > "$tmp/sim2.log" 2>&1 & simpid=$!
sleep 2
n2=$(statuses "$tmp/live.lcmlog")
[ "$n2" -gt "$n1" ] && ok "resumed after the simulator came back ($n1 -> $n2 steps)" || bad "no steps after the restart ($n1 -> $n2)"
grep -q 'new robot session 3' "$tmp/run.log" && ok "new session detected (no learning across the gap)" || bad "no new session line"
kill -USR1 $corepid; sleep 0.5
grep -q 'SIGUSR1' "$tmp/run.log" && ok "SIGUSR1 saves" || bad "SIGUSR1 did not save"
kill -TERM $corepid; wait $corepid; rc=$?
kill $simpid; wait $simpid 2>/dev/null
sleep 0.5; kill -INT $logpid; wait $logpid 2>/dev/null
[ $rc -eq 0 ] && grep -q 'on exit' "$tmp/run.log" && ok "SIGTERM saves and exits 0" || { bad "SIGTERM (rc $rc)"; cat "$tmp/run.log"; }
dropped=$(grep -o '[0-9]* dropped (malformed)' "$tmp/run.log" | awk '{print $1}')
[ "${dropped:-0}" -ge 100 ] && ok "$dropped malformed messages dropped and counted (UDP loses some of the burst)" || { bad "dropped count ${dropped:-none}"; tail -2 "$tmp/run.log"; }
learned=$(grep -o 'loaded .* (\([0-9]*\) steps' "$tmp/run.log" | grep -o '[0-9]* steps' | awk '{print $1}')
# idra-core's own record holds every step it answered, hostile traffic and all; merged with the
# listener's log, each message is there once
answered=$(grep -o '^idra-core: [0-9]* steps,' "$tmp/run.log" | grep -o '[0-9]*') own=$(statuses "$tmp/own.lcmlog")
"$report" merge "$tmp/merged.lcmlog" "$tmp/own.lcmlog" "$tmp/live.lcmlog" > "$tmp/o"
[ "$own" = "$answered" ] && [ "$(statuses "$tmp/merged.lcmlog")" = "$own" ] && grep -q 'copies of the same messages left out' "$tmp/o" &&
  ok "idra-core --log recorded all $own steps it answered (the listener: $(statuses "$tmp/live.lcmlog")); merged once each" ||
  { bad "own log: $own statuses, $answered answered, merged $(statuses "$tmp/merged.lcmlog")"; cat "$tmp/o"; }

# 4. restart continues from the saved state
cp -r "$tmp/st" "$tmp/st_replay"
"$sim" --scene config/scenes/exp1.ini --session 4 > /dev/null 2>&1 & simpid=$!
"$core" --robot $robot --net $net "${sets[@]}" --state "$tmp/st" --mode run --steps 20 > "$tmp/run2.log" 2>&1
kill $simpid; wait $simpid 2>/dev/null
l1=$(grep -o '([0-9]* steps learned)' "$tmp/run.log" | grep -o '[0-9]*')
l2=$(grep -o '([0-9]* steps learned)' "$tmp/run2.log" | grep -o '[0-9]*')
[ -n "$l2" ] && [ "$l2" -gt "${l1:-0}" ] && ok "restart continues: $l1 -> $l2 steps learned" || { bad "restart ($l1 -> $l2)"; cat "$tmp/run2.log"; }

# 5. kill -9 during saves: the state stays loadable
"$sim" --scene config/scenes/exp1.ini --session 5 > /dev/null 2>&1 & simpid=$!
"$core" --robot $robot --net $net "${sets[@]}" --state "$tmp/st" --mode run --quiet > /dev/null 2>&1 & corepid=$!
sleep 1
for i in $(seq 1 40); do kill -USR1 $corepid 2>/dev/null; sleep 0.0$((RANDOM % 5)); done
kill -9 $corepid; wait $corepid 2>/dev/null
kill $simpid; wait $simpid 2>/dev/null
# replay DIR LOG OUT: LOG replayed from DIR's state into OUT.lcmlog, idra-core's output in OUT.txt, status in $rc
replay() {
  "$core" --robot $robot --net $net "${sets[@]}" --state "$1" --mode run --replay "$2" --out "$3.lcmlog" > "$3.txt" 2>&1
  rc=$?
}
replay "$tmp/st" "$tmp/live.lcmlog" "$tmp/x"
grep -q 'loaded' "$tmp/x.txt" && ok "loadable after kill -9 during saves" || { bad "state after kill -9"; cat "$tmp/x.txt"; }

# 6. replay determinism: the same log from the same state, twice
for k in 1 2; do
  rm -rf "$tmp/r$k" && cp -r "$tmp/st_replay" "$tmp/r$k"
  replay "$tmp/r$k" "$tmp/live.lcmlog" "$tmp/out$k"
  [ $rc -eq 0 ] || { bad "replay $k"; cat "$tmp/out$k.txt"; }
done
n=$(statuses "$tmp/out1.lcmlog")
if [ "$n" -gt 10 ] && cmp -s "$tmp/out1.lcmlog" "$tmp/out2.lcmlog"; then ok "two replays byte-identical ($n steps)"; else bad "replays differ or are empty ($n)"; fi

# 7. a training that cannot succeed stops idra-core (exit 1), naming the module, instead of
#    retrying the same samples forever: experiment 2's fixed camera gives 200 near-identical frames.
"$sim" --scene config/scenes/exp2.ini --session 7 > /dev/null 2>&1 & simpid=$!
timeout 120 "$core" --robot $robot --net config/nets/exp2.ini --set module:im1.train_samples=200 --state "$tmp/tf" \
  --mode train-net > "$tmp/tf.log" 2>&1
rc=$?; kill $simpid; wait $simpid 2>/dev/null
[ $rc -eq 1 ] && grep -q 'training \[module im1\] failed: ' "$tmp/tf.log" && [ ! -e "$tmp/tf/state.bin" ] &&
  ok "failed training: exit 1, $(grep -o 'training \[module im1\] failed: [^(]*' "$tmp/tf.log")" ||
  { bad "failed training (rc $rc)"; tail -5 "$tmp/tf.log"; }

# 8. a refused or missing state.bin falls back to a good state.bin.prev (and keeps it); a failed final save is exit 1
mkdir -p "$tmp/fb" && cp "$tmp/st_replay/state.bin" "$tmp/fb/state.bin.prev" && printf 'not a state file' > "$tmp/fb/state.bin"
replay "$tmp/fb" "$tmp/live.lcmlog" "$tmp/fb_out"
[ $rc -eq 0 ] && grep -q 'falling back to .*state.bin.prev' "$tmp/fb_out.txt" && cmp -s "$tmp/fb/state.bin.prev" "$tmp/st_replay/state.bin" &&
  [ -s "$tmp/fb/state.bin.refused" ] && [ -s "$tmp/fb/state.bin" ] &&
  ok "corrupt state.bin: fell back to .prev, kept both, saved anew" || { bad "fallback from a corrupt state.bin (rc $rc)"; cat "$tmp/fb_out.txt"; }
rm -f "$tmp/fb/state.bin"
replay "$tmp/fb" "$tmp/live.lcmlog" "$tmp/fb_out"
[ $rc -eq 0 ] && grep -q 'falling back to' "$tmp/fb_out.txt" && grep -q 'loaded .*state.bin.prev' "$tmp/fb_out.txt" &&
  ok "missing state.bin: fell back to .prev" || { bad "fallback from a missing state.bin (rc $rc)"; cat "$tmp/fb_out.txt"; }
rm -f "$tmp/fb/state.bin.prev" && mkdir -p "$tmp/fb/state.bin.prev/x"  # the final save cannot keep the previous file
replay "$tmp/fb" "$tmp/live.lcmlog" "$tmp/fb_out"
[ $rc -eq 1 ] && grep -q 'the final save failed' "$tmp/fb_out.txt" && ok "a failed final save exits 1" ||
  { bad "failed final save (rc $rc)"; cat "$tmp/fb_out.txt"; }

# 9. a device as the scene ends at once with the reason
for f in /dev/zero /dev/urandom; do
  timeout 20 "$sim" --scene $f --check > "$tmp/o" 2>&1
  rc=$?
  [ $rc -eq 2 ] && grep -q "more than 1048576 bytes: not a scene file" "$tmp/o" && ok "idra-sim --scene $f: exit 2 at once" ||
    { bad "idra-sim --scene $f (exit $rc)"; head -3 "$tmp/o"; }
done

# 10. one forged step of the running session with seq + 10^9 costs at most one step (it used to make every
#    later message stale)
"$forge" "$tmp/live.lcmlog" "$tmp/forged.lcmlog" IDRA_ 50 1000000000 > "$tmp/o" || { bad "forging a step"; cat "$tmp/o"; }
for k in plain forged; do
  log=$tmp/live.lcmlog; [ $k = forged ] && log=$tmp/forged.lcmlog
  rm -rf "$tmp/f_$k" && cp -r "$tmp/st_replay" "$tmp/f_$k"
  replay "$tmp/f_$k" "$log" "$tmp/f_$k"
  [ $rc -eq 0 ] || { bad "replay of the $k log"; cat "$tmp/f_$k.txt"; }
done
np=$(statuses "$tmp/f_plain.lcmlog") nf=$(statuses "$tmp/f_forged.lcmlog")
[ "$nf" -ge $((np - 1)) ] && grep -q '[1-9][0-9]* beyond the seq window' "$tmp/f_forged.txt" &&
  ok "a forged seq + 10^9 costs at most one step ($np steps, $nf with it; dropped and counted)" ||
  { bad "forged far-future step: $np steps, $nf with it"; tail -3 "$tmp/f_forged.txt"; }

# 11. SIGUSR1 and SIGTERM during net training save the collected samples; a restart resumes where it stopped
#    (SIGTERM used to exit 0 saving nothing, and SIGUSR1 saved a state that restarted at 0 %)
"$sim" --scene "$tmp/train.ini" --session 6 > /dev/null 2>&1 & simpid=$!
tsets=(--set module:im1.train_samples=1500)
"$core" --robot $robot --net $net "${tsets[@]}" --state "$tmp/tr" --mode train-net > "$tmp/tr1.log" 2>&1 & corepid=$!
for _ in $(seq 1 300); do grep -q 'training [2-9]0%' "$tmp/tr1.log" && break; sleep 0.1; done
kill -USR1 $corepid; sleep 0.3
kill -TERM $corepid; wait $corepid; rc=$?
grep -q 'SIGUSR1' "$tmp/tr1.log" && [ $rc -eq 0 ] && grep -q 'saved .*on exit' "$tmp/tr1.log" &&
  ok "SIGUSR1 and SIGTERM during training save ($(stat -c %s "$tmp/tr/state.bin") bytes), exit 0" ||
  { bad "saving during training (rc $rc)"; cat "$tmp/tr1.log"; }
"$core" --robot $robot --net $net "${tsets[@]}" --state "$tmp/tr" --mode train-net > "$tmp/tr2.log" 2>&1
rc=$?; kill $simpid; wait $simpid 2>/dev/null
at=$(grep -o 'net training resumes at [0-9]*%' "$tmp/tr2.log" | grep -o '[0-9]*')
learned=$(grep -o 'loaded .*(\([0-9]*\) steps learned' "$tmp/tr2.log" | grep -o '[0-9]* steps' | awk '{print $1}')
session=$(grep -o '^idra-core: [0-9]* steps,' "$tmp/tr1.log" | grep -o '[0-9]*')
[ $rc -eq 0 ] && [ "${at:-0}" -ge 20 ] && [ "$learned" = "$session" ] && grep -q 'after training' "$tmp/tr2.log" &&
  ok "a restart resumes net training at $at% with the $learned steps it kept, then trains" ||
  { bad "resuming training (rc $rc, at ${at:-none}%, $learned learned, $session answered)"; cat "$tmp/tr2.log"; }

# 12. a trained state is never replaced by a less trained one unless asked (--mode train-net used to
#    retrain over it)
cp "$tmp/st_replay/state.bin" "$tmp/keep.bin"
"$core" --robot $robot --net $net "${sets[@]}" --state "$tmp/st_replay" --mode train-net --replay "$tmp/live.lcmlog" \
  --out "$tmp/o.lcmlog" > "$tmp/o" 2>&1
rc=$?
[ $rc -eq 2 ] && grep -q 'holds a trained network: .*--overwrite-state' "$tmp/o" && cmp -s "$tmp/keep.bin" "$tmp/st_replay/state.bin" &&
  ok "train-net over a trained state refused, state kept: $(tail -1 "$tmp/o")" || { bad "train-net over a trained state (rc $rc)"; cat "$tmp/o"; }
"$core" --robot $robot --net $net "${sets[@]}" --state "$tmp/st_replay" --mode train-net --overwrite-state \
  --replay "$tmp/live.lcmlog" --out "$tmp/o.lcmlog" > "$tmp/o" 2>&1
rc=$?
[ $rc -eq 0 ] && grep -q 'training a new network over' "$tmp/o" && ! cmp -s "$tmp/keep.bin" "$tmp/st_replay/state.bin" &&
  ok "--overwrite-state trains a new network over it" ||
  { bad "--overwrite-state (rc $rc)"; cat "$tmp/o"; }

# 13. --dump-state: the learned state as JSON, every category of the saved state with its weight and fixed flag
"$core" --robot $robot --net $net "${sets[@]}" --dump-state "$tmp/r1" > "$tmp/dump.json" 2> "$tmp/o"
rc=$?
want=$("$build/test/core/lcm_steps" "$tmp/out1.lcmlog" | awk '$1 == "last" && $2 == "im1" {print $3}')
python3 - "$tmp/dump.json" "$want" <<'PY' > "$tmp/check" 2>&1
import json, sys
d = json.load(open(sys.argv[1]))
m = d["modules"][0]
cats = m["categories"]
assert m["name"] == "im1" and m["phase"] == "trained", m
assert len(cats) == int(sys.argv[2]), (len(cats), sys.argv[2])
assert [c["index"] for c in cats] == list(range(len(cats)))
assert all(0 <= c["weight"] <= 1 and c["points"] >= 1 and c["centroid_norm"] > 0 for c in cats)
assert all(c["fixed"] == (c["weight"] == 1) for c in cats)  # a fixed weight is exactly 1
print(f'{len(cats)} categories, {sum(c["fixed"] for c in cats)} fixed, {d["steps"]} steps')
PY
[ $rc -eq 0 ] && [ -n "$want" ] && ok "--dump-state: valid JSON, $(cat "$tmp/check")" || { bad "--dump-state (rc $rc)"; cat "$tmp/o" "$tmp/check"; }

exit $fail
