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

for dir in "$out"/scenes/*/; do
  id=$(basename "$dir")
  "$bin/nbv_scene" info "$dir" > "$out/scene_${id}.json"
  "$bin/nbv_scene" topview "$dir" --out "$out/figures/topview_${id}.png" > /dev/null
  "$bin/nbv_label" --scene "$dir" --snippets "0:${snippets}" --out "$out/labels/${id}.jsonl" \
    --figures "$out/figures/labels_${id}" > /dev/null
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
echo "[demo] done: ${out}/scene_*.json, labels in ${out}/labels/, figures in ${out}/figures/"
