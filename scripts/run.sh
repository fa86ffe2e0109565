#!/usr/bin/env bash
# Installs the dependencies, builds everything and runs the main job: the (mg, F_max) phase
# diagram at gamma = 50 (8 initial states a cell, with its images), and one crawl run with its
# figure and movie.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
rm -rf out/phase-mg-fmax out/crawl
./build/apps/podia sweep --preset phase-mg-fmax --out out/phase-mg-fmax
./build/apps/podia simulate --preset crawl --out out/crawl --movie
echo "podia: images in out/phase-mg-fmax/*.png and out/crawl/run.png, movie out/crawl/run.mp4"
