#!/bin/sh
# End to end over real udpm LCM inside a private network namespace (no
# packet can leave it): idra-sim in lockstep with a scripted controller,
# twice; both runs must give the same sensor digest, the sim must drop the
# controller's malformed message and its stale command.
# Usage: e2e_test.sh IDRA_SIM CONTROLLER SCENE
set -eu
sim=$1 ctl=$2 scene=$3
exec unshare -rn sh -c '
  set -eu
  ip link set lo up
  ip route add 224.0.0.0/4 dev lo
  url="udpm://239.255.76.67:7667?ttl=0"
  steps=30
  for run in 1 2; do
    log=$(mktemp)
    "$1" --scene "$3" --lcm-url "$url" --steps $steps --session 7 --timeout-ms 200 2>"$log" &
    pid=$!
    out=$("$2" "$url" $steps) || { echo "controller failed: $out"; cat "$log"; exit 1; }
    wait $pid || { echo "idra-sim failed"; cat "$log"; exit 1; }
    echo "run $run: $out; $(cat "$log")"
    grep -q "1 dropped (malformed), 1 stale, 0 refused" "$log" || { echo "expected 1 dropped, 1 stale"; exit 1; }
    eval "digest$run=\"\${out##*digest }\""
    rm -f "$log"
  done
  [ "$digest1" = "$digest2" ] || { echo "runs differ: $digest1 vs $digest2"; exit 1; }
  echo "identical sensor payloads over two runs"
' sh "$sim" "$ctl" "$scene"
