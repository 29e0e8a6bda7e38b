#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# How good mesh-free guidance is (docs/guidance.md, "How good it is"): 21 held-out synthetic
# scenes (seeds 5000+, never used for training: bringup/train_vin.sh draws 1000..1299), 7 of each
# kind — one room, four rooms, dense clutter — graded with their GT meshes by `nbv_guide eval`.
#   bash bench/guidance_eval.sh [OUT]     (default out/guidance_eval; scenes are kept and reused)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$root/out/guidance_eval}"
bin="$root/build/bin"
per_kind="${NBV_EVAL_SCENES_PER_KIND:-7}"
mkdir -p "$out"
args=()
generate() {  # kind, first seed, nbv_sim options...
  local kind=$1 seed=$2
  shift 2
  if [ ! -d "$out/$kind/$((seed + per_kind - 1))" ]; then
    echo "[guidance_eval] generating ${per_kind} ${kind} scenes (seeds ${seed}..)" >&2
    "$bin/nbv_sim" --out "$out/$kind" --seed "$seed" --count "$per_kind" "$@" > /dev/null
  fi
  for ((i = 0; i < per_kind; ++i)); do args+=(--scene "$out/$kind/$((seed + i))" --kind "$kind"); done
}
generate one_room 5000 --rooms 1
generate four_rooms 5100 --rooms 4
generate dense_clutter 5200 --clutter high
"$bin/nbv_guide" eval "${args[@]}" --out "$out/eval.jsonl" | tee "$out/eval.txt"
