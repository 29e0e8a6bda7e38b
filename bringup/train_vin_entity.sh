#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The entity VIN experiment (docs/entities.md, "The entity VIN"), reproducible end to end: the
# synthetic scenes of bringup/train_vin.sh (same seeds and ranges, shared with it when both run),
# labeled with the scene and up to 3 entity labels per snippet into a store with the vin_features
# and entities blocks (split by scene as train_vin.sh's: the same held-out test scenes), an entity
# model trained on RRI_e (nbv_vin train --set target=entity) and evaluated on the test scenes next
# to the baselines: the committed scene-level VIN, the entity coverage heuristic, scene coverage
# and random.
#   bringup/train_vin_entity.sh [OUT=out/vin_entity_experiment]   (build first: bringup/install.sh)
#   NBV_VIN_SCENES  number of scenes (default 300)     NBV_VIN_SEED  first scene seed (default 1000)
#   NBV_VIN_RANGES  generator ranges (default scene_gen/configs/training_ranges.yaml)
#   NBV_VIN_SCENE_DIR  where the scenes are (default out/vin_experiment/scenes, train_vin.sh's)
#   NBV_VIN_EPOCHS  training epochs (default: vin/configs/default.yaml's)
#   NBV_BIN_DIR  where the binaries are (default build/bin)
# Existing scenes are kept; a finished store is reused. Output: OUT/run (an entity run directory:
# model.pt, bins.json fitted on the train split's RRI_e, config.json whose shape has
# entity_features, metrics.jsonl, figures/) and OUT/eval_test.json. To make it the committed
# entity model: cp OUT/run/{model.pt,bin_values.pt,bins.json,config.json} vin/models/entity/.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-out/vin_entity_experiment}"
count="${NBV_VIN_SCENES:-300}"
seed="${NBV_VIN_SEED:-1000}"
ranges="${NBV_VIN_RANGES:-$root/scene_gen/configs/training_ranges.yaml}"
scenes="${NBV_VIN_SCENE_DIR:-out/vin_experiment/scenes}"
bin="${NBV_BIN_DIR:-$root/build/bin}"
mkdir -p "$out" "$scenes"

echo "[train_vin_entity] ${count} synthetic scenes (seeds ${seed}..$((seed + count - 1))) in ${scenes}"
"$bin/nbv_sim" --out "$scenes" --seed "$seed" --count "$count" --ranges "$ranges" > "$out/scenes.jsonl" 2> "$out/sim.log"
if [ ! -f "$out/store/manifest.json" ]; then
  args=()
  for ((i = 0; i < count; ++i)); do args+=(--scene "$scenes/$((seed + i))"); done
  echo "[train_vin_entity] labeling scene and entity RRI into ${out}/store (log: ${out}/label.log)"
  "$bin/nbv_label" "${args[@]}" --store "$out/store" --store-blocks vin_features entities \
    --set entities.max_per_snippet=3 \
    --set store.train_fraction=0.7 --set store.val_fraction=0.15 > "$out/label.jsonl" 2> "$out/label.log"
fi
"$bin/nbv_store" info "$out/store" > "$out/store_info.json"
python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print('[train_vin_entity] store: ' + ', '.join(f'{k} {v[\"samples\"]} snippets / {v[\"scenes\"]} scenes' for k, v in sorted(d['splits'].items())))" "$out/store_info.json"

echo "[train_vin_entity] training the entity model (log: ${out}/train.log)"
rm -rf "$out/run"
epochs=()
[ -n "${NBV_VIN_EPOCHS:-}" ] && epochs=(--epochs "$NBV_VIN_EPOCHS")
"$bin/nbv_vin" train --store "$out/store" --out "$out/run" --config "$root/vin/configs/default.yaml" \
  --set target=entity "${epochs[@]}" 2> "$out/train.log"
"$bin/nbv_vin" eval-entities --store "$out/store" --split test --model "$root/vin/models/default" \
  --entity-model "$out/run" > "$out/eval_test.json"
python3 - "$out/eval_test.json" <<'PY'
import json, sys
table = json.load(open(sys.argv[1]))
print(f"[train_vin_entity] test split, RRI_e ({table['methods'][0]['candidates']} entity-candidate pairs):")
print("| method | Spearman | Spearman (seen) | top-3 | best-pick fraction |\n|---|---|---|---|---|")
for m in table["methods"]:
    top3 = "" if m["top3_accuracy"] is None else f"{m['top3_accuracy']:.3f}"
    print(f"| {m['method']} | {m['spearman']:.3f} | {m['spearman_seen']:.3f} | {top3} | {m['best_pick_fraction']:.3f} |")
PY
