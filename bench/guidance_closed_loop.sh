#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The closed loop with mesh-free pruning (docs/guidance.md, "Closed loop"): the scenes of
# bringup/closed_loop_results.sh (seeds 5000-5004, never used for training), four starts each, ten
# steps, dense capture, once with each step's candidates pruned against the mesh and once against
# the points (the map of R_k); captures and metrics use the mesh either way. The tables give each
# policy's share of the random-to-oracle gap closed, its final F-score, and the steps the mesh
# rejects (through geometry or too close to it).
#   bash bench/guidance_closed_loop.sh [OUT]     (default out/guidance_closed_loop)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$root/out/guidance_closed_loop}"
bin="$root/build/bin"
policies="${NBV_CLOSED_LOOP_POLICIES:-oracle,vin,coverage,random}"
mkdir -p "$out/scenes"
if [ ! -d "$out/scenes/5004" ]; then
  "$bin/nbv_sim" --out "$out/scenes" --seed 5000 --count 5 > /dev/null
fi
scenes=()
for seed in 5000 5001 5002 5003 5004; do scenes+=(--scene "$out/scenes/$seed"); done
for pruning in mesh points; do
  echo "[guidance_closed_loop] pruning against the $pruning -> $out/$pruning" >&2
  mkdir -p "$out/$pruning"
  "$bin/nbv_rollout" "${scenes[@]}" --steps 10 --policies "$policies" --pruning "$pruning" \
    --set planner.capture.mode=dense --out "$out/$pruning" > "$out/$pruning/table.md"
  echo "pruning: $pruning"
  cat "$out/$pruning/table.md"
done
