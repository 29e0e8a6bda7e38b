#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Builds a small store with the real tools and reads it with docs/examples/read_store.py using
# Debian's python3, python3-numpy and python3-zstandard.   python_store_reader_test.sh BIN_DIR SOURCE_DIR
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
# A store with the entities block: RRI_e per candidate and entity.
"$bin/nbv_label" --scene "$work/scene" --snippets 0:2 --store "$work/entity_store" --store-blocks entities \
  --set mesh.cache_dir="$work/cache" --set entities.max_per_snippet=2 --set entities.radius_m=10 > /dev/null 2>&1
"$bin/nbv_store" verify "$work/entity_store" > /dev/null
entity_output=$(/usr/bin/python3 "$source/docs/examples/read_store.py" "$work/entity_store")
echo "$entity_output"
[ "$(grep -c ", entities: 2 (" <<< "$entity_output")" = 2 ]
# The vin_features block, zstd-compressed (the default) and plain: python-zstandard decompresses
# the C++ writer's frames to the very arrays the uncompressed store holds.
for compression in zstd none; do
  "$bin/nbv_label" --scene "$work/scene" --snippets 0:2 --store "$work/vin_$compression" --store-blocks vin_features \
    --set mesh.cache_dir="$work/cache" --set store.compression=$compression > /dev/null 2>&1
  "$bin/nbv_store" verify "$work/vin_$compression" > /dev/null
done
grep -q '"member": "<key>.vin_scene_field.npy.zst"' "$work/vin_zstd/manifest.json"
vin_output=$(/usr/bin/python3 "$source/docs/examples/read_store.py" "$work/vin_zstd")
echo "$vin_output"
[ "$(grep -c ", scene field 6x48x48x48" <<< "$vin_output")" = 2 ]
/usr/bin/python3 - "$source/docs/examples" "$work/vin_zstd" "$work/vin_none" <<'PY'
import sys
import numpy as np
sys.path.insert(0, sys.argv[1])
import read_store
compressed, plain = read_store.Store(sys.argv[2]), read_store.Store(sys.argv[3])
assert any(f.endswith(".npy.zst") for f in compressed.records[0]["members"])
assert not any(f.endswith(".zst") for f in plain.records[0]["members"])
for a, b in zip(compressed.records, plain.records):
    x, y = compressed.load(a), plain.load(b)
    assert sorted(x) == sorted(y), (sorted(x), sorted(y))
    for name in x:
        if name != "meta":
            assert x[name].dtype == y[name].dtype and np.array_equal(x[name], y[name]), name
print("zstd and plain stores hold the same arrays")
PY

# A flipped byte inside a member is refused, not returned.
python3 - "$work/store" <<'PY'
import json, os, sys
store = sys.argv[1]
record = json.loads(open(os.path.join(store, "index.jsonl")).readline())
offset, size, _ = record["members"]["rri.npy"]
path = os.path.join(store, "shards", record["shard"])
data = bytearray(open(path, "rb").read())
data[offset + size - 1] ^= 0x01
open(path, "wb").write(bytes(data))
PY
if /usr/bin/python3 "$source/docs/examples/read_store.py" "$work/store" > "$work/out.txt" 2>&1; then
  echo "the reader returned a changed member"; exit 1
fi
grep -q "rri.npy: SHA-256 does not match the index" "$work/out.txt"
# The plain-tar path refuses it too.
if /usr/bin/python3 - "$source/docs/examples" "$work/store" > "$work/tar.txt" 2>&1 <<'PY'
import json, os, sys
sys.path.insert(0, sys.argv[1])
import read_store
store = read_store.Store(sys.argv[2])
for shard in store.manifest["shards"]:
    for _ in read_store.iterate_tar(store, os.path.join(sys.argv[2], shard["name"])):
        pass
PY
then
  echo "iterate_tar returned a changed member"; exit 1
fi
grep -q "rri.npy: not in the index or SHA-256 does not match" "$work/tar.txt"
# The docs' snippet asserts the store's own format version.
grep -q "manifest\[\"version\"\] == $(python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["version"])' "$work/store/manifest.json")" \
  "$source/docs/offline_store.md"
# So is it by nbv_store export (the C++ reader: export, VIN training and evaluation read through it).
key=$(python3 -c 'import json, sys; print(json.loads(open(sys.argv[1]).readline())["key"])' "$work/store/index.jsonl")
if "$bin/nbv_store" export "$work/store" --key "$key" --out "$work/export" \
    > "$work/export.txt" 2>&1; then
  echo "nbv_store export returned a changed member"; exit 1
fi
grep -q "SHA-256 does not match the index" "$work/export.txt"
