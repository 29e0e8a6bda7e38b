#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The shifted benchmark (docs/vin.md, "Shifted benchmark"): scenes whose generator settings lie
# outside the training ranges (scene_gen/configs/training_ranges.yaml), on seeds that training
# never uses (5,000,000 and up; train_vin.sh uses 1000 and up), labeled into one store per setting
# (every scene in its test split) and evaluated with `nbv_vin eval` next to the heuristics.
#   bringup/shifted_benchmark.sh [RUN=vin/models/default] [OUT=out/shifted_benchmark]
#   NBV_SHIFTED_SCENES  scenes per setting, >= 2 (default 10)
#   NBV_SHIFTED_SETTINGS  comma-separated names of the settings to run (default: all)
# Each setting keeps the training ranges for every key it does not shift. Existing scenes and
# finished stores are reused. Output: OUT/<setting>/eval.json and OUT/shifted.json (all settings).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
run="${1:-$root/vin/models/default}"
out="${2:-out/shifted_benchmark}"
count="${NBV_SHIFTED_SCENES:-10}"
bin="$root/build/bin"
ranges="$root/scene_gen/configs/training_ranges.yaml"
if ! [ "$count" -ge 2 ] 2>/dev/null; then
  echo "shifted_benchmark.sh: NBV_SHIFTED_SCENES must be a number >= 2 (got '$count')" >&2
  exit 2
fi

# name|first seed|shifted ranges (YAML entries separated by ';'), each outside the training range.
settings=(
  "dense_clutter|5000000|layout.furniture.clutter: {uniform: [2.5, 3.5]}"
  "short_fast_walks|5001000|walk.duration_s: {uniform: [3.5, 5]};walk.walking_speed_mps: {uniform: [1.0, 1.3]}"
  "large_high_rooms|5002000|layout.floor_plan.min_room_area_m2: {uniform: [22, 28]};layout.floor_plan.max_room_area_m2: {uniform: [30, 40]};layout.floor_plan.min_wall_height_m: {uniform: [3.0, 3.2]};layout.floor_plan.max_wall_height_m: {uniform: [3.3, 3.6]}"
  "sparse_noisy_points|5003000|slam.wall_density_per_m2: {uniform: [5, 12]};slam.floor_density_per_m2: {uniform: [15, 40]};slam.furniture_density_per_m2: {uniform: [80, 200]};slam.clutter_density_per_m2: {uniform: [200, 500]};slam.bearing_std_rad: {uniform: [0.0008, 0.0012]};slam.pixel_noise_px: {uniform: [0.4, 0.6]}"
  "restless_head|5004000|walk.look_around_deg: {uniform: [70, 90]};walk.pause_probability: {uniform: [0.0, 0.2]}"
  "empty_rooms_long_walks|5005000|layout.furnished: {choice: [false]};walk.duration_s: {uniform: [30, 60]}"
)
if [ -n "${NBV_SHIFTED_SETTINGS:-}" ]; then
  chosen=()
  IFS=',' read -ra wanted <<< "$NBV_SHIFTED_SETTINGS"
  for name in "${wanted[@]}"; do
    match=""
    for entry in "${settings[@]}"; do [ "${entry%%|*}" = "$name" ] && match="$entry"; done
    if [ -z "$match" ]; then
      echo "shifted_benchmark.sh: NBV_SHIFTED_SETTINGS names an unknown setting '$name'" >&2
      exit 2
    fi
    chosen+=("$match")
  done
  settings=("${chosen[@]}")
fi

mkdir -p "$out"
for entry in "${settings[@]}"; do
  IFS='|' read -r name seed shifted <<< "$entry"
  dir="$out/$name"
  mkdir -p "$dir/scenes"
  # The training ranges without the shifted keys, then the shifted ranges.
  IFS=';' read -ra entries <<< "$shifted"
  keys=()
  for e in "${entries[@]}"; do keys+=("${e%%:*}"); done
  grep -v -F -f <(printf '%s:\n' "${keys[@]}") "$ranges" > "$dir/ranges.yaml"
  printf '%s\n' "${entries[@]}" >> "$dir/ranges.yaml"
  echo "[shifted] ${name}: ${count} scenes (seeds ${seed}..$((seed + count - 1)))"
  "$bin/nbv_sim" --out "$dir/scenes" --seed "$seed" --count "$count" --ranges "$dir/ranges.yaml" \
    >> "$dir/scenes.jsonl" 2> "$dir/sim.log"
  if [ ! -f "$dir/store/manifest.json" ]; then
    args=()
    for ((i = 0; i < count; ++i)); do args+=(--scene "$dir/scenes/$((seed + i))"); done
    "$bin/nbv_label" "${args[@]}" --store "$dir/store" --store-blocks vin_features \
      --set store.train_fraction=0 --set store.val_fraction=0 > "$dir/label.jsonl" 2> "$dir/label.log"
  fi
  "$bin/nbv_vin" eval --store "$dir/store" --model "$run" --split test > "$dir/eval.json"
done

python3 - "$out" "${settings[@]}" <<'PY'
import json, sys
out, settings = sys.argv[1], [s.split("|")[0] for s in sys.argv[2:]]
tables = {name: json.load(open(f"{out}/{name}/eval.json")) for name in settings}
json.dump(tables, open(f"{out}/shifted.json", "w"), indent=2)
print("| setting | candidates | model Spearman | model best-pick | best heuristic Spearman | best heuristic best-pick |")
print("|---|---|---|---|---|---|")
for name, table in tables.items():
    methods = {m["method"]: m for m in table["methods"]}
    model = methods["model"]
    heuristics = [methods["coverage"], methods["semidense_emptiness"]]
    best_s = max(heuristics, key=lambda m: m["spearman"])
    best_p = max(heuristics, key=lambda m: m["best_pick_fraction"])
    print(f"| {name} | {model['candidates']} | {model['spearman']:.3f} | "
          f"{model['best_pick_fraction']:.3f} | {best_s['spearman']:.3f} ({best_s['method']}) | "
          f"{best_p['best_pick_fraction']:.3f} ({best_p['method']}) |")
PY
