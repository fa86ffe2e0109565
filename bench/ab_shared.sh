#!/usr/bin/env bash
# A/B of two podia_bench binaries that shares the host's state at a finer grain than
# ab_paired.sh: both run at the same time on ONE core, time-sliced by the scheduler, and each
# benchmark is read at its CPU time per iteration (what the process got of the core), so the
# host's drifts and the cores' differences fall on both alike. Prints, per benchmark, the
# speed of NEW over OLD for each round, their geometric mean and its standard error.
# A/A runs (the same binary twice) read 0.998 to 1.011 here: read 1-2% as no difference.
#   bench/ab_shared.sh OLD_BINARY NEW_BINARY 'BENCHMARK_FILTER' [ROUNDS, default 4] [CORE, default 0]
set -euo pipefail
old=$1 new=$2 filter=$3 rounds=${4:-4} core=${5:-0}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
run() {  # binary -> "name cpu_time" lines
  taskset -c "$core" "$1" --benchmark_filter="$filter" --benchmark_min_time=1.0 --benchmark_format=json 2>/dev/null |
    python3 -c 'import json, sys
text = sys.stdin.read()
for b in json.loads(text[text.index("{"):])["benchmarks"]: print(b["name"], b["cpu_time"])'
}
for ((r = 0; r < rounds; ++r)); do
  run "$old" >"$tmp/old" &
  run "$new" >"$tmp/new" &
  wait
  paste -d' ' "$tmp/old" "$tmp/new" >>"$tmp/pairs"
done
python3 - "$tmp/pairs" <<'PY'
import math, statistics, sys
rounds = {}
for line in open(sys.argv[1]):
    name, old_cpu, _, new_cpu = line.split()
    rounds.setdefault(name, []).append(float(old_cpu) / float(new_cpu))  # speed of new over old
for name, r in rounds.items():
    logs = [math.log(x) for x in r]
    spread = statistics.stdev(logs) / math.sqrt(len(logs)) if len(logs) > 1 else float("nan")
    print(f"{name}: new/old {math.exp(statistics.fmean(logs)):.3f} +- {spread:.3f}  rounds " +
          " ".join(f"{x:.3f}" for x in r))
PY
