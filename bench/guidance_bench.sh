#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Live guidance at 10 Hz (docs/guidance.md, "Speed"): a synthetic recording of NBV_BENCH_SECONDS
# (default 600: ten minutes) written in MPS layout without its mesh, replayed at its own pace with
# one update per frame through sensor_replay, candidate_generator, vin_scorer and guidance_server.
#   bash bench/guidance_bench.sh [OUT]     (default out/guidance_bench; the recording is reused)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$root/out/guidance_bench}"
bin="$root/build/bin"
duration="${NBV_BENCH_SECONDS:-600}"
scene="$out/scene_${duration}s"
recording="$out/recording_${duration}s"
mkdir -p "$out"
if [ ! -d "$recording" ]; then
  echo "[guidance_bench] generating a ${duration} s recording" >&2
  "$bin/nbv_sim" --out "$scene" --seed 7000 --rooms 4 --duration "$duration" > /dev/null
  "$bin/nbv_scene" export-mps "$scene" --out "$recording" > /dev/null
fi
"$bin/nbv_bench_guidance" --recording "$recording" --out "$out/run_${duration}s" --stride 1 | tee "$out/run_${duration}s.txt"
