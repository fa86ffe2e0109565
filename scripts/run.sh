#!/usr/bin/env bash
# Installs the dependencies, builds everything and runs the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
./build/apps/podia simulate --preset crawl --out out/crawl
