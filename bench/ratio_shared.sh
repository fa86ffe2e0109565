#!/usr/bin/env bash
# podia against the Odeint peer with both sharing ONE core at the same time (the method of
# ab_shared.sh, applied to two benchmarks of one binary): one process runs podia's N = 10 kernels,
# a second the peer, both pinned to CORE and time-sliced by the scheduler, so they see the same
# host state. Rates are instance-steps per CPU second of each process. Prints, per podia
# benchmark, its speed over the peer in each round, their geometric mean and standard error.
#   bench/ratio_shared.sh [BINARY, default build/bench/podia_bench] [ROUNDS, default 4] [CORE, default 0]
set -euo pipefail
bin=${1:-build/bench/podia_bench} rounds=${2:-4} core=${3:-0}
podia='BM_Lanes(StepEnd)?<(double|float),avx512>/10/real_time(/threads:1)?$'
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
run() {  # filter min_time -> "name steps_per_cpu_second" lines
  taskset -c "$core" "$bin" --benchmark_filter="$1" --benchmark_min_time="$2" --benchmark_format=json 2>/dev/null |
    python3 -c 'import json, sys
text = sys.stdin.read()
for b in json.loads(text[text.index("{"):])["benchmarks"]:
    # inst_steps/s is per real second; times are per iteration: rescale to CPU time
    print(b["name"], b["inst_steps/s"] * b["real_time"] / b["cpu_time"])'
}
for ((r = 0; r < rounds; ++r)); do
  run "$podia" 1.0 >"$tmp/podia" &
  run 'BM_Odeint/10/' 4.0 >"$tmp/peer" &  # as long as the four podia benchmarks together
  wait
  peer=$(awk '{print $2}' "$tmp/peer")
  awk -v p="$peer" '{print $1, $2 / p}' "$tmp/podia" >>"$tmp/ratios"
done
python3 - "$tmp/ratios" <<'PY'
import math, statistics, sys
rounds = {}
for line in open(sys.argv[1]):
    name, x = line.split()
    rounds.setdefault(name, []).append(float(x))
for name, r in rounds.items():
    logs = [math.log(x) for x in r]
    spread = statistics.stdev(logs) / math.sqrt(len(logs)) if len(logs) > 1 else float("nan")
    print(f"{name} / BM_Odeint/10: {math.exp(statistics.fmean(logs)):.2f}x +- {spread:.3f}  rounds " +
          " ".join(f"{x:.2f}" for x in r))
PY
