#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The README's main command: install what is needed, build, then run the main job end to end on
# the embedded default data (synthetic scenes in ASE format, generated here).
#   NBV_DEMO_SCENES  number of scenes (default 2)     NBV_DEMO_OUT  output folder (default out/demo)
set -euo pipefail
cd "$(dirname "$0")/.."
bash bringup/install.sh

scenes="${NBV_DEMO_SCENES:-2}"
out="${NBV_DEMO_OUT:-out/demo}"
bin=build/bin
mkdir -p "$out/scenes" "$out/figures"

echo "[demo] generating ${scenes} synthetic scenes into ${out}/scenes (existing ones are kept)"
"$bin/nbv_sim" --out "$out/scenes" --seed 1 --count "$scenes" > "$out/scenes.jsonl"

for dir in "$out"/scenes/*/; do
  id=$(basename "$dir")
  "$bin/nbv_scene" info "$dir" > "$out/scene_${id}.json"
  "$bin/nbv_scene" topview "$dir" --out "$out/figures/topview_${id}.png" > /dev/null
  echo "[demo] scene ${id}: $(python3 - "$out/scene_${id}.json" <<'PY'
import json, sys
info = json.load(open(sys.argv[1]))
print(f"{info['snippets']} snippets, {info['points']} points, {info['observations']} observations, "
      f"{info['mesh']['faces']} mesh faces")
PY
)"
done
echo "[demo] done: scene summaries in ${out}/scene_*.json, plan views in ${out}/figures/"
