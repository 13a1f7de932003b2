#!/usr/bin/env bash
# Scale benchmark of a net placed on nodes (issue 16): config/nets/bench_wide.ini
# (12 layer-1 modules of 1,024 values -> 32 components, 128 categories; 3
# layer-2 modules; one layer-3 module) is trained once in one process on a
# recorded experiment-1 log (scripts/experiment.sh exp1, seed 0, 3,000 steps),
# then the same log is replayed in run mode, from copies of that state, by:
#   single   one idra-core (no links)
#   1 node   every part on one node (the node machinery, no peer)
#   2 nodes  6 layer-1 modules + l2a + the phylogenetic module | 6 + l2b, l2c, l3, gaze
#   4 nodes  3 layer-1 modules each, l2a..l2c on the first three, l3 + gaze + phylogenetic on the last
# each node a separate process, links over udpm in this script's own network
# namespace. Per run: wall time, steps/s and the speed-up over the single
# process; per node: CPU time a step (GNU time), link messages and bytes a
# step (idra-core --stats). Every run's commands are checked against the
# single process's (byte for byte). Writes the results as JSON (--out, default
# BUILD/dist_bench.json) and prints a Markdown table.
# usage: bench/dist_bench.sh [--build DIR] [--out FILE] [--log LOG]
set -euo pipefail
if [ "${IDRA_NETNS:-}" != 1 ]; then
  exec env IDRA_NETNS=1 unshare -rn bash "$0" "$@"
fi
ip link set lo up && ip route add 224.0.0.0/4 dev lo
src=$(cd "$(dirname "$0")/.." && pwd)
build=$src/build out='' log=''
while [ $# -gt 0 ]; do
  case $1 in
    --build) build=$(cd "$2" && pwd); shift 2 ;;
    --out) out=$2; shift 2 ;;
    --log) log=$2; shift 2 ;;
    *) echo "usage: bench/dist_bench.sh [--build DIR] [--out FILE] [--log LOG]" >&2; exit 2 ;;
  esac
done
out=${out:-$build/dist_bench.json}
core=$build/tools/idra-core/idra-core report=$build/tools/idra-report/idra-report
tmp=$(mktemp -d); trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$tmp"' EXIT
cd "$src"
robot=config/robots/nao_sim.ini net=config/nets/bench_wide.ini
url='udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304'
if [ -z "$log" ]; then
  scripts/experiment.sh exp1 --seed 0 --no-figures --build "$build" --out "$tmp/e1" > "$tmp/e1.txt" 2>&1 ||
    { cat "$tmp/e1.txt"; exit 1; }
  log=$tmp/e1/seed0/run.lcmlog
fi
steps=$("$report" count "$log" IDRA_CAMERA | awk '{print $1}')
"$core" --robot "$robot" --net "$net" --replay "$log" --out "$tmp/train.lcmlog" --state "$tmp/trained" --mode train-net \
  --quiet > "$tmp/train.txt" 2>&1 || { cat "$tmp/train.txt"; exit 1; }

l1=(l1a l1b l1c l1d l1e l1f l1g l1h l1i l1j l1k l1l)
# placement NAME GROUP...: a GROUP is node=part,part (parts: module names, phylogenetic, gaze)
place_args() {
  for group in "$@"; do
    local node=${group%%=*}
    IFS=, read -ra parts <<< "${group#*=}"
    for p in "${parts[@]}"; do
      case $p in
        phylogenetic) printf "%s\n" --set "phylogenetic.node=$node" ;;
        gaze) printf "%s\n" --set "behavior:gaze.node=$node" ;;
        *) printf "%s\n" --set "module:$p.node=$node" ;;
      esac
    done
  done
}
join() { local IFS=,; echo "$*"; }
two=("n0=$(join "${l1[@]:0:6}"),l2a,phylogenetic" "n1=$(join "${l1[@]:6:6}"),l2b,l2c,l3,gaze")
four=("n0=$(join "${l1[@]:0:3}"),l2a" "n1=$(join "${l1[@]:3:3}"),l2b" "n2=$(join "${l1[@]:6:3}"),l2c"
      "n3=$(join "${l1[@]:9:3}"),l3,gaze,phylogenetic")
one=("n0=$(join "${l1[@]}"),l2a,l2b,l2c,l3,gaze,phylogenetic")

now() { date +%s.%N; }
# the single process
cp -r "$tmp/trained" "$tmp/st.single"
t0=$(now)
/usr/bin/time -f '{"user": %U, "sys": %S}' -o "$tmp/single.time" "$core" --robot "$robot" --net "$net" --mode run \
  --state "$tmp/st.single" --replay "$log" --out "$tmp/single.lcmlog" --quiet > "$tmp/single.txt" 2>&1
