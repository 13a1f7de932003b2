#!/usr/bin/env bash
# Scale benchmark of a net placed on nodes (issue 16): config/nets/bench_wide.ini
# (the issue's example: 16 layer-1 modules of 1,024 values -> 32 components, 128
# categories; 4 layer-2 modules; one layer-3 module) is trained once in one
# process on a recorded experiment-1 log (scripts/experiment.sh exp1, seed 0,
# 3,000 steps), then the same log is replayed in run mode, from copies of that
# state, by:
#   single   one idra-core (no links)
#   pair     two single processes at once, sharing nothing: what this machine's cores give two
#            processes on this net (the 2-node rows' ceiling; times halved, as it does twice the work)
#   1 node   every part on one node (the node machinery, no peer)
#   2 nodes  9 layer-1 modules + l2a + the phylogenetic module | 7 + l2b, l2c, l2d, l3, gaze
#   4 nodes  4 layer-1 modules and the layer-2 module they feed each, l3 + gaze + phylogenetic on the last
#   2 nodes, camera on n0   the 2 nodes with [net] view_node = n0 (n1 reads no frames: n0 sends it
#            the gray view), node/B only
# each node a separate process, links over udpm in this script's own network
# namespace, once with a message per module and step ([net] link_messages =
# module), once with one per node and step (= node) and once with one per node
# and up to --batch steps (node/B: link_batch = B, default 8). Per run: wall time
# (process start to exit: state loading and the nodes' start handshake
# included), steps/s and speed-up over the single process by wall time and by
# stepping time (first answer to last, idra-core --stats; for nodes the
# slowest node's); per node: CPU time a step (GNU time), link messages and
# bytes a step (idra-core --stats). Every run's commands are checked against the
# single process's (byte for byte). The speed-ups are paired: each repetition's
# run against the same repetition's single process, which ran seconds before it
# (this VM's speed drifts by more than the differences measured), the median
# of those ratios and their range. --quick runs only the single process, the
# ceiling pair and the two 2-node node/B rows, so that many repetitions fit. Writes the
# results as JSON (--out, default BUILD/dist_bench.json) and prints a Markdown table.
# usage: bench/dist_bench.sh [--build DIR] [--out FILE] [--log LOG] [--repeat N (3)] [--batch B (8)] [--quick]
set -euo pipefail
if [ "${IDRA_NETNS:-}" != 1 ]; then
  exec env IDRA_NETNS=1 unshare -rn bash "$0" "$@"
fi
ip link set lo up && ip route add 224.0.0.0/4 dev lo
src=$(cd "$(dirname "$0")/.." && pwd)
build=$src/build out='' log='' repeat=3 batch=8 quick=0
while [ $# -gt 0 ]; do
  case $1 in
    --build) build=$(cd "$2" && pwd); shift 2 ;;
    --out) out=$2; shift 2 ;;
    --log) log=$2; shift 2 ;;
    --repeat) repeat=$2; shift 2 ;;
    --batch) batch=$2; shift 2 ;;
    --quick) quick=1; shift ;;
    *) echo "usage: bench/dist_bench.sh [--build DIR] [--out FILE] [--log LOG] [--repeat N] [--batch B] [--quick]" >&2; exit 2 ;;
  esac
done
out=${out:-$build/dist_bench.json}
core=$build/tools/idra-core/idra-core report=$build/tools/idra-report/idra-report
# the processes' out logs (status and commands, 11 KB a step each) and state copies go to memory when it
# can: two nodes writing them to this VM's disk at once measured 5-10 % slower than to tmpfs
tmp=$(mktemp -d -p "$([ -d /dev/shm ] && [ -w /dev/shm ] && echo /dev/shm || echo "${TMPDIR:-/tmp}")"); trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$tmp"' EXIT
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

