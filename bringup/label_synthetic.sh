#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Generate N synthetic scenes (seeds SEED..SEED+N-1) and label them into a store with the DDS pipeline.
#   bringup/label_synthetic.sh OUT_DIR [N=4] [SEED=100]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:?usage: $0 OUT_DIR [N] [SEED]}"
count="${2:-4}"
seed="${3:-100}"
mkdir -p "$out/scenes"
"$root/build/bin/nbv_sim" --out "$out/scenes" --seed "$seed" --count "$count" > /dev/null
rm -rf "$out/store"
"$root/bringup/label_scenes.sh" "$out/scenes" "$out/store"
"$root/build/bin/nbv_store" verify "$out/store"