single_wall=$(echo "$(now) - $t0" | bc)
"$report" commands "$tmp/single.lcmlog" > "$tmp/single.cmds"

runs_json=""
table="| run | nodes | wall s | steps/s | speed-up | CPU ms/step per node | link msgs/step per node (sent) | link bytes/step per node (sent / received) |
|---|---|---|---|---|---|---|---|"
single_rate=$(echo "$steps / $single_wall" | bc -l)
single_cpu=$(python3 -c "import json; t=json.load(open('$tmp/single.time')); print((t['user']+t['sys'])*1000/$steps)")
table+=$'\n'"| single process | 1 | $(printf %.2f "$single_wall") | $(printf %.0f "$single_rate") | 1.00 | $(printf %.3f "$single_cpu") | - | - |"
for name in one two four; do
  declare -n groups=$name
  mapfile -t place < <(place_args "${groups[@]}")
  nodes=()
  for g in "${groups[@]}"; do nodes+=("${g%%=*}"); done
  pids=()
  t0=$(now)
  for node in "${nodes[@]}"; do
    cp -r "$tmp/trained" "$tmp/st.$name.$node"
    /usr/bin/time -f '{"user": %U, "sys": %S}' -o "$tmp/$name.$node.time" "$core" --robot "$robot" --net "$net" \
      "${place[@]}" --node "$node" --mode run --state "$tmp/st.$name.$node" --link-url "$url" --replay "$log" \
      --out "$tmp/$name.$node.lcmlog" --stats "$tmp/$name.$node.stats" --quiet > "$tmp/$name.$node.txt" 2>&1 &
    pids+=($!)
  done
  for pid in "${pids[@]}"; do wait "$pid"; done
  wall=$(echo "$(now) - $t0" | bc)
  : > "$tmp/$name.cmds"
  for node in "${nodes[@]}"; do "$report" commands "$tmp/$name.$node.lcmlog" >> "$tmp/$name.cmds"; done
  cmp -s "$tmp/single.cmds" "$tmp/$name.cmds" || { echo "dist_bench: $name: the commands differ from the single process" >&2; exit 1; }
  row=$(python3 - "$tmp" "$name" "$steps" "$wall" "$single_wall" "${nodes[@]}" <<'EOF'
import json, sys
tmp, name, steps, wall, single = sys.argv[1], sys.argv[2], int(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5])
per = []
for node in sys.argv[6:]:
    t = json.load(open(f"{tmp}/{name}.{node}.time"))
    s = json.load(open(f"{tmp}/{name}.{node}.stats"))
    per.append({"node": node, "cpu_ms_per_step": (t["user"] + t["sys"]) * 1000 / steps,
                "links_sent_per_step": s["links_sent"] / steps, "link_bytes_sent_per_step": s["link_bytes_sent"] / steps,
                "link_bytes_received_per_step": s["link_bytes_received"] / steps, "dropped": s["links_malformed"] +
                s["links_stale"] + s["links_ahead"] + s["links_foreign"], "link_timeouts": s["link_timeouts"]})
print(json.dumps({"run": name, "nodes": len(per), "wall_s": wall, "steps_per_s": steps / wall,
                  "speedup": single / wall, "per_node": per}))
EOF
)
  runs_json+="${runs_json:+,}$row"
  table+=$'\n'$(python3 -c "
import json, sys
r = json.loads(sys.argv[1])
p = r['per_node']
print('| %s | %d | %.2f | %.0f | %.2f | %s | %s | %s |' % ({'one': '1 node', 'two': '2 nodes', 'four': '4 nodes'}[r['run']],
      r['nodes'], r['wall_s'], r['steps_per_s'], r['speedup'], '; '.join('%.3f' % x['cpu_ms_per_step'] for x in p),
      '; '.join('%.1f' % x['links_sent_per_step'] for x in p),
      '; '.join('%.0f / %.0f' % (x['link_bytes_sent_per_step'], x['link_bytes_received_per_step']) for x in p)))" "$row")
done
cat > "$out" <<EOF
{"net": "$net", "steps": $steps, "single": {"wall_s": $single_wall, "steps_per_s": $single_rate, "cpu_ms_per_step": $single_cpu},
 "runs": [$runs_json],
 "machine": "$(nproc) cores, $(uname -m), load average $(cut -d' ' -f1-3 /proc/loadavg)"}
EOF
echo "$table"
echo "(steps: $steps; every run's commands equal the single process's; results in $out)"
