#!/usr/bin/env bash
# A mutation check of podia's tests (tests/README.md): each mutation of mutations.txt is applied
# alone, only its targets are rebuilt, only the tests that should catch it are run, and the
# source is restored. A mutation the tests do not fail on "survived".
#
#   tests/mutation/run.sh [-b BUILD] [-l LIST] [ID...]    (default: build/, all of the list)
#
# Writes a table (id, verdict, the test that caught it) to stdout and to BUILD/mutation/table.txt.
# Safe in a checkout: it refuses to mutate a file with uncommitted changes, keeps the original
# under BUILD/mutation/ while a mutant is in place, restores it on exit, Ctrl-C or TERM, and
# restores a backup that a killed earlier run (kill -9) left behind before it starts. A
# restored file gets a new time stamp, so the next build compiles it again; at the end the
# targets it touched are rebuilt from the restored source. Not part of ctest.
set -u
root=$(cd "$(dirname "$0")/../.." && pwd)
build=$root/build
list=$root/tests/mutation/mutations.txt
while getopts "b:l:" o; do
  case $o in
    b) build=$(cd "$OPTARG" && pwd) ;;
    l) list=$OPTARG ;;
    *) exit 2 ;;
  esac
done
shift $((OPTIND - 1))
only=("$@")
work=$build/mutation
mkdir -p "$work"
nice=(nice -n 19)

# --- restoring ---------------------------------------------------------------------------------
# While a mutant is in place, $work/backup holds the original and $work/backup.path its path.
restore() {
  if [[ -f $work/backup.path ]]; then
    local f
    f=$(cat "$work/backup.path")
    cat "$work/backup" >"$root/$f" && rm -f "$work/backup" "$work/backup.path"
    # a new mtime (cat, not cp -p): make compiles the restored file again
    touch "$root/$f"
  fi
}
trap 'restore; echo "run.sh: interrupted; source restored" >&2; exit 130' INT TERM
trap restore EXIT
restore  # what a killed run left

# --- the list ------------------------------------------------------------------------------------
# Blocks of "key: value" lines, separated by blank lines; '#' lines are comments.
ids=() files=() froms=() tos=() builds=() tests=()
flush() {
  if [[ -n ${b_id:-} ]]; then
    ids+=("$b_id") files+=("$b_file") froms+=("$b_from") tos+=("$b_to") builds+=("$b_build") tests+=("$b_test")
  fi
  b_id= b_file= b_from= b_to= b_build= b_test=
}
flush
while IFS= read -r line || [[ -n $line ]]; do
  [[ $line == \#* ]] && continue
  if [[ -z $line ]]; then flush; continue; fi
  key=${line%%:*} value=${line#*:}
  value=${value# }
  case $key in
    id) b_id=$value ;;
    file) b_file=$value ;;
    from) b_from=$value ;;
    to) b_to=$value ;;
    build) b_build=$value ;;
    test) b_test+=${b_test:+$'\n'}$value ;;
    *) echo "run.sh: $list: unknown key '$key'" >&2; exit 2 ;;
  esac
done <"$list"
flush

# --- one mutation ----------------------------------------------------------------------------------
# Replaces the one occurrence of $2 in file $1 by $3 (literally); fails unless there is exactly one.
mutate() {
  FROM=$2 TO=$3 python3 - "$1" <<'EOF'
import os, sys
p = sys.argv[1]
s = open(p).read()
f, t = os.environ["FROM"], os.environ["TO"]
if s.count(f) != 1:
    sys.exit(f"{p}: '{f}' occurs {s.count(f)} times, not once")
open(p, "w").write(s.replace(f, t))
EOF
}

