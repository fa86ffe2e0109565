#!/usr/bin/env bash
# cpack -G DEB from the build tree; the .deb declares its runtime dependencies, and unpacked
# (dpkg -x, no install) its podia runs and its Python module imports.
# Usage: package_test.sh BUILD_DIR PYTHON
set -euo pipefail
build=$(cd "$1" && pwd) py=${2:-python3}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
(cd "$tmp" && cpack -G DEB --config "$build/CPackConfig.cmake" -B "$tmp/pkg" >/dev/null)
deb=$(ls "$tmp"/pkg/podia_*.deb)
echo "package: $(basename "$deb")"
depends=$(dpkg-deb -f "$deb" Depends)
echo "Depends: $depends"
grep -q "libtbb" <<<"$depends"          # found by dpkg-shlibdeps
grep -q "libc6" <<<"$depends"
grep -q "python3-numpy" <<<"$depends"   # named by cmake/install.cmake
dpkg -x "$deb" "$tmp/root"
test -f "$tmp/root/usr/include/podia/podia.hpp"
test -f "$tmp/root/usr/lib/cmake/podia/podiaConfig.cmake"
"$tmp/root/usr/bin/podia" --version
PYTHONPATH="$tmp/root/usr/lib/python3/dist-packages" "$py" -c \
  "import podia; assert podia.__file__.startswith('$tmp'); print('python', podia.version())"
