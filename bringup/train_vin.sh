#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The VIN experiment, reproducible end to end (docs/vin.md): generate synthetic scenes whose
# settings each scene draws from scene_gen/configs/training_ranges.yaml, label them with the oracle
# into a store with the vin_features block (split by scene: train 70 %, val 15 %, test 15 %), train
# VIN v3 with vin/configs/default.yaml, and evaluate on the test scenes, which training never sees.
# bringup/shifted_benchmark.sh then evaluates the run on settings outside the ranges.
#   bringup/train_vin.sh [OUT=out/vin_experiment]      (build first: bringup/install.sh)
#   NBV_VIN_SCENES  number of scenes (default 300)     NBV_VIN_SEED  first scene seed (default 1000)
#   NBV_VIN_RANGES  generator ranges (default scene_gen/configs/training_ranges.yaml)
#   NBV_VIN_TRAIN_SCENES  train on the first N train scenes only (train_scenes; nested subsets of
#                   one store, the same val and test: a learning curve's points; default all)
# Existing scenes are kept; an interrupted labeling resumes; a finished store is reused.
# Output: OUT/scenes.jsonl (each scene's drawn settings), OUT/run (model.pt, bin_values.pt,
# bins.json, config.json, metrics.jsonl, figures/) and OUT/eval_test.json. To make it the default
# model: cp -r OUT/run/* vin/models/default/.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-out/vin_experiment}"
count="${NBV_VIN_SCENES:-300}"
seed="${NBV_VIN_SEED:-1000}"
ranges="${NBV_VIN_RANGES:-$root/scene_gen/configs/training_ranges.yaml}"
train_scenes="${NBV_VIN_TRAIN_SCENES:-0}"
bin="$root/build/bin"
mkdir -p "$out/scenes"

echo "[train_vin] ${count} synthetic scenes (seeds ${seed}..$((seed + count - 1))) in ${out}/scenes"
"$bin/nbv_sim" --out "$out/scenes" --seed "$seed" --count "$count" --ranges "$ranges" >> "$out/scenes.jsonl" 2> "$out/sim.log"
if [ ! -f "$out/store/manifest.json" ]; then
  args=()
  for ((i = 0; i < count; ++i)); do args+=(--scene "$out/scenes/$((seed + i))"); done
  echo "[train_vin] labeling into ${out}/store (log: ${out}/label.log)"
  "$bin/nbv_label" "${args[@]}" --store "$out/store" --store-blocks vin_features \
    --set store.train_fraction=0.7 --set store.val_fraction=0.15 > "$out/label.jsonl" 2> "$out/label.log"
fi
"$bin/nbv_store" info "$out/store" > "$out/store_info.json"
python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print('[train_vin] store: ' + ', '.join(f'{k} {v[\"samples\"]} snippets / {v[\"scenes\"]} scenes' for k, v in sorted(d['splits'].items())))" "$out/store_info.json"

echo "[train_vin] training (log: ${out}/train.log)"
rm -rf "$out/run"
"$bin/nbv_vin" train --store "$out/store" --out "$out/run" --config "$root/vin/configs/default.yaml" \
  --set train_scenes="$train_scenes" 2> "$out/train.log"
"$bin/nbv_vin" eval --store "$out/store" --model "$out/run" --split test > "$out/eval_test.json"
python3 - "$out/eval_test.json" <<'PY'
import json, sys
table = json.load(open(sys.argv[1]))
print(f"[train_vin] test split ({table['methods'][0]['candidates']} candidates):")
print("| method | Spearman | top-3 | best-pick fraction |\n|---|---|---|---|")
for m in table["methods"]:
    top3 = "" if m["top3_accuracy"] is None else f"{m['top3_accuracy']:.3f}"
    print(f"| {m['method']} | {m['spearman']:.3f} | {top3} | {m['best_pick_fraction']:.3f} |")
model = next(m for m in table["methods"] if m["method"] == "model")
print("[train_vin] the model by stage of the walk (Spearman / best-pick): " + ", ".join(
    f"{s['stage']} {s['spearman']:.3f} / {s['best_pick_fraction']:.3f}" for s in model["by_stage"]))
PY
