#!/usr/bin/env bash
# `pip install --no-build-isolation .` (pyproject.toml, setup.py) into a venv that sees Debian's
# packages, offline: it builds the module with CMake (in BUILD_DIR, the tree ctest runs, so it
# compiles nothing new), installs it, and the venv's python imports it from the venv; `pip show`
# has the metadata and podia's version; `pip uninstall` takes it away again.
# Usage: pip_test.sh SOURCE_DIR BUILD_DIR PYTHON
set -euo pipefail
src=$(cd "$1" && pwd) build=$(cd "$2" && pwd) py=${3:-/usr/bin/python3}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$py" -m venv --system-site-packages "$tmp/v"
cd "$tmp"
PODIA_CMAKE_BUILD_DIR=$build "$tmp/v/bin/pip" install --no-build-isolation --no-index --no-deps -q "$src"
"$tmp/v/bin/pip" show podia >"$tmp/show"
cat "$tmp/show"
grep -q "^Name: podia$" "$tmp/show"
grep -q "^Summary: Ensemble simulator of sea-star locomotion" "$tmp/show"
grep -q "^Requires: numpy, pandas$" "$tmp/show"
version=$(sed -n 's/^Version: //p' "$tmp/show")
"$tmp/v/bin/python" - "$tmp/v" "$version" <<'PY'
import sys
from pathlib import Path
import podia
venv, version = sys.argv[1], sys.argv[2]
assert podia.__file__.startswith(venv), podia.__file__
here = Path(podia.__file__).parent
for f in ("py.typed", "__init__.pyi", "plot.pyi", "plot.py"):  # the stubs and the pure-Python half
    assert (here / f).exists(), f
assert podia.version() == version, (podia.version(), version)
r = podia.simulate(preset="crawl", t_end=5)
print("venv:", podia.__file__, podia.version(), r.verdict["gait"])
PY
"$tmp/v/bin/pip" uninstall -y -q podia
if "$tmp/v/bin/python" -c "import podia; assert podia.__file__.startswith('$tmp/v')" 2>/dev/null; then
  echo "podia still imports from the venv after pip uninstall"; exit 1
fi
left=$(find "$tmp/v/lib" -path "*site-packages/podia*" | head)
if [ -n "$left" ]; then echo "left in the venv: $left"; exit 1; fi
echo "pip installed, imported and uninstalled podia"
