#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The README's main command: install what is needed, build, then run the main job end to end on the
# embedded default data: synthetic scenes in ASE format, labeled by the DDS pipeline (sensor_replay
# -> candidate_generator -> mesh_oracle -> store_writer, as independent processes) into a verified
# offline store, while vin_scorer scores every snippet's candidates with the default model and
# next_view_listener prints the VIN's pick next to the oracle's best.
#   NBV_DEMO_SCENES  number of scenes (default 2)        NBV_DEMO_OUT  output folder (default out/demo)
#   NBV_DDS_DOMAIN   DDS domain of the run (default 42)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
bash bringup/install.sh

scenes="${NBV_DEMO_SCENES:-2}"
out="$root/${NBV_DEMO_OUT:-out/demo}"
bin=build/bin
py=/usr/bin/python3
export NBV_DDS_DOMAIN="${NBV_DDS_DOMAIN:-42}" NBV_DDS_TAG="demo$$"
mkdir -p "$out/scenes" "$out/figures"

echo "[demo] generating ${scenes} synthetic scenes into ${out}/scenes (existing ones are kept)"
"$bin/nbv_sim" --out "$out/scenes" --seed 1 --count "$scenes" > "$out/scenes.jsonl"
for dir in "$out"/scenes/*/; do
  id=$(basename "$dir")
  "$bin/nbv_scene" info "$dir" > "$out/scene_${id}.json"
  "$bin/nbv_scene" topview "$dir" --out "$out/figures/topview_${id}.png" > /dev/null
  $py - "$out/scene_${id}.json" <<'PY'
import json, sys
info = json.load(open(sys.argv[1]))
print(f"[demo] scene {info['scene_id']}: {info['snippets']} snippets, {info['points']} points, "
      f"{info['observations']} observations, {info['mesh']['faces']} mesh faces")
PY
done

echo "[demo] labeling every snippet with the DDS pipeline (log: ${out}/pipeline.log), scoring it with the VIN"
rm -rf "$out/store"   # stores are immutable; labels are deterministic, so a rerun rebuilds the same store
export CYCLONEDDS_URI="file://$root/bringup/cyclonedds_loopback.xml"
total=$($py -c "import json,sys; print(sum(json.load(open(f))['snippets'] for f in sys.argv[1:]))" "$out"/scene_*.json)
timeout 30 "$bin/nbv_topic" echo nbv/oracle_labels --count 3 > "$out/oracle_labels_echo.txt" 2>/dev/null &
echo_pid=$!
# vin_scorer (the committed default model) and a subscriber that puts its pick next to the oracle's.
# GOMP_SPINCOUNT: see docs/vin.md, "Latency".
GOMP_SPINCOUNT=20000 "$bin/vin_scorer" --params bringup/params/pipeline.yaml > "$out/vin_scorer.log" 2>&1 &
scorer_pid=$!
timeout 300 "$bin/next_view_listener" --set count="$total" --set compare_with_oracle=true \
  > "$out/next_views.txt" 2> "$out/next_view_listener.log" &
listener_pid=$!
# Snippets leave the bus once stored, so the scorer must be subscribed before the first one is
# published: wait for its model line (logged once its readers exist).
for _ in $(seq 1 600); do
  grep -q "msg=model " "$out/vin_scorer.log" 2>/dev/null && break
  kill -0 "$scorer_pid" 2>/dev/null || { cat "$out/vin_scorer.log"; kill "$listener_pid" 2>/dev/null; exit 1; }
  sleep 0.1
done
start=$(date +%s)
bash bringup/label_scenes.sh "$out/scenes" "$out/store" > "$out/pipeline.log" 2>&1 \
  || { tail -n 30 "$out/pipeline.log"; kill "$scorer_pid" "$listener_pid" 2>/dev/null; exit 1; }
echo "[demo] pipeline done in $(( $(date +%s) - start )) s; first labels seen on nbv/oracle_labels:"
wait "$echo_pid" || true
cut -c1-160 "$out/oracle_labels_echo.txt" | sed 's/^/[demo]   /'
wait "$listener_pid" || true
kill "$scorer_pid" 2>/dev/null || true
wait "$scorer_pid" 2>/dev/null || true
echo "[demo] VIN next views (nbv/vin_scores) next to the oracle's best (all ${total} in ${out}/next_views.txt):"
head -n 4 "$out/next_views.txt" | sed 's/^/[demo]   /'
tail -n 1 "$out/next_views.txt" | sed 's/^/[demo]   /'

"$bin/nbv_store" verify "$out/store" > /dev/null
"$bin/nbv_store" info "$out/store" > "$out/store_info.json"
$py - "$out/store_info.json" "$out/store" <<'PY'
import json, os, sys
info = json.load(open(sys.argv[1]))
splits = ", ".join(f"{name} {s['samples']}" for name, s in info["splits"].items())
print(f"[demo] store {sys.argv[2]}: verified, {info['samples']} samples from {info['scenes']} scenes "
      f"({splits}), {info['bytes_per_sample'] / 1e6:.2f} MB per sample, median RRI {info['rri']['median']:.4f}")
PY

# Diagnostic figures of the oracle for the first snippets of the first scene.
first=$(ls -d "$out"/scenes/*/ | head -n 1)
"$bin/nbv_label" --scene "${first%/}" --snippets 0:2 --out "$out/labels_first_scene.jsonl" --figures "$out/figures/labels" \
  > /dev/null 2>&1
