"""The figures of a row of bench/dist_bench.sh from a process's files."""
import json
import statistics


def cpu_ms_per_step(time_path, steps):
    """CPU ms a step from GNU time's {"user", "sys"}."""
    t = json.load(open(time_path))
    return (t["user"] + t["sys"]) * 1000 / steps


def latency(paths):
    """A step's span across a net, from the first process's start of it to the
    last process's answer (idra-core --step-times: CLOCK_MONOTONIC ns, one clock
    for every process of a host): median and 99th percentile in ms over the
    seqs every file answered."""
    began, answered, seen = {}, {}, None
    for path in paths:
        mine = set()
        for line in open(path):
            seq, b, a = (int(x) for x in line.split())
            began[seq] = min(began.get(seq, b), b)
            answered[seq] = max(answered.get(seq, a), a)
            mine.add(seq)
        seen = mine if seen is None else seen & mine
    spans = sorted((answered[q] - began[q]) / 1e6 for q in seen)
    if not spans:
        return {"median": 0.0, "p99": 0.0}
    return {"median": statistics.median(spans), "p99": spans[min(len(spans) - 1, int(0.99 * len(spans)))]}
