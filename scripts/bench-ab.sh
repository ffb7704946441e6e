#!/usr/bin/env bash
# Compares two builds of one benchmark program on this machine, whose speed
# drifts by 2x between runs: the two binaries run in turn, ROUNDS times
# each, and the summary gives each counter's median over the rounds and the
# ratio new / old. Usage:
#   bash scripts/bench-ab.sh OLD_BINARY NEW_BINARY [ROUNDS] [FILTER] [COUNTERS]
# e.g. bash scripts/bench-ab.sh /tmp/old/lights_bench build/bench/lights_bench 6 \
#        BM_PoolFootage median_ms,p90_ms,worst_ms
# A binary is frozen by copying it (the libraries are linked in statically).
# Raw lines go to stdout with the summary after them.
set -euo pipefail
old=$1 new=$2 rounds=${3:-6} filter=${4:-BM_PoolFootage} counters=${5:-median_ms,p90_ms,worst_ms}
export DOCKBENCH_SHARED_DATA="${DOCKBENCH_SHARED_DATA:-$(cd "$(dirname "$0")/../.." && pwd)/shared/data}"
raw=$(mktemp)
json=$(mktemp)
trap 'rm -f "$raw" "$json"' EXIT
for ((i = 1; i <= rounds; i++)); do
  for side in old new; do
    bin=$old
    [ "$side" = new ] && bin=$new
    # Through a file: bench programs with a reporter of their own keep stdout.
    "$bin" --benchmark_filter="$filter" --benchmark_out_format=json \
      --benchmark_out="$json" > /dev/null 2>&1
    python3 -c '
import json, sys
side, rnd, counters = sys.argv[1], sys.argv[2], sys.argv[3].split(",")
for b in json.load(open(sys.argv[4]))["benchmarks"]:
    values = [str(b["real_time"] if c == "time" else b.get(c, "-")) for c in counters]
    print(side, rnd, b["name"], *values)
' "$side" "$i" "$counters" "$json" | tee -a "$raw"
  done
done
python3 - "$raw" "$counters" <<'PY'
import sys, statistics
rows = [l.split() for l in open(sys.argv[1])]
counters = sys.argv[2].split(",")
names = sorted({r[2] for r in rows})
print("\nmedian over the rounds (old -> new, ratio new / old):")
for n in names:
    parts = []
    for k, c in enumerate(counters):
        med = {}
        for side in ("old", "new"):
            v = [float(r[3 + k]) for r in rows
                 if r[2] == n and r[0] == side and r[3 + k] != "-"]
            med[side] = statistics.median(v) if v else float("nan")
        if med["old"] == med["old"]:  # not NaN: the benchmark has this counter
            parts.append("%s %.3g -> %.3g (%.2f)"
                         % (c, med["old"], med["new"], med["new"] / med["old"]))
    print(" ", n + ":", "; ".join(parts))
PY
