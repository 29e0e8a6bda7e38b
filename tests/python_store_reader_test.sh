#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Builds a small store with the real tools and reads it with docs/examples/read_store.py using
# Debian's python3 and python3-numpy.   python_store_reader_test.sh BIN_DIR SOURCE_DIR
set -euo pipefail
bin="$1"
source="$2"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$bin/nbv_sim" --out "$work/scene" --seed 4 --rooms 2 --duration 5 > /dev/null 2>&1
"$bin/nbv_label" --scene "$work/scene" --store "$work/store" --set mesh.cache_dir="$work/cache" > /dev/null 2>&1
"$bin/nbv_store" verify "$work/store" > /dev/null
output=$(/usr/bin/python3 "$source/docs/examples/read_store.py" "$work/store")
echo "$output"
grep -q "summary: 4 samples read by offset, 4 by tar iteration" <<< "$output"
