#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The closed loop focused on entities (docs/entities.md, "Focus in the closed loop"): the held-out
# scenes of bringup/closed_loop_results.sh (seeds 5000-5004, never used for training), four starts
# each, and at every start the three nearest objects of different classes the start sees
# (--focus near:3), ten steps, dense capture. The oracle is greedy on eq. 51 (entity weight 1,
# scene weight ${NBV_SCENE_WEIGHT:-0}); vin_entity the entity VIN (vin/models/entity); vin is the
# scene-level scorer; entity_coverage the entity heuristic. The table gives the scene figures and the focus region's beside them.
#   bash bench/focus_closed_loop.sh [OUT]     (default out/focus_closed_loop)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$root/out/focus_closed_loop}"
bin="$root/build/bin"
policies="${NBV_FOCUS_POLICIES:-oracle,vin_entity,vin,entity_coverage,coverage,random}"
mkdir -p "$out/scenes"
if [ ! -d "$out/scenes/5004" ]; then
  "$bin/nbv_sim" --out "$out/scenes" --seed 5000 --count 5 > /dev/null
fi
scenes=()
for seed in 5000 5001 5002 5003 5004; do scenes+=(--scene "$out/scenes/$seed"); done
"$bin/nbv_rollout" "${scenes[@]}" --steps 10 --policies "$policies" --focus near:3 \
  --scene-weight "${NBV_SCENE_WEIGHT:-0}" --set planner.capture.mode=dense --out "$out" \
  > "$out/table.md"
cat "$out/table.md"
