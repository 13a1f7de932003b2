#!/usr/bin/env bash
# Soak: idra-sim --lockstep and idra-core (experiment 2, auto: net training,
# motor training, run) over udpm in a private network namespace for STEPS
# steps, saving every 1,000 steps, SIGUSR1 every 2 s and one simulator
# restart half-way. Samples idra-core's RSS and open file descriptors with
# the steps done into soak.csv and reports steps/s. Passes when every step
# was learned once (idra-core's own log: no duplicate, no gap, STEPS
# statuses, and the saved state holds STEPS steps), the fd count after
# WARMUP steps is constant and RSS after WARMUP grows at most 1 MB per
# 100,000 steps (1 MB at least, for short runs).
# usage: soak_test.sh BUILD SRC [STEPS [WARMUP [OUT]]] (default 200000 10000; OUT keeps soak.csv)
#   the short variant (suite soak_short, in scripts/test.sh): STEPS 10000, WARMUP 4000, smaller trainings
set -u
if [ "${IDRA_NETNS:-}" != 1 ]; then
  exec env IDRA_NETNS=1 unshare -rn bash "$0" "$@"
fi
ip link set lo up && ip route add 224.0.0.0/4 dev lo || { echo "no multicast route in the namespace"; exit 1; }
build=$(cd "$1" && pwd) src=$(cd "$2" && pwd) steps=${3:-200000} warmup=${4:-10000} keep=${5:-}
core=$build/tools/idra-core/idra-core sim=$build/sim/idra-sim counter=$build/test/core/lcm_steps
report=$build/tools/idra-report/idra-report
tmp=$(mktemp -d); trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$tmp"' EXIT
cd "$src"
url='udpm://239.255.76.67:7667?ttl=0'
args=(--robot config/robots/nao_sim.ini --net config/nets/exp2.ini --seed 0 --set net.save_every=1000)
if [ "$steps" -lt 50000 ]; then # the short variant reaches the run within its steps
  args+=(--set module:im1.train_samples=600 --set module:im2.train_samples=200 --set module:im3.train_samples=400
    --set behavior:right_arm.train_samples=300)
fi
fail=0
# open_fds PID: the fewest of three looks 50 ms apart, so that a save's
# short-lived file (SIGUSR1, save_every) is not counted as a leak
open_fds() {
  local n best=
  for _ in 1 2 3; do
    n=$(ls /proc/$1/fd 2>/dev/null | wc -l)
    [ -z "$best" ] || [ "$n" -lt "$best" ] && best=$n
    sleep 0.05
  done
  echo "$best"
}
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fail=1; }

"$core" "${args[@]}" --state "$tmp/st" --steps "$steps" --lcm-url "$url" --log "$tmp/core.lcmlog" \
  --log-channels IDRA_STATUS > "$tmp/core.txt" 2>&1 & corepid=$!
"$sim" --scene config/scenes/exp2.ini --session 1 --timeout-ms 200 --lcm-url "$url" > "$tmp/sim1.txt" 2>&1 & simpid=$!
echo "seconds,steps,rss_kb,fds" > "$tmp/soak.csv"
t0=$EPOCHREALTIME restarted=0 tick=0
every=$((steps < 50000 ? 1 : 5)) # samples every 2 s on short runs, every 10 s on long ones
while kill -0 $corepid 2>/dev/null; do
  sleep 2
  kill -USR1 $corepid 2>/dev/null || break
  sleep 0.2 # the save SIGUSR1 asked for
  tick=$((tick + 1))
  [ $((tick % every)) = 0 ] || continue
  done_steps=$("$report" count "$tmp/core.lcmlog" IDRA_STATUS 2>/dev/null | awk '{print $1}')
  rss=$(awk '/^VmRSS/ {print $2}' /proc/$corepid/status 2>/dev/null) fds=$(open_fds $corepid)
  [ -n "$rss" ] || break
  echo "$(awk -v a="$t0" -v b="$EPOCHREALTIME" 'BEGIN{printf "%.1f", b - a}'),${done_steps:-0},$rss,$fds" >> "$tmp/soak.csv"
  if [ $restarted = 0 ] && [ "${done_steps:-0}" -ge $((steps / 2)) ]; then
    kill $simpid; wait $simpid 2>/dev/null
    "$sim" --scene config/scenes/exp2.ini --session 2 --timeout-ms 200 --lcm-url "$url" > "$tmp/sim2.txt" 2>&1 & simpid=$!
    restarted=1
  fi
done
wait $corepid; rc=$?
t1=$EPOCHREALTIME
kill $simpid 2>/dev/null; wait $simpid 2>/dev/null
[ -n "$keep" ] && mkdir -p "$keep" && cp "$tmp/soak.csv" "$tmp/core.txt" "$keep/"
[ $rc -eq 0 ] || { bad "idra-core exit $rc"; tail -5 "$tmp/core.txt"; exit 1; }
[ $restarted = 1 ] && grep -q 'new robot session 2' "$tmp/core.txt" && ok "one simulator restart, a new session" ||
  bad "no simulator restart"
saves=$(grep -c 'state saved' "$tmp/core.txt")
read -r _ n _ distinct _ dups _ gaps _ sessions < <("$counter" "$tmp/core.lcmlog")
[ "$n" = "$steps" ] && [ "$dups" = 0 ] && [ "$gaps" = 0 ] &&
  ok "$steps steps learned once each over $sessions sessions (no duplicate, no gap), $saves saves" ||
  bad "steps: $n statuses for $steps, $dups duplicates, $gaps gaps"
"$core" "${args[@]}" --state "$tmp/st" --mode run --replay "$tmp/core.lcmlog" --out "$tmp/none.lcmlog" > "$tmp/load.txt" 2>&1
kept=$(grep -o '([0-9]* steps learned' "$tmp/load.txt" | grep -o '[0-9]*')
[ "$kept" = "$steps" ] && ok "the saved state holds the $kept steps" || { bad "saved state: ${kept:-no} steps"; cat "$tmp/load.txt"; }
awk -F, -v warm="$warmup" -v rate="$(awk -v n="$steps" -v a="$t0" -v b="$t1" 'BEGIN{print n / (b - a)}')" '
  NR > 1 && $2 >= warm { if (!n++) { s0 = $2; r0 = $3; fmin = $4; fmax = $4 } s1 = $2; r1 = $3; if ($4 < fmin) fmin = $4; if ($4 > fmax) fmax = $4 }
  END {
    if (n < 2) { print "FAIL: fewer than two samples after the warm-up"; exit 1 }
    allowed = 1024 * ((s1 - s0) / 100000 > 1 ? (s1 - s0) / 100000 : 1)
    printf "%s: RSS %d -> %d kB from step %d to %d (%+d kB; %.0f kB per 100,000 steps; allowed %d kB)\n",
      r1 - r0 <= allowed ? "ok" : "FAIL", r0, r1, s0, s1, r1 - r0, (r1 - r0) * 100000 / (s1 - s0), allowed
    printf "%s: open file descriptors %d..%d after the warm-up\n", fmin == fmax ? "ok" : "FAIL", fmin, fmax
    printf "info: %.0f steps/s over the whole run, %d samples\n", rate, n
    exit !(r1 - r0 <= allowed && fmin == fmax)
  }' "$tmp/soak.csv" || fail=1
exit $fail