# Runs the test lines $1 (one per line); prints the first failing test, returns 1 if any fails.
run_tests() {
  local t bin arg rc first
  while IFS= read -r t; do
    [[ -z $t ]] && continue
    bin=${t%% *} arg=${t#* }
    if [[ $bin == ctest ]]; then
      "${nice[@]}" ctest --test-dir "$build" -R "$arg" --output-on-failure >"$2.part" 2>&1
    else
      "${nice[@]}" "$build/tests/$bin" --gtest_filter="$arg" --gtest_brief=1 >"$2.part" 2>&1
    fi
    rc=$?
    # the first failing test (gtest's "[  FAILED  ] Suite.Name" lines)
    first=$(grep -m1 -oE '^\[  FAILED  \] [A-Za-z0-9_./]+' "$2.part" | sed 's/^\[  FAILED  \] //')
    cat "$2.part" >>"$2" && rm -f "$2.part"
    if ((rc != 0)); then
      echo "$bin ${first:-$arg}"
      return 1
    fi
  done <<<"$1"
  return 0
}

selected=()
for i in "${!ids[@]}"; do
  if ((${#only[@]})) && [[ ! " ${only[*]} " == *" ${ids[$i]} "* ]]; then continue; fi
  selected+=("$i")
done

# The baseline: every selected entry's tests must pass on the unmutated source, or a failure
# under the mutant proves nothing.
declare -A baseline=()
all_targets=()
for i in "${selected[@]}"; do read -ra t <<<"${builds[$i]}" && all_targets+=("${t[@]}"); done
if ((${#all_targets[@]})); then
  mapfile -t uniq < <(printf '%s\n' "${all_targets[@]}" | sort -u)
  if ! "${nice[@]}" cmake --build "$build" -j2 --target "${uniq[@]}" >"$work/baseline.log" 2>&1; then
    echo "run.sh: the unmutated source does not build ($work/baseline.log)" >&2
    exit 1
  fi
fi
for i in "${selected[@]}"; do
  key=${tests[$i]}
  [[ -n ${baseline[$key]+x} ]] && continue
  if fail=$(run_tests "$key" "$work/baseline.log"); then baseline[$key]=ok; else baseline[$key]=$fail; fi
done

table=$work/table.txt
: >"$table"
touched=()
printf '%-42s %-10s %s\n' "mutation" "verdict" "caught by" | tee -a "$table"
for i in "${selected[@]}"; do
  id=${ids[$i]} file=${files[$i]}
  if [[ ${baseline[${tests[$i]}]} != ok ]]; then
    printf '%-42s %-10s %s\n' "$id" "baseline-fails" "${baseline[${tests[$i]}]} fails unmutated" | tee -a "$table"
    continue
  fi
  if ! git -C "$root" diff --quiet HEAD -- "$file"; then
    printf '%-42s %-10s %s\n' "$id" "skipped" "$file has uncommitted changes" | tee -a "$table"
    continue
  fi
  cp "$root/$file" "$work/backup" && echo "$file" >"$work/backup.path"
  if ! mutate "$root/$file" "${froms[$i]}" "${tos[$i]}" 2>"$work/$id.log"; then
    restore
    printf '%-42s %-10s %s\n' "$id" "bad-entry" "$(tail -1 "$work/$id.log")" | tee -a "$table"
    continue
  fi
  read -ra targets <<<"${builds[$i]}"
  touched+=("${targets[@]}")
  if ! "${nice[@]}" cmake --build "$build" -j2 --target "${targets[@]}" >"$work/$id.log" 2>&1; then
    restore
    printf '%-42s %-10s %s\n' "$id" "no-build" "the mutant does not compile ($work/$id.log)" | tee -a "$table"
    continue
  fi
  verdict=survived by="-"
  if ! by=$(run_tests "${tests[$i]}" "$work/$id.log"); then verdict=caught; else by="-"; fi
  restore
  printf '%-42s %-10s %s\n' "$id" "$verdict" "$by" | tee -a "$table"
done
trap - INT TERM
restore
if ((${#touched[@]})); then  # the build again holds what the restored source makes
  mapfile -t uniq < <(printf '%s\n' "${touched[@]}" | sort -u)
  "${nice[@]}" cmake --build "$build" -j2 --target "${uniq[@]}" >"$work/rebuild.log" 2>&1 ||
    echo "run.sh: rebuilding the restored source failed: $work/rebuild.log" >&2
fi
echo "table: $table"
