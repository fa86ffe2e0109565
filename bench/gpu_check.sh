#!/usr/bin/env bash
# GPU check of the CUDA backend, for a machine with an NVIDIA GPU (about 5 minutes on an H100):
#   1. builds Release with CUDA on (build-gpu/), for this GPU's architecture
#   2. runs the CUDA tests (GPU results against the CPU engine)
#   3. throughput: 1e3 .. 1e6 instances of the crawl preset for a short t, instances/s and the
#      estimated fraction of FP64 peak
#   4. the 80,000-run (mg, F_max) phase map on the GPU, timed
# Installs nothing from the network itself: scripts/deps.sh (Debian packages) is tried and its
# failure tolerated, since GPU machines may have no network.
set -uo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
BUILD=${BUILD:-$ROOT/build-gpu}
JOBS=$(nproc)
T_BENCH=${T_BENCH:-2.0}       # model time of the throughput runs
MAX_BENCH=${MAX_BENCH:-1000000}
start=$(date +%s)
stamp() { echo "== [$(( $(date +%s) - start )) s] $*"; }

stamp "dependencies"
if [ -f scripts/deps.sh ]; then
  timeout 120 bash scripts/deps.sh || echo "   scripts/deps.sh failed (no network?); going on with what is installed"
fi
nvidia-smi --query-gpu=name,compute_cap,memory.total,driver_version --format=csv,noheader || echo "   nvidia-smi failed"
cap=$(nvidia-smi --query-gpu=compute_cap --format=csv,noheader 2>/dev/null | head -1 | tr -d ' .')
ARCH=${CUDA_ARCH:-${cap:-90}}

# Until the top level adds cuda/ itself, build through an overlay that adds it (and tests/cuda).
SRC=$ROOT
grep -q 'add_subdirectory(cuda)' CMakeLists.txt || SRC=$BUILD/overlay
# A build folder configured from the other source tree is started afresh.
if [ -f "$BUILD/CMakeCache.txt" ] && ! grep -qx "CMAKE_HOME_DIRECTORY:INTERNAL=$SRC" "$BUILD/CMakeCache.txt"; then
  rm -rf "$BUILD"
fi
if [ "$SRC" != "$ROOT" ]; then
  rm -rf "$SRC" && mkdir -p "$SRC/tests"
  for d in "$ROOT"/*; do
    n=$(basename "$d")
    case $n in CMakeLists.txt|tests|build*) ;; *) ln -s "$d" "$SRC/$n" ;; esac
  done
  for d in "$ROOT"/tests/*/; do ln -s "${d%/}" "$SRC/tests/$(basename "$d")"; done
  cp tests/CMakeLists.txt "$SRC/tests/CMakeLists.txt"
  printf '%s\n' 'if(TARGET podia::cuda)' \
    '  podia_test_folder(cuda podia::cuda podia::ensemble podia::presets podia::analysis)' 'endif()' >>"$SRC/tests/CMakeLists.txt"
  awk '{print} /^add_subdirectory\(ensemble\)/ {
    print "include(CheckLanguage)"; print "check_language(CUDA)"
    print "if(CMAKE_CUDA_COMPILER)"; print "  enable_language(CUDA)"; print "  add_subdirectory(cuda)"; print "endif()" }' \
    CMakeLists.txt >"$SRC/CMakeLists.txt"
  echo "   (the top-level CMakeLists.txt does not add cuda/ yet: building through $SRC)"
fi

stamp "configure (sm_$ARCH) and build"
mkdir -p "$BUILD"
cmake -S "$SRC" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DPODIA_WITH_CUDA=ON -DPODIA_BUILD_BENCH=OFF \
  -DPODIA_WITH_RENDER=OFF -DCMAKE_CUDA_ARCHITECTURES="$ARCH" >"$BUILD/configure.log" 2>&1 \
  || { tail -30 "$BUILD/configure.log"; echo "configure failed"; exit 1; }
cmake --build "$BUILD" -j "$JOBS" --target podia podia_cuda_test podia_cuda_bench 2>&1 | grep -E "error|warning: |Error" | head -40
[ -x "$BUILD/tests/podia_cuda_test" ] && [ -x "$BUILD/cuda/podia_cuda_bench" ] || { echo "build failed"; exit 1; }

stamp "CUDA tests"
timeout 240 "$BUILD/tests/podia_cuda_test" --gtest_color=no
tests_rc=$?
echo "   podia_cuda_test exit code $tests_rc"

stamp "throughput: crawl preset, t_end = $T_BENCH, 1e3 .. $MAX_BENCH instances"
timeout 150 "$BUILD/cuda/podia_cuda_bench" throughput --t-end "$T_BENCH" --max "$MAX_BENCH"

stamp "phase map: 100 x 100 cells x 8 initial states = 80,000 runs, t = 100"
sets=(--set 'sweep.mg={from=0.5,to=3.0,steps=100}' --set 'sweep.fmax={from=0.2,to=3.2,steps=100}' --set 'sweep.initial_states=8')
if "$BUILD/apps/podia" sweep --help 2>/dev/null | grep -q -- '--backend'; then
  out=$BUILD/phase-mg-fmax-100x100
  rm -rf "$out"
  t0=$(date +%s%N)
  timeout 200 "$BUILD/apps/podia" sweep --preset phase-mg-fmax "${sets[@]}" --backend cuda --no-images --out "$out"
  echo "   podia sweep --backend cuda: $(( ($(date +%s%N) - t0) / 1000000 )) ms wall (results in $out)"
else
  echo "   (podia sweep has no --backend yet: timing the same sweep through podia_cuda_bench)"
  timeout 200 "$BUILD/cuda/podia_cuda_bench" sweep phase-mg-fmax "${sets[@]}"
fi
stamp "done (tests exit code $tests_rc)"
exit $tests_rc
