#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Throughput of the DDS pipeline against the offline labeler on the same scenes.
#   bench/pipeline_bench.sh [SCENES_DIR]     (default: two synthetic scenes generated into a temp dir)
# Both paths use the same decimated-mesh cache (warmed first), 2 threads, and build a store.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="$root/build/bin"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
scenes="${1:-$work/scenes}"
if [ -z "${1:-}" ]; then "$bin/nbv_sim" --out "$scenes" --seed 1 --count 2 > /dev/null 2>&1; fi
export NBV_CACHE_DIR="$work/cache" NBV_DDS_DOMAIN="${NBV_DDS_DOMAIN:-77}" NBV_DDS_TAG="bench$$"
args=()
for dir in "$scenes"/*/; do args+=(--scene "${dir%/}"); done
"$bin/nbv_label" "${args[@]}" --snippets 0:1 --out "$work/warm" > /dev/null 2>&1   # decimate once, cached
t0=$(date +%s.%N)
"$bin/nbv_label" "${args[@]}" --threads 2 --store "$work/offline" > /dev/null 2>&1
t1=$(date +%s.%N)
bash "$root/bringup/label_scenes.sh" "$scenes" "$work/dds" > "$work/dds.log" 2>&1
t2=$(date +%s.%N)
samples=$(/usr/bin/python3 -c "import json;print(json.load(open('$work/offline/manifest.json'))['samples'])")
same=$(cmp -s "$work/offline/manifest.json" "$work/dds/manifest.json" && echo yes || echo no)
/usr/bin/python3 - "$t0" "$t1" "$t2" "$samples" "$same" <<'PY'
import sys
t0, t1, t2, n, same = float(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
offline, dds = n / (t1 - t0), n / (t2 - t1)
print(f"offline nbv_label --store: {n} snippets in {t1 - t0:.1f} s = {offline:.2f} snippets/s")
print(f"DDS pipeline (4 processes): {n} snippets in {t2 - t1:.1f} s = {dds:.2f} snippets/s")
print(f"ratio DDS / offline: {dds / offline:.2f}; identical manifests: {same}")
PY
