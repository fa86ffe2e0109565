#!/usr/bin/env bash
# Installs podia's build dependencies from Debian's packages (needs root; skips what is there).
set -euo pipefail
pkgs=(build-essential cmake pkg-config git strace clang-format libeigen3-dev libtbb-dev libxsimd-dev libopencv-dev
      libcli11-dev libtomlplusplus-dev nlohmann-json3-dev libfmt-dev libgtest-dev libgmock-dev
      libbenchmark-dev libboost-dev ffmpeg libopenmpi-dev openmpi-bin
      # the Python module (built for Debian's /usr/bin/python3) and its tests; dpkg-dev and file
      # for cpack -G DEB (dpkg-shlibdeps)
      python3-dev pybind11-dev python3-pybind11 python3-numpy python3-pandas python3-matplotlib python3-pytest
      dpkg-dev file)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "podia: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