l1=(l1a l1b l1c l1d l1e l1f l1g l1h l1i l1j l1k l1l l1m l1n l1o l1p)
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
# the node with the upper layers and the gaze takes fewer layer-1 modules: the parts then cost about the
# same (multiply-adds of the projections and the category distances: 9 x 37 K + 20 K against 7 x 37 K
# + 4 x 20 K), and links go one way, n0 to n1 (l2a reads l1a-l1d, all on n0), so that n0 runs ahead
# and the two pipeline
two=("n0=$(join "${l1[@]:0:9}"),l2a,phylogenetic" "n1=$(join "${l1[@]:9:7}"),l2b,l2c,l2d,l3,gaze")
four=("n0=$(join "${l1[@]:0:4}"),l2a" "n1=$(join "${l1[@]:4:4}"),l2b" "n2=$(join "${l1[@]:8:4}"),l2c"
      "n3=$(join "${l1[@]:12:4}"),l2d,l3,gaze,phylogenetic")
one=("n0=$(join "${l1[@]}"),l2a,l2b,l2c,l2d,l3,gaze,phylogenetic")
# the 2-node placement with the camera on n0 ([net] view_node = n0): n1 gets the gray view (4 KB a step)
# instead of reading and filtering the 58 KB frames
two_views=("${two[@]}")

