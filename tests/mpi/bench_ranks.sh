#!/usr/bin/env bash
# 1 process vs K MPI ranks on the same sweep, each with --threads 1; prints sweep.json's
# wall_seconds (the runs, without MPI start-up) and the whole command's wall time.
#   bench_ranks.sh PODIA [K=2] [STATES=24] [REPEATS=3] [CHUNK=64]
set -euo pipefail
podia=$1 k=${2:-2} states=${3:-24} reps=${4:-3} chunk=${5:-64}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
sweep=(sweep --preset phase-mg-fmax --set 'sweep.mg={from=0.5,to=3.0,steps=4}'
       --set 'sweep.fmax={from=0.2,to=3.2,steps=5}' --set "sweep.initial_states=$states"
       --no-images --quiet --threads 1 --chunk "$chunk")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
wall() { grep -o '"wall_seconds": [0-9.e+-]*' "$1/sweep.json" | cut -d' ' -f2; }
now() { date +%s.%N; }
for rep in $(seq "$reps"); do
  rm -rf "$work"/*
  t0=$(now); "$podia" "${sweep[@]}" --out "$work/one"; t1=$(now)
  mpirun --oversubscribe -np "$k" "$podia" "${sweep[@]}" --out "$work/mpi"; t2=$(now)
  cmp -s "$work/one/results.csv" "$work/mpi/results.csv" && same=identical || same=DIFFERENT
  printf 'rep %d: 1 process %.2f s (command %.2f s) | %d ranks %.2f s (command %.2f s) | results.csv %s | load %s\n' \
    "$rep" "$(wall "$work/one")" "$(echo "$t1 - $t0" | bc)" "$k" "$(wall "$work/mpi")" "$(echo "$t2 - $t1" | bc)" \
    "$same" "$(cut -d' ' -f1 /proc/loadavg)"
done
