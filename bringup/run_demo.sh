#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The README's main command: install what is needed, build, then run the main job end to end on
# the embedded default data (synthetic scenes in ASE format, generated here).
#   NBV_DEMO_SCENES    number of scenes (default 2)       NBV_DEMO_OUT  output folder (default out/demo)
#   NBV_DEMO_SNIPPETS  snippets labeled per scene (default 6)
set -euo pipefail
cd "$(dirname "$0")/.."
bash bringup/install.sh

scenes="${NBV_DEMO_SCENES:-2}"
snippets="${NBV_DEMO_SNIPPETS:-6}"
out="${NBV_DEMO_OUT:-out/demo}"
bin=build/bin
mkdir -p "$out/scenes" "$out/figures" "$out/labels"

echo "[demo] generating ${scenes} synthetic scenes into ${out}/scenes (existing ones are kept)"
"$bin/nbv_sim" --out "$out/scenes" --seed 1 --count "$scenes" > "$out/scenes.jsonl"

# Label the first snippets of every scene into per-scene JSONL files and one offline store. The
# store is rebuilt on every run (stores are immutable; labels are deterministic).
rm -rf "$out/store"
scene_args=()
for dir in "$out"/scenes/*/; do scene_args+=(--scene "${dir%/}"); done
"$bin/nbv_label" "${scene_args[@]}" --snippets "0:${snippets}" --out "$out/labels" --figures "$out/figures/labels" \
  --store "$out/store" > /dev/null
"$bin/nbv_store" verify "$out/store" > /dev/null
"$bin/nbv_store" info "$out/store" > "$out/store_info.json"

for dir in "$out"/scenes/*/; do
  id=$(basename "$dir")
  "$bin/nbv_scene" info "$dir" > "$out/scene_${id}.json"
  "$bin/nbv_scene" topview "$dir" --out "$out/figures/topview_${id}.png" > /dev/null
  python3 - "$out/scene_${id}.json" "$out/labels/${id}.jsonl" <<'PY'
import json, sys
info = json.load(open(sys.argv[1]))
print(f"[demo] scene {info['scene_id']}: {info['snippets']} snippets, {info['points']} points, "
      f"{info['observations']} observations, {info['mesh']['faces']} mesh faces")
for line in open(sys.argv[2]):
    label = json.loads(line)
    if not label["valid"]:
        print(f"[demo]   snippet {label['snippet_id']:3d}: invalid ({label['reason']})")
        continue
    best = max(label["candidates"], key=lambda c: c["rri"])
    print(f"[demo]   snippet {label['snippet_id']:3d}: {len(label['candidates'])} candidates, CD before "
          f"{label['before']['chamfer']:.3f} m^2, oracle best #{best['shell_index']} RRI {best['rri']:.3f}")
PY
done
python3 - "$out/store_info.json" <<'PY'
import json, sys
info = json.load(open(sys.argv[1]))
splits = ", ".join(f"{name} {s['samples']}" for name, s in info["splits"].items())
print(f"[demo] store {info['directory']}: verified, {info['samples']} samples from {info['scenes']} scenes "
      f"({splits}), {info['bytes_per_sample'] / 1e6:.2f} MB per sample, median RRI {info['rri']['median']:.4f}")
PY
echo "[demo] done: ${out}/scene_*.json, labels in ${out}/labels/, store in ${out}/store, figures in ${out}/figures/"
