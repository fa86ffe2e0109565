#!/usr/bin/env bash
# An MPI sweep must write what one process writes: results.csv and cells.csv byte for byte.
#
#   compare.sh ranks  MPIEXEC PODIA WORK K   K ranks vs one process
#   compare.sh resume MPIEXEC PODIA WORK     a cut checkpoint from one process, resumed on 2 ranks
#   compare.sh kill   MPIEXEC PODIA WORK     rank 1 of 2 killed mid-sweep; the job fails, keeps a
#                                            prefix of the runs, and 3 ranks resume it
#   compare.sh boundary MPIEXEC PODIA WORK K a boundary search on K ranks vs one process: its
#                                            tables byte for byte
#
# Each rank gets --threads 1 and a small --chunk, so a sweep is many blocks and rank 0 sees them
# out of order (results never depend on thread count, chunk size or lane position).
set -euo pipefail
mode=$1 mpiexec=$2 podia=$3 work=$4
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
sweep=(sweep --preset phase-mg-fmax --set 'sweep.mg={from=0.5,to=3.0,steps=4}'
       --set 'sweep.fmax={from=0.2,to=3.2,steps=5}' --no-images --quiet --threads 1)
small=("${sweep[@]}" --set sweep.initial_states=4)    # 80 runs, about 1 s
large=("${sweep[@]}" --set sweep.initial_states=32)   # 640 runs, long enough to kill a rank in

fail() { echo "FAIL: $*" >&2; exit 1; }
same() {  # same REF DIR: the tables equal, and nothing else left in DIR (no checkpoint, lock or temporaries)
  cmp "$1/results.csv" "$2/results.csv" || fail "$2/results.csv differs from $1"
  cmp "$1/cells.csv" "$2/cells.csv" || fail "$2/cells.csv differs from $1"
  local files; files=$(cd "$2" && ls -A | LC_ALL=C sort | tr '\n' ' ')
  [[ $files == ".podia-sweep.json cells.csv results.csv sweep.json " ]] || fail "$2 holds: $files"
}
mpi() { local n=$1; shift; "$mpiexec" --oversubscribe -np "$n" "$podia" "$@"; }

rm -rf "$work" && mkdir -p "$work"
case $mode in
  ranks)
    k=$5
    "$podia" "${small[@]}" --out "$work/one"
    mpi "$k" "${small[@]}" --chunk 2 --out "$work/mpi"
    same "$work/one" "$work/mpi"
    grep -q "\"ranks\": $k" "$work/mpi/sweep.json" || fail "sweep.json does not record $k ranks"
    ;;
  resume)
    "$podia" "${small[@]}" --out "$work/one"
    mkdir "$work/mpi"
    # the header, 37 whole rows and half of the 38th: what a kill mid-write leaves
    head -n 38 "$work/one/results.csv" > "$work/mpi/.results.csv.partial"
    sed -n 39p "$work/one/results.csv" | head -c 40 >> "$work/mpi/.results.csv.partial"
    cp "$work/one/.podia-sweep.json" "$work/mpi/"   # what the sweep is: --resume checks it
    mpi 2 "${small[@]}" --chunk 2 --resume --out "$work/mpi"
    same "$work/one" "$work/mpi"
    grep -q '"resumed_runs": 37' "$work/mpi/sweep.json" || fail "sweep.json: resumed_runs is not 37"
    ;;
  kill)
    "$podia" "${large[@]}" --out "$work/one"
    part="$work/mpi/.results.csv.partial"
    set +e
    PODIA_TEST_TAG=$work mpi 2 "${large[@]}" --chunk 4 --out "$work/mpi" 2> "$work/killed.log" &
    job=$!
    # wait for a few checkpointed blocks, then kill rank 1 (a child of mpirun)
    for _ in $(seq 600); do
      [[ -f $part ]] && (( $(wc -l < "$part") > 100 )) && break
      sleep 0.05
    done
    victim=""
    # rank 1 of this job: its environment carries our tag (under mpirun, podia execs podia-mpi)
    for c in $(pgrep -x 'podia(-mpi)?'); do
      env=$(tr '\0' '\n' < "/proc/$c/environ" 2>/dev/null) || continue
      grep -qx "PODIA_TEST_TAG=$work" <<< "$env" && grep -qx OMPI_COMM_WORLD_RANK=1 <<< "$env" && victim=$c
    done
    [[ -n $victim ]] || fail "rank 1 of the job not found"
    kill -9 "$victim"
    wait "$job"
    rc=$?
    set -e
    cat "$work/killed.log" >&2
    (( rc != 0 )) || fail "the job succeeded although rank 1 was killed"
    [[ ! -f $work/mpi/results.csv ]] || fail "results.csv written by a failed job"
    kept=$(( $(wc -l < "$part") - 1 ))
    (( kept > 0 && kept < 640 )) || fail "the checkpoint holds $kept runs"
    # rank 0's parting line counts every run the checkpoint keeps (if it lived to say it)
    if grep -q "runs are saved in the checkpoint" "$work/killed.log"; then
      grep -q "the first $kept runs are saved" "$work/killed.log" || fail "rank 0 miscounted the saved runs"
    fi
    cmp -n "$(stat -c %s "$part")" "$part" "$work/one/results.csv" || fail "the checkpoint is not a prefix"
    echo "killed rank 1 with $kept runs checkpointed; resuming on 3 ranks" >&2
    mpi 3 "${large[@]}" --chunk 4 --resume --out "$work/mpi"
    same "$work/one" "$work/mpi"
    ;;
  boundary)
    k=$5
    search=(boundary --preset boundary-mg-fmax --set 'sweep.mg={from=0.5,to=3.0,steps=5}'
            --set 'sweep.fmax={from=0.2,to=3.2,steps=7}' --set sweep.initial_states=4
            --set boundary.resolution=0.05 --set t_end=20 --no-images --quiet --threads 1)
    "$podia" "${search[@]}" --out "$work/one"
    mpi "$k" "${search[@]}" --chunk 2 --out "$work/mpi"
    for f in boundary.csv probes.csv results.csv; do
      cmp "$work/one/$f" "$work/mpi/$f" || fail "$work/mpi/$f differs from one process's"
    done
    grep -q "\"ranks\": $k" "$work/mpi/boundary.json" || fail "boundary.json does not record $k ranks"
    [[ ! -e $work/mpi/.results.csv.partial ]] || fail "the checkpoint was left behind"
    ;;
  *) fail "unknown mode $mode" ;;
esac
echo "ok: $mode"