# A short closed-loop demo (docs/closed_loop.md): every policy, 5 steps, from four snippets spread
# over the first scene.
echo "[demo] closed loop on scene $(basename "$first"): every policy, 5 steps from 4 starts (figures in ${out}/closed_loop/)"
"$bin/nbv_rollout" --scene "${first%/}" --steps 5 --out "$out/closed_loop" 2> "$out/closed_loop.log" \
  | sed 's/^/[demo]   /'
# Focus on one object (docs/entities.md): from the first start, the nearest object it sees; the
# oracle greedy on that object's RRI_e, its heuristic, and the scene-level VIN and random beside.
echo "[demo] focus on the object nearest the first start: 5 steps (figures in ${out}/focus/)"
"$bin/nbv_rollout" --scene "${first%/}" --starts 0:1 --steps 5 --focus near:1 \
  --policies oracle,entity_coverage,vin,random --out "$out/focus" 2> "$out/focus.log" \
  | sed 's/^/[demo]   /' || { cat "$out/focus.log"; exit 1; }
python3 -c 'import json, sys; f = json.loads(open(sys.argv[1]).readline())["focus"]; print("[demo]   (focus: object %d, %s)" % (f["uid"], f["class"] or "unnamed"))' "$out/focus/episodes.jsonl"
# The 3D page (docs/viewer.md) of the first start: its candidates, labels, VIN scores and rollouts.
"$bin/nbv_view" --scene "${first%/}" --snippet 0 --rollout "$out/closed_loop" --out "$out/viewer/snippet_0.html" \
  2> "$out/viewer.log" > /dev/null || { cat "$out/viewer.log"; exit 1; }
# Next-view guidance on a recording without a mesh (docs/guidance.md): the second scene written in
# MPS layout, its mesh left out; replayed at 4x its own pace through sensor_replay,
# candidate_generator, vin_scorer and guidance_server (bringup/guidance.launch.yaml).
second=$(ls -d "$out"/scenes/*/ | sed -n 2p)
second=${second:-$first}
rm -rf "$out/recording"
"$bin/nbv_scene" export-mps "${second%/}" --out "$out/recording" > /dev/null
port="${NBV_GUIDANCE_PORT:-8765}"
echo "[demo] guidance on ${out}/recording (MPS layout, no mesh), live page on http://127.0.0.1:${port}/ while it runs; first recommendations:"
NBV_ROOT="$root" NBV_SCENES="$out/recording" NBV_SPEED=4 NBV_GUIDANCE_PORT="$port" \
  "$bin/nbv_launch" bringup/guidance.launch.yaml > "$out/guidance.log" 2>&1 &
launch_pid=$!
timeout 60 "$bin/nbv_topic" echo nbv/next_view --count 4 --json > "$out/next_view_echo.txt" 2>/dev/null || true
wait "$launch_pid" || { tail -n 20 "$out/guidance.log"; exit 1; }
"$bin/nbv_guide" --scene "$out/recording" --snippets 0:4 2> /dev/null | sed 's/^/[demo]   /'
echo "[demo] done: scenes in ${out}/scenes, store in ${out}/store, figures in ${out}/figures/"
echo "[demo] open in a browser (3D view of snippet 0, its candidates and the rollouts): ${out}/viewer/snippet_0.html"
