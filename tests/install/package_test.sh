#!/usr/bin/env bash
# cpack -G DEB from the build tree, then the podia package on a machine as a user has it: with
# /usr/local/cuda* and Open MPI's libraries hidden (a mount namespace, unshare), installed by
# dpkg into a scratch root with a database of its own, it runs `podia --version`, a crawl with
# its image and a small phase map, and its Python module imports and simulates; removed, it
# leaves nothing (Python's byte-code included: the prerm script) and `import podia` fails.
# Without root (no mount namespace) the install part is skipped (exit 77).
# Usage: package_test.sh BUILD_DIR PYTHON
set -euo pipefail
build=$(cd "$1" && pwd) py=${2:-python3}
here=$(cd "$(dirname "$0")" && pwd)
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
if grep -Eq "mpi|cuda" <<<"$depends"; then echo "the base package needs MPI or CUDA"; exit 1; fi
files=$(dpkg-deb -c "$deb")
for f in usr/bin/podia usr/include/podia/podia.hpp usr/lib/cmake/podia/podiaConfig.cmake \
         usr/lib/python3/dist-packages/podia/__init__.py usr/share/doc/podia/copyright \
         usr/share/doc/podia/changelog.gz usr/share/man/man1/podia.1.gz; do
  grep -q " \./$f\$" <<<"$files" || { echo "missing from the package: $f"; exit 1; }
done
if grep -Eq "podia-mpi|libpodia_cuda" <<<"$files"; then echo "MPI or CUDA files in the base package"; exit 1; fi
dpkg-deb --ctrl-tarfile "$deb" | tar -t | grep -q "prerm"
dpkg -x "$deb" "$tmp/x"
zcat "$tmp/x/usr/share/man/man1/podia.1.gz" | grep -q "^\.SH SYNOPSIS\|^\.SH DESCRIPTION"
# the command, the library and the module link neither MPI, CUDA nor OpenCV's image libraries
for b in "$tmp/x/usr/bin/podia" "$tmp"/x/usr/lib/libpodia.so.* "$tmp"/x/usr/lib/python3/dist-packages/podia/_podia*.so; do
  [ -L "$b" ] && continue
  needed=$(readelf -d "$b" | grep NEEDED)
  if grep -Eq "mpi|cudart|opencv_(imgproc|imgcodecs|videoio)" <<<"$needed"; then
    echo "$(basename "$b") links: $needed"; exit 1
  fi
done
for extra in "$tmp"/pkg/podia-mpi_*.deb "$tmp"/pkg/podia-cuda_*.deb; do
  [ -f "$extra" ] || continue
  echo "package: $(basename "$extra"), Depends: $(dpkg-deb -f "$extra" Depends)"
  dpkg-deb -f "$extra" Depends | grep -q "podia (= "
done
rm -rf "$tmp/x"

if [ "$(id -u)" != 0 ] || ! command -v unshare >/dev/null; then
  echo "skipped: installing into a scratch root needs root and unshare (a mount namespace)"
  exit 77
fi
unshare -m bash "$here/package_root.sh" "$tmp" "$py"
