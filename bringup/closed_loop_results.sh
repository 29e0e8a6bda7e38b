#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Reproduces the results of docs/closed_loop.md: five synthetic scenes whose seeds no training run
# uses (5000-5004; bringup/train_vin.sh draws from 1000), four starts each, ten steps, every policy,
# dense and semidense captures; then five large layouts (seeds 5100-5104: 6, 7, 8, 9 and 10 rooms,
# 60 s walks), dense capture. Run after bringup/install.sh has built the project.
#   NBV_CLOSED_LOOP_OUT    output folder (default out/closed_loop)
#   NBV_CLOSED_LOOP_PARTS  which results: "standard large" (default), "standard" or "large"
#   NBV_CLOSED_LOOP_MODEL  the VIN run the vin policy uses (default: the committed vin/models/default)
#   NBV_CLOSED_LOOP_SPREAD starts per scene, spread over its walk (default 4; more narrow the
#                          intervals of the gaps closed, at that many times the time)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
out="$root/${NBV_CLOSED_LOOP_OUT:-out/closed_loop}"
parts="${NBV_CLOSED_LOOP_PARTS:-standard large}"
bin=build/bin
model=(--spread "${NBV_CLOSED_LOOP_SPREAD:-4}")
if [ -n "${NBV_CLOSED_LOOP_MODEL:-}" ]; then model+=(--model "$NBV_CLOSED_LOOP_MODEL"); fi
mkdir -p "$out/scenes"
if [[ " $parts " == *" standard "* ]]; then
  echo "[closed_loop] scenes 5000-5004 in $out/scenes"
  "$bin/nbv_sim" --out "$out/scenes" --seed 5000 --count 5 > "$out/scenes.jsonl"
  scenes=()
  for seed in 5000 5001 5002 5003 5004; do scenes+=(--scene "$out/scenes/$seed"); done
  for mode in dense semidense; do
    echo "[closed_loop] capture mode $mode -> $out/$mode"
    mkdir -p "$out/$mode"
    "$bin/nbv_rollout" "${scenes[@]}" "${model[@]}" --steps 10 --set planner.capture.mode="$mode" \
      --out "$out/$mode" > "$out/$mode/table.md"
    cat "$out/$mode/table.md"
  done
fi
if [[ " $parts " == *" large "* ]]; then
  echo "[closed_loop] large layouts 5100-5104 (6-10 rooms, 60 s walks) in $out/large_scenes"
  mkdir -p "$out/large_scenes" "$out/large"
  scenes=()
  for i in 0 1 2 3 4; do
    seed=$((5100 + i))
    if [ ! -d "$out/large_scenes/$seed" ]; then
      "$bin/nbv_sim" --out "$out/large_scenes/$seed" --seed "$seed" --rooms $((6 + i)) --duration 60 \
        >> "$out/large_scenes.jsonl"
    fi
    scenes+=(--scene "$out/large_scenes/$seed")
  done
  "$bin/nbv_rollout" "${scenes[@]}" "${model[@]}" --steps 10 --set planner.capture.mode=dense \
    --out "$out/large" > "$out/large/table.md"
  cat "$out/large/table.md"
fi
