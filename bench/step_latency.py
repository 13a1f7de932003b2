"""A step's latency across a net: from the first process's start of the step
to the last process's answer of it (idra-core --step-times: CLOCK_MONOTONIC ns,
one clock for every process of a host). Used by bench/dist_bench.sh."""
import statistics


def latency(paths):
    """Median and 99th percentile in ms over the seqs every file answered."""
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
