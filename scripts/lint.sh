#!/usr/bin/env bash
# Runs clang-tidy with the repository's .clang-tidy over every source in the build's
# compile database (for developers; CI does not run it). Exits 1 if any check reports.
#
#   bash scripts/lint.sh                 # every .cpp in build/compile_commands.json
#   bash scripts/lint.sh analysis/ apps/  # only sources whose path contains one of these
#   BUILD=build-debug bash scripts/lint.sh
#
# Needs a configured build (cmake --preset release writes compile_commands.json) and
# clang-tidy (Debian: apt-get install clang-tidy). The apps include the build-time header
# podia_version.hpp, so the script builds that one target first; nothing else is built.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
TIDY=${CLANG_TIDY:-clang-tidy}
db="$BUILD/compile_commands.json"
[[ -f $db ]] || { echo "lint: no $db; run 'cmake --preset release' first" >&2; exit 2; }
command -v "$TIDY" >/dev/null || { echo "lint: $TIDY not found" >&2; exit 2; }
cmake --build "$BUILD" --target podia_version >/dev/null 2>&1 || true

mapfile -t files < <(python3 - "$db" "$@" <<'PY'
import json, sys
db, wanted = sys.argv[1], sys.argv[2:]
seen = []
for entry in json.load(open(db)):
    f = entry["file"]
    if f.endswith(".cpp") and f not in seen and (not wanted or any(w in f for w in wanted)):
        seen.append(f)
print("\n".join(seen))
PY
)
((${#files[@]})) || { echo "lint: no sources matched" >&2; exit 2; }

failed=0
for f in "${files[@]}"; do
  echo "clang-tidy ${f#"$PWD"/}"
  "$TIDY" -p "$BUILD" --quiet --warnings-as-errors='*' "$f" 2> >(grep -v 'warnings generated' >&2) || failed=1
done
exit "$failed"
