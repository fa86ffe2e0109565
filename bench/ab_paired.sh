#!/usr/bin/env bash
# Paired A/B of two podia_bench binaries on this 2-core machine: both run at the same time,
# one on each core, then swapped, so that each pair shares the host's state (it drifts between
# a fast and a slow state within minutes). Prints, per benchmark, new / old for every pair,
# their median, and the median over swapped pairs (robust to the two cores differing), with
# their geometric mean and its standard error. When the cores differ by 20% or more the pairs
# swing widely: bench/ab_shared.sh (both on one core) is then the steadier comparison.
#   bench/ab_paired.sh OLD_BINARY NEW_BINARY 'BENCHMARK_FILTER' [ROUNDS, default 3]
set -euo pipefail
old=$1 new=$2 filter=$3 rounds=${4:-3}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
run() {  # core binary -> "name rate" lines
  taskset -c "$1" "$2" --benchmark_filter="$filter" --benchmark_min_time=0.5 2>/dev/null |
    awk '/^BM_/ { for (i = 1; i <= NF; i++) if ($i ~ /^inst_steps\/s=/) { sub(/inst_steps\/s=/, "", $i); print $1, $i } }'
}
for ((r = 0; r < rounds; ++r)); do
  for cores in "0 1" "1 0"; do
    set -- $cores
    run "$1" "$old" >"$tmp/old" &
    run "$2" "$new" >"$tmp/new" &
    wait
    paste -d' ' "$tmp/old" "$tmp/new" >>"$tmp/pairs"
  done
done
python3 - "$tmp/pairs" <<'PY'
import math, re, statistics, sys
def rate(s):
    m = re.match(r"([\d.]+)([kMG]?)/s", s)
    return float(m.group(1)) * {"": 1, "k": 1e3, "M": 1e6, "G": 1e9}[m.group(2)]
pairs = {}
for line in open(sys.argv[1]):
    name, a, _, b = line.split()
    pairs.setdefault(name, []).append(rate(b) / rate(a))
# A pair and its swap (old on core 0 then on core 1) together cancel a difference between the
# cores: their geometric mean is the figure to read when the cores are unequal.
for name, r in pairs.items():
    swapped = [(r[i] * r[i + 1]) ** 0.5 for i in range(0, len(r) - 1, 2)]
    logs = [math.log(x) for x in swapped]
    # The geometric mean over swapped pairs, with its standard error (a pair's spread on this
    # host is several percent: read a difference smaller than two standard errors as none).
    spread = statistics.stdev(logs) / math.sqrt(len(logs)) if len(logs) > 1 else float("nan")
    print(f"{name}: new/old median {statistics.median(r):.3f}, over swapped pairs "
          f"{statistics.median(swapped):.3f}, their geometric mean {math.exp(statistics.fmean(logs)):.3f} "
          f"+- {spread:.3f}  pairs " + " ".join(f"{x:.3f}" for x in r))
PY
