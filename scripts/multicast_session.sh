#!/usr/bin/env bash
# Runs one session the multi-process way: idra-sim --lockstep and idra-core
# over udpm (ttl=0), with the arguments idra-run takes, so that one session
# can run through either path:
#   scripts/multicast_session.sh BUILD --scene S --robot R --net N [--set K=V]... [--seed S]
#       [--state DIR] [--mode M] [--steps N] [--session ID] [--log OUT.lcmlog]
#       [--log-channels REGEX] [--snapshot DIR --snapshot-every K] [--quiet]
# Run it inside a private network namespace (env IDRA_NETNS=1 unshare -rn ...:
# it then brings up lo with a multicast route); outside one, ttl=0 keeps the
# packets on this host. Exit status is idra-core's.
# With --log each process records what it received and sent (--log of
# idra-sim and idra-core: no listener on the network that could miss a
# message) and idra-report merge joins the two logs into OUT.lcmlog.
set -eu
. "$(dirname "$0")/lib/common.sh"
build=$1
shift
sim_args=() core_args=() log="" chan='.*' steps=""
while [ $# -gt 0 ]; do
  case $1 in
    --scene | --session | --snapshot | --snapshot-every) sim_args+=("$1" "$2"); shift ;;
    --robot | --net | --set | --seed | --state | --mode) core_args+=("$1" "$2"); shift ;;
    --steps) steps=$2; core_args+=("$1" "$2"); shift ;;
    --quiet) core_args+=("$1") ;;
    --log) log=$2; shift ;;
    --log-channels) chan=$2; shift ;;
    *) echo "multicast_session.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done
url='udpm://239.255.76.67:7667?ttl=0'
if [ "${IDRA_NETNS:-}" = 1 ]; then ip link set lo up; ip route add 224.0.0.0/4 dev lo; fi
core_log=() sim_log=()
if [ -n "$log" ]; then
  core_log=(--log "$log.core" --log-channels "$chan")
  sim_log=(--log "$log.sim" --log-channels "$chan")
fi
"$build/tools/idra-core/idra-core" "${core_args[@]}" ${core_log[@]+"${core_log[@]}"} --lcm-url "$url" &
corepid=$!
# idra-sim republishes step 0 until idra-core answers; with --steps it publishes the step after the last one too
"$build/sim/idra-sim" --lockstep --lcm-url "$url" ${steps:+--steps $((steps + 1))} "${sim_args[@]}" ${sim_log[@]+"${sim_log[@]}"} &
simpid=$!
rc=0
wait $corepid || rc=$?
kill $simpid 2>/dev/null || true
wait $simpid 2>/dev/null || true
if [ -n "$log" ]; then
  "$build/tools/idra-report/idra-report" merge "$log" "$log.core" "$log.sim" > /dev/null || rc=1
  rm -f "$log.core" "$log.sim"
fi
exit $rc
