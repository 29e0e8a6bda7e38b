#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Wall time of one 10-step closed-loop episode per policy on several kinds of scene: the bench scene
# (seed 3), a four-room scene with a short walk (seed 4, 20 s; the scene that once slowed the VIN
# down), and a cluttered one (seed 7, high clutter). Prints nbv_rollout's table per scene; the
# s/episode column is the figure (docs/closed_loop.md, "Speed").
#   usage: bash bench/rollout_bench.sh [out_dir]   (after the build; 2 threads)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="$root/build/bin"
out="${1:-$(mktemp -d)}"
mkdir -p "$out"
"$bin/nbv_sim" --out "$out/bench" --seed 3 > /dev/null 2>&1
"$bin/nbv_sim" --out "$out/four_rooms" --seed 4 --rooms 4 --duration 20 > /dev/null 2>&1
"$bin/nbv_sim" --out "$out/cluttered" --seed 7 --clutter high > /dev/null 2>&1
for scene in bench four_rooms cluttered; do
  echo "## $scene"
  "$bin/nbv_rollout" --scene "$out/$scene" --starts 5:6 --steps 10 --threads 2 \
    --policies vin,oracle,coverage,semidense_emptiness,random --out "$out/rollout_$scene" 2> /dev/null
done
