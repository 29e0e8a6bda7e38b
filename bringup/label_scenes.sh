#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Label a directory of scenes into an offline store with the DDS pipeline.
#   bringup/label_scenes.sh SCENES_DIR STORE_DIR        (build first: bringup/install.sh)
# Each subdirectory of SCENES_DIR is a scene (ASE or MPS layout). Runs on DDS domain
# $NBV_DDS_DOMAIN (default 0). An interrupted run resumes the same store when started again.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
[ $# -eq 2 ] || { echo "usage: $0 SCENES_DIR STORE_DIR" >&2; exit 2; }
scenes=""
for dir in "$1"/*/; do scenes="${scenes:+$scenes,}$(cd "$dir" && pwd)"; done
[ -n "$scenes" ] || { echo "$0: no scene directories in $1" >&2; exit 2; }
NBV_ROOT="$root" NBV_SCENES="$scenes" NBV_STORE="$(mkdir -p "$(dirname "$2")" && cd "$(dirname "$2")" && pwd)/$(basename "$2")" \
  "$root/build/bin/nbv_launch" "$root/bringup/label_pipeline.launch.yaml"