now() { date +%s.%N; }
: > "$tmp/rows.json"
# whole TAG: one process runs the whole net from its copy of the state $tmp/st.TAG (its files: $tmp/TAG.*)
whole() {
  /usr/bin/time -f '{"user": %U, "sys": %S}' -o "$tmp/$1.time" "$core" --robot "$robot" --net "$net" --mode run \
    --state "$tmp/st.$1" --replay "$log" --out "$tmp/$1.lcmlog" --stats "$tmp/$1.stats" --step-times "$tmp/$1.times" \
    --quiet > "$tmp/$1.txt" 2>&1
}
# single: the reference, one process
single() {
  rm -rf "$tmp/st.single"; cp -r "$tmp/trained" "$tmp/st.single"
  local t0; t0=$(now)
  whole single
  local wall; wall=$(echo "$(now) - $t0" | bc)
  "$report" commands "$tmp/single.lcmlog" > "$tmp/single.cmds"
  python3 - "$tmp" "$wall" "$steps" "$src/bench" >> "$tmp/rows.json" <<'EOF'
import json, sys
tmp, wall, steps = sys.argv[1], float(sys.argv[2]), int(sys.argv[3])
sys.path.insert(0, sys.argv[4])
from dist_rows import cpu_ms_per_step, latency
s = json.load(open(f"{tmp}/single.stats"))
print(json.dumps({"run": "single", "link_messages": "-", "nodes": 1, "wall_s": wall, "stepping_s": s["stepping_s"],
                  "latency_ms": latency([f"{tmp}/single.times"]),
                  "per_node": [{"node": "-", "cpu_ms_per_step": cpu_ms_per_step(f"{tmp}/single.time", steps)}]}))
EOF
}
# pair: the machine's ceiling for two processes, two single processes at once that share nothing
# (each the whole net on its own copy of the state): their work is two runs, so the row's times are
# halved; the speed-up of 2 nodes can at best reach this one's
pair() {
  local t0
  for k in a b; do rm -rf "$tmp/st.pair.$k"; cp -r "$tmp/trained" "$tmp/st.pair.$k"; done
  t0=$(now)
  whole pair.a &
  local first=$!
  whole pair.b
  wait "$first"
  local wall; wall=$(echo "$(now) - $t0" | bc)
  for k in a b; do
    "$report" commands "$tmp/pair.$k.lcmlog" | cmp -s - "$tmp/single.cmds" ||
      { echo "dist_bench: pair: the commands differ from the single process" >&2; exit 1; }
  done
  python3 - "$tmp" "$wall" "$steps" "$src/bench" >> "$tmp/rows.json" <<'EOF'
import json, sys
tmp, wall, steps = sys.argv[1], float(sys.argv[2]), int(sys.argv[3])
sys.path.insert(0, sys.argv[4])
from dist_rows import cpu_ms_per_step
stepping = max(json.load(open(f"{tmp}/pair.{k}.stats"))["stepping_s"] for k in "ab")
per = [{"node": k, "cpu_ms_per_step": cpu_ms_per_step(f"{tmp}/pair.{k}.time", steps)} for k in "ab"]
print(json.dumps({"run": "pair", "link_messages": "-", "nodes": 2, "wall_s": wall / 2, "stepping_s": stepping / 2,
                  "per_node": per}))
EOF
}
# run NAME WIRE [SET...]: the placement in array NAME; WIRE module or node ([net] link_messages), node/B: node
# messages of up to B steps ([net] link_batch = B); each SET a --set of the nodes (net.view_node=n0)
run() {
  local name=$1 messages=$2 wire=(--set "net.link_messages=${2%%/*}")
  [ "${2#*/}" != "$2" ] && wire+=(--set "net.link_batch=${2#*/}")
  local set; for set in "${@:3}"; do wire+=(--set "$set"); done
  declare -n groups=$name
  local place nodes=() pids=() tag=$name.${messages//\//_}
  mapfile -t place < <(place_args "${groups[@]}")
  for g in "${groups[@]}"; do nodes+=("${g%%=*}"); done
  for node in "${nodes[@]}"; do rm -rf "$tmp/st.$tag.$node"; cp -r "$tmp/trained" "$tmp/st.$tag.$node"; done
  local t0; t0=$(now) # the copies of the state are not the run's (the single process's are not either)
  for node in "${nodes[@]}"; do
    /usr/bin/time -f '{"user": %U, "sys": %S}' -o "$tmp/$tag.$node.time" "$core" --robot "$robot" --net "$net" \
      "${place[@]}" "${wire[@]}" --node "$node" --mode run --state "$tmp/st.$tag.$node" \
      --link-url "$url" --replay "$log" --out "$tmp/$tag.$node.lcmlog" --stats "$tmp/$tag.$node.stats" \
      --step-times "$tmp/$tag.$node.times" --quiet \
      > "$tmp/$tag.$node.txt" 2>&1 &
    pids+=($!)
  done
  for pid in "${pids[@]}"; do wait "$pid"; done
  local wall; wall=$(echo "$(now) - $t0" | bc)
  : > "$tmp/$tag.cmds"
  for node in "${nodes[@]}"; do "$report" commands "$tmp/$tag.$node.lcmlog" >> "$tmp/$tag.cmds"; done
  cmp -s "$tmp/single.cmds" "$tmp/$tag.cmds" || { echo "dist_bench: $tag: the commands differ from the single process" >&2; exit 1; }
  python3 - "$tmp" "$tag" "$name" "$messages" "$steps" "$wall" "$src/bench" "${nodes[@]}" >> "$tmp/rows.json" <<'EOF'
import json, sys
tmp, tag, name, messages = sys.argv[1:5]
steps, wall = int(sys.argv[5]), float(sys.argv[6])
sys.path.insert(0, sys.argv[7])
from dist_rows import cpu_ms_per_step, latency
per = []
for node in sys.argv[8:]:
    s = json.load(open(f"{tmp}/{tag}.{node}.stats"))
    per.append({"node": node, "cpu_ms_per_step": cpu_ms_per_step(f"{tmp}/{tag}.{node}.time", steps),
                "links_sent_per_step": s["links_sent"] / steps, "link_bytes_sent_per_step": s["link_bytes_sent"] / steps,
                "link_bytes_received_per_step": s["link_bytes_received"] / steps, "dropped": s["links_malformed"] +
                s["links_stale"] + s["links_ahead"] + s["links_foreign"], "link_timeouts": s["link_timeouts"],
                "stepping_s": s["stepping_s"]})
# the nodes step together: the net's stepping time is the slowest node's
print(json.dumps({"run": name, "link_messages": messages, "nodes": len(per), "wall_s": wall,
                  "stepping_s": max(p["stepping_s"] for p in per),
                  "latency_ms": latency([f"{tmp}/{tag}.{node}.times" for node in sys.argv[8:]]), "per_node": per}))
EOF
}
# interleaved repetitions: the machine's drift touches every configuration alike
for rep in $(seq 1 "$repeat"); do
  single
  pair
  if [ "$quick" = 1 ]; then # the two 2-node rows in turn first: neither is always the nearer to the single run
    if [ $((rep % 2)) = 1 ]; then run two "node/$batch"; run two_views "node/$batch" net.view_node=n0
    else run two_views "node/$batch" net.view_node=n0; run two "node/$batch"; fi
    continue
  fi
  for messages in module node node/$batch; do
    for name in one two four; do run "$name" "$messages"; done
  done
  run two_views "node/$batch" net.view_node=n0
done
python3 - "$tmp/rows.json" "$out" "$net" "$steps" "$repeat" "$(nproc) cores, $(uname -m), load average $(cut -d' ' -f1-3 /proc/loadavg)" <<'EOF'
import json, statistics, sys
rows_path, out, net, steps, repeat, machine = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4]), int(sys.argv[5]), sys.argv[6]
rows = [json.loads(l) for l in open(rows_path)]
med = statistics.median
keys = []
for r in rows:
    k = (r["run"], r["link_messages"])
    if k not in keys: keys.append(k)
