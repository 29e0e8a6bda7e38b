#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Throughput of the DDS pipeline against the offline labeler on the same scenes.
#   bench/pipeline_bench.sh [SCENES_DIR [ROUNDS]]  (default: two synthetic scenes generated into a
#                                                   temp dir; 3 rounds)
# The two paths alternate for ROUNDS rounds, so that a change of the machine's speed during the
# bench (a shared VM's moves by a third over minutes) shows in the per-round ratios instead of
# deciding the one ratio; the summary is the median of the rounds' ratios (each pairs two runs a
# few seconds apart).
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
rounds="${2:-3}"
times=()
for round in $(seq "$rounds"); do
  rm -rf "$work/offline" "$work/dds"
  t0=$(date +%s.%N)
  "$bin/nbv_label" "${args[@]}" --threads 2 --store "$work/offline" > /dev/null 2>&1
  t1=$(date +%s.%N)
  bash "$root/bringup/label_scenes.sh" "$scenes" "$work/dds" > "$work/dds.log" 2>&1
  t2=$(date +%s.%N)
  cmp -s "$work/offline/manifest.json" "$work/dds/manifest.json" || {
    echo "round $round: the stores' manifests differ" >&2
    exit 1
  }
  times+=("$t0,$t1,$t2")
done
samples=$(/usr/bin/python3 -c "import json;print(json.load(open('$work/offline/manifest.json'))['samples'])")
/usr/bin/python3 - "$samples" "${times[@]}" <<'PY'
import statistics, sys
n = int(sys.argv[1])
offline, dds = [], []
for k, triple in enumerate(sys.argv[2:], 1):
    t0, t1, t2 = map(float, triple.split(","))
    offline.append(n / (t1 - t0))
    dds.append(n / (t2 - t1))
    print(f"round {k}: offline nbv_label --store {offline[-1]:.2f} snippets/s, "
          f"DDS pipeline (4 processes) {dds[-1]:.2f} snippets/s, ratio {dds[-1] / offline[-1]:.2f}")
print(f"{n} snippets, identical manifests in every round; medians: offline "
      f"{statistics.median(offline):.2f}, DDS {statistics.median(dds):.2f} snippets/s, "
      f"ratio DDS / offline {statistics.median(d / o for d, o in zip(dds, offline)):.2f}")
PY
