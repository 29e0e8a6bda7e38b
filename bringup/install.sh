#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Installs the Debian 12 packages this project uses (only those missing; idempotent), then
# configures and builds into build/ (binaries in build/bin/). Used by both README commands; with
# --tests also what only the tests need (Chromium for the viewer's browser test, clang for the
# fuzz harnesses, rosidl for the ROS 2 message package's test, torch and PIL to write ATEK shards,
# iproute2 for the network namespaces of the multi-host test, the zstd tool as the codec test's
# reference).
set -euo pipefail
cd "$(dirname "$0")/.."

# Every package and why: docs/dependencies.md.
PACKAGES=(
  build-essential cmake ccache pkg-config clang-format
  zlib1g-dev libeigen3-dev nlohmann-json3-dev libcli11-dev catch2
  libembree-dev libopencv-dev libpcl-dev libyaml-cpp-dev libssl-dev libcgal-dev libarchive-dev
  cyclonedds-dev cyclonedds-tools libtorch-dev libopenblas0-pthread python3 python3-numpy libjs-three
  liboctomap-dev libdynamicedt3d-dev libcpp-httplib-dev libzstd-dev python3-zstandard
)
if [ "${1:-}" = "--tests" ]; then
  PACKAGES+=(chromium clang python3-rosidl python3-empy python3-torch python3-pil iproute2 zstd)
fi

missing=()
for package in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" \
    || missing+=("$package")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "[install] installing: ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends \
    "${missing[@]}"
fi

jobs="${NBV_BUILD_JOBS:-2}"
echo "[install] configuring and building (-j${jobs}) into build/"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > build.log 2>&1 || { cat build.log; exit 1; }
cmake --build build -j"${jobs}" >> build.log 2>&1 || { tail -n 60 build.log; exit 1; }
echo "[install] build done (log: build.log)"
