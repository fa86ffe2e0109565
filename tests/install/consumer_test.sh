#!/usr/bin/env bash
# `cmake --install` into a fresh prefix, then examples/ (a project of its own) configured and
# built against that tree with find_package(podia), and its ensemble program run; the
# installed Python module imported from the prefix by Debian's python3.
# Usage: consumer_test.sh BUILD_DIR SOURCE_DIR PYTHON
set -euo pipefail
build=$1 src=$2 py=${3:-python3}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
test -x "$tmp/prefix/bin/podia"
test -f "$tmp/prefix/include/podia/podia.hpp"
test -f "$tmp/prefix/lib/cmake/podia/podiaConfig.cmake"
"$tmp/prefix/bin/podia" --version
cmake -S "$src/examples" -B "$tmp/consumer" -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$tmp/consumer" >/dev/null
out=$("$tmp/consumer/ensemble" --states 2 --t-end 6)
echo "$out"
grep -q "^runs 4 cells 2" <<<"$out"  # 2 F_max values x 2 initial states
# a bad value: podia::api::InvalidInput, naming the key and its range
if "$tmp/consumer/ensemble" --states 0 2>"$tmp/err"; then echo "--states 0 was accepted"; exit 1; fi
grep -q "initial_states.*>= 1" "$tmp/err" || { cat "$tmp/err"; exit 1; }
# a boundary search through the library: the crawl case's limits, with intervals
out=$("$tmp/consumer/limits" --states 4 --t-end 20 --resolution 0.05)
echo "$out"
grep -Eq "^  lower +fmax = [0-9.]+  \[" <<<"$out"
if [ -d "$tmp/prefix/lib/python3/dist-packages/podia" ]; then
  PYTHONPATH="$tmp/prefix/lib/python3/dist-packages" "$py" -c \
    "import podia, os; assert podia.__file__.startswith('$tmp'); print('python', podia.simulate(preset='crawl', t_end=5).measures['mean_p'])"
fi
