#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Throughput of the DDS pipeline across simulated hosts (network namespaces, bringup/netns_hosts.sh)
# with 1, 2 and 4 mesh_oracle workers, each on a host of its own, against the offline labeler on
# the same scenes; every store must equal the offline one. All "hosts" share this machine's cores,
# so the figure is bounded by them: it measures the protocol's overhead, not a cluster's scaling.
# Also prints what a snippet costs on the wire, for estimating larger runs (docs/pipeline.md).
#   bench/multi_host_bench.sh [SCENES_DIR] [WORKER_COUNTS]   (default: two synthetic scenes; "1 2 4")
# Needs root (CAP_NET_ADMIN).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="$root/build/bin"
work=$(mktemp -d)
prefix="nbvb$$"
max_hosts=5
cleanup() { bash "$root/bringup/netns_hosts.sh" down "$prefix" "$max_hosts"; rm -rf "$work"; }
trap cleanup EXIT
scenes="${1:-$work/scenes}"
counts="${2:-1 2 4}"
if [ -z "${1:-}" ]; then "$bin/nbv_sim" --out "$scenes" --seed 1 --count 2 > /dev/null 2>&1; fi
export NBV_CACHE_DIR="$work/cache" NBV_DDS_DOMAIN="${NBV_DDS_DOMAIN:-78}" NBV_DDS_TAG="mhbench$$"
list="" args=()
for dir in "$scenes"/*/; do list="${list:+$list,}${dir%/}"; args+=(--scene "${dir%/}"); done
"$bin/nbv_label" "${args[@]}" --snippets 0:1 --out "$work/warm" > /dev/null 2>&1   # decimate once, cached
t0=$(date +%s.%N)
"$bin/nbv_label" "${args[@]}" --threads 2 --store "$work/offline" --out "$work/labels" > /dev/null 2>&1
t1=$(date +%s.%N)
samples=$(/usr/bin/python3 -c "import json;print(json.load(open('$work/offline/manifest.json'))['samples'])")
echo "offline nbv_label --store: $samples snippets in $(/usr/bin/python3 -c "print(f'{$t1-$t0:.1f}')") s"

on_host() {  # on_host K PROGRAM ARGS...
  local k=$1; shift
  ip netns exec "${prefix}h$k" env NBV_DDS_INTERFACE=eth0 \
    CYCLONEDDS_URI="file://$root/bringup/cyclonedds_network.xml" "$bin/$@"
}
for workers in $counts; do
  bash "$root/bringup/netns_hosts.sh" up "$prefix" $((workers + 1))
  on_host 1 store_writer --set store_dir="$work/dds$workers" > "$work/writer$workers.log" 2>&1 &
  writer=$!
  for k in $(seq 2 $((workers + 1))); do
    on_host "$k" mesh_oracle > "$work/oracle$workers.$k.log" 2>&1 &
  done
  on_host 1 candidate_generator > /dev/null 2>&1 &
  sleep 1   # every worker in the pool before the first snippet
  s0=$(date +%s.%N)
  on_host 1 sensor_replay --set scene_dirs="$list" > /dev/null 2>&1 &
  wait "$writer"
  s1=$(date +%s.%N)
  wait
  same=$(cmp -s "$work/offline/manifest.json" "$work/dds$workers/manifest.json" && echo yes || echo no)
  /usr/bin/python3 - "$workers" "$samples" "$s0" "$s1" "$t0" "$t1" "$same" <<'PY'
import sys
w, n, s0, s1, t0, t1, same = int(sys.argv[1]), int(sys.argv[2]), *map(float, sys.argv[3:7]), sys.argv[7]
print(f"{w} worker host(s): {n} snippets in {s1 - s0:.1f} s = {n / (s1 - s0):.2f} snippets/s "
      f"({(t1 - t0) / (s1 - s0):.2f} x offline); identical manifest: {same}")
PY
  bash "$root/bringup/netns_hosts.sh" down "$prefix" $((workers + 1))
done

# Bytes per snippet on the wire (CDR payload from the IDL's layout and the labeled snippets), the
# inputs of the estimate for larger runs in docs/pipeline.md.
/usr/bin/python3 - "$work/labels" <<'PY'
import json, glob, sys, statistics
rows = [r for f in glob.glob(sys.argv[1] + "/*.jsonl") for r in map(json.loads, open(f)) if "shell" in r]
points = statistics.mean(r["num_semidense_points"] for r in rows)
draws = statistics.mean(r["shell"]["draws"] for r in rows)
kept = statistics.mean(len(r["candidates"]) for r in rows)
snippet = points * 32 + 20 * 64 + 300      # per point: uid 8, xyz 12, two floats 8, count 4
candidates = draws * 57 + kept * 4 + 300   # per draw: pose 56, rejection code 1
labels = kept * 45 + 500                   # per candidate: 4 doubles, count, flag, reason
print(f"per snippet: {points:.0f} semi-dense points, {draws:.0f} shell draws, {kept:.0f} candidates; "
      f"on the wire ~{snippet / 1e3:.0f} kB snippet, {candidates / 1e3:.1f} kB candidates, "
      f"{labels / 1e3:.1f} kB labels")
PY