runs = []
for k in keys:
    rs = [r for r in rows if (r["run"], r["link_messages"]) == k]
    per = []
    for i, p in enumerate(rs[0]["per_node"]):
        q = {key: med([r["per_node"][i][key] for r in rs]) for key in p if key != "node"}
        q["node"] = p["node"]
        per.append(q)
    lat = {q: med([r["latency_ms"][q] for r in rs]) for q in ("median", "p99")} if "latency_ms" in rs[0] else None
    runs.append({"run": k[0], "link_messages": k[1], "nodes": rs[0]["nodes"], "latency_ms": lat,
                 "wall_s": med([r["wall_s"] for r in rs]),
                 "stepping_s": med([r["stepping_s"] for r in rs]), "per_node": per, "repeats": len(rs), "rows": rs})
# a repetition's rows ran within a minute of each other: each run's speed-up is against its own
# repetition's single process (the i-th row of a run is repetition i's), then the median of those
singles = runs[0]["rows"]
for r in runs:
    r["steps_per_s"] = steps / r["wall_s"]
    r["steps_per_s_stepping"] = steps / r["stepping_s"]
    for key, field in (("speedup", "wall_s"), ("speedup_stepping", "stepping_s")):
        ratios = [s[field] / x[field] for s, x in zip(singles, r["rows"])]
        r[key], r[key + "_range"], r[key + "_each"] = med(ratios), [min(ratios), max(ratios)], ratios
    del r["rows"]
json.dump({"net": net, "steps": steps, "repeat": repeat, "runs": runs, "machine": machine}, open(out, "w"), indent=1)
names = {"single": "single process", "pair": "2 single processes at once (ceiling)", "one": "1 node", "two": "2 nodes",
         "four": "4 nodes", "two_views": "2 nodes, camera on n0 (view_node)"}
print("| run | link messages | nodes | wall s | steps/s (wall) | speed-up (wall; range) | steps/s (stepping) | speed-up (stepping; range) "
      "| latency ms (median / p99) | CPU ms/step per node | link msgs/step per node (sent) "
      "| link bytes/step per node (sent / received) |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
for r in runs:
    p = r["per_node"]
    links = lambda f: "; ".join(f(x) for x in p) if "links_sent_per_step" in p[0] else "-"
    lat = "%.2f / %.2f" % (r["latency_ms"]["median"], r["latency_ms"]["p99"]) if r["latency_ms"] else "-"
    span = lambda key: "%.2f (%.2f-%.2f)" % (r[key], *r[key + "_range"]) if r["run"] != "single" else "1.00"
    print("| %s | %s | %d | %.2f | %.0f | %s | %.0f | %s | %s | %s | %s | %s |" % (
        names[r["run"]], r["link_messages"], r["nodes"], r["wall_s"], r["steps_per_s"], span("speedup"),
        r["steps_per_s_stepping"], span("speedup_stepping"), lat, "; ".join("%.3f" % x["cpu_ms_per_step"] for x in p),
        links(lambda x: "%.1f" % x["links_sent_per_step"]),
        links(lambda x: "%.0f / %.0f" % (x["link_bytes_sent_per_step"], x["link_bytes_received_per_step"]))))
print("(medians of %d interleaved repetitions; speed-ups: the median of each repetition's ratio to its own single process, "
      "and their range; %d steps; every run's commands equal the single process's; the ceiling row "
      "is two whole runs at once, its times halved; %s; results in %s)" % (repeat, steps, machine, out))
EOF
