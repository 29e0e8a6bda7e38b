#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Reproduces the results of docs/closed_loop.md: five synthetic scenes whose seeds no training run
# uses (5000-5004; bringup/train_vin.sh draws from 1000), four starts each, ten steps, every policy,
# dense and semidense captures. Run after bringup/install.sh has built the project.
#   NBV_CLOSED_LOOP_OUT  output folder (default out/closed_loop)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
out="$root/${NBV_CLOSED_LOOP_OUT:-out/closed_loop}"
bin=build/bin
mkdir -p "$out/scenes"
echo "[closed_loop] scenes 5000-5004 in $out/scenes"
"$bin/nbv_sim" --out "$out/scenes" --seed 5000 --count 5 > "$out/scenes.jsonl"
scenes=()
for seed in 5000 5001 5002 5003 5004; do scenes+=(--scene "$out/scenes/$seed"); done
for mode in dense semidense; do
  echo "[closed_loop] capture mode $mode -> $out/$mode"
  mkdir -p "$out/$mode"
  "$bin/nbv_rollout" "${scenes[@]}" --steps 10 --set planner.capture.mode="$mode" \
    --out "$out/$mode" > "$out/$mode/table.md"
  cat "$out/$mode/table.md"
done
