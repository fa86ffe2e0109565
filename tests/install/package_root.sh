#!/usr/bin/env bash
# package_test.sh's second half, inside a mount namespace of its own (unshare -m).
# Usage: package_root.sh TMP PYTHON   (TMP/pkg holds the .deb files)
set -euo pipefail
tmp=$1 py=$2
# as on a machine without CUDA or MPI: empty folders over them, for this namespace only
for d in /usr/local/cuda-* /usr/local/cuda /usr/lib/x86_64-linux-gnu/openmpi; do
  [ -d "$d" ] && [ ! -L "$d" ] && mount -t tmpfs -o size=1m tmpfs "$d"
done
: >"$tmp/empty"
for f in /usr/lib/*-linux-gnu/libmpi*.so* /usr/lib/*-linux-gnu/libopen-pal.so* /usr/lib/*-linux-gnu/libopen-rte.so*; do
  [ -f "$f" ] && [ ! -L "$f" ] && mount --bind "$tmp/empty" "$f"  # Open MPI's libraries, empty
done
# /etc is the host's: a maintainer script or trigger run without a chroot (ldconfig) would
# rewrite the host's loader cache while CUDA is hidden. A copy of /etc for this namespace only.
mkdir -p "$tmp/etc" && cp -a /etc/. "$tmp/etc/" && mount --bind "$tmp/etc" /etc
for lib in libcudart.so.13 libmpi.so.40; do  # what the loader finds now
  if "$py" -c "import ctypes; ctypes.CDLL('$lib')" 2>/dev/null; then echo "$lib still loads"; exit 1; fi
done
root=$tmp/root
mkdir -p "$root/var/lib/dpkg/updates" "$root/var/lib/dpkg/info"
touch "$root/var/lib/dpkg/status"
# a root of its own: its database, no chroot for the maintainer scripts (they honour DPKG_ROOT)
dpkg_root() { dpkg --root="$root" --log=/dev/null --force-script-chrootless --force-depends --force-not-root "$@"; }
deb=$(ls "$tmp"/pkg/podia_*.deb)
dpkg_root -i "$deb" >"$tmp/dpkg.log" 2>&1 || { cat "$tmp/dpkg.log"; exit 1; }  # (Depends not met here: forced)
podia=$root/usr/bin/podia
if ldd "$podia" | grep "not found"; then exit 1; fi
echo "ldd podia: $(ldd "$podia" | wc -l) lines"
"$podia" --version
cd "$tmp"
"$podia" simulate --preset crawl --set t_end=5 --out "$tmp/crawl"
test -s "$tmp/crawl/trajectory.csv" && test -s "$tmp/crawl/run.png"  # run.png: the render module
"$podia" sweep --preset phase-mg-fmax --set "sweep.mg={from=1.0,to=2.0,steps=2}" --set "sweep.fmax={from=2.0,to=3.0,steps=2}" \
  --set sweep.initial_states=1 --threads 2 --out "$tmp/phase" >/dev/null
test -s "$tmp/phase/cells.csv" && test -s "$tmp/phase/phase_bounce.png"
# the CUDA backend is a package of its own: one line saying so
if "$podia" sweep --preset phase-mg-fmax --backend cuda --dry-run --out "$tmp/gpu" 2>"$tmp/err" >/dev/null; then
  echo "--backend cuda ran without the CUDA backend"; exit 1
fi
cat "$tmp/err"
[ "$(wc -l <"$tmp/err")" = 1 ] && grep -q "libpodia_cuda.so.*not installed" "$tmp/err"
# MPI is podia-mpi's: started as two tasks without it, podia says so instead of running twice
if OMPI_COMM_WORLD_SIZE=2 "$podia" --version 2>"$tmp/err"; then echo "ran as 2 tasks without MPI"; exit 1; fi
grep -q "podia-mpi" "$tmp/err"
site=$root/usr/lib/python3/dist-packages
# (byte-code written, as a user's python does: the prerm script must remove it)
env -u PYTHONDONTWRITEBYTECODE PYTHONPATH="$site" "$py" -c "
import podia
assert podia.__file__.startswith('$root'), podia.__file__
r = podia.simulate(preset='crawl', t_end=5)
print('python', podia.version(), r.measures['mean_p'])"
test -d "$site/podia/__pycache__"  # what the prerm script must remove
cuda=$(ls "$tmp"/pkg/podia-cuda_*.deb 2>/dev/null || true)
if [ -n "$cuda" ]; then  # installed, it opens and finds no libcudart here: one line naming it
  dpkg_root -i "$cuda" >"$tmp/dpkg.log" 2>&1 || { cat "$tmp/dpkg.log"; exit 1; }
  if "$podia" sweep --preset phase-mg-fmax --backend cuda --dry-run --out "$tmp/gpu" 2>"$tmp/err" >/dev/null; then
    echo "--backend cuda ran without libcudart"; exit 1
  fi
  cat "$tmp/err"
  [ "$(wc -l <"$tmp/err")" = 1 ] && grep -q "libcudart" "$tmp/err"
  dpkg_root -r podia-cuda >"$tmp/dpkg.log" 2>&1 || { cat "$tmp/dpkg.log"; exit 1; }
fi
dpkg_root -r podia >"$tmp/dpkg.log" 2>&1 || { cat "$tmp/dpkg.log"; exit 1; }
left=$(find "$root" -mindepth 1 -path "$root/var" -prune -o -print)
if [ -n "$left" ]; then echo "left after removal:"; echo "$left"; exit 1; fi
if PYTHONPATH=$site "$py" -S -c "import podia" 2>/dev/null; then echo "podia still imports"; exit 1; fi
echo "installed, ran and removed cleanly"
