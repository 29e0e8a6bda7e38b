#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Read an nbv offline store with numpy, the standard library and, for compressed members, zstandard.

    python3 read_store.py STORE_DIR [--split train]

Shows both access paths: random access through index.jsonl offsets (a member is a contiguous byte
range of an uncompressed tar, so it can be memory-mapped), and plain sequential iteration of the
WebDataset-style tar shards. Every read is checked against the store's hash chain (manifest ->
index.jsonl -> each member's SHA-256), so changed bytes raise instead of being returned. Since store
format version 6 the bulky blocks (depths, vin_features) are zstd frames, `<key>.<field>.npy.zst`
(Debian's python3-zstandard decompresses them); the minimal payload stays plain .npy. Prints one
line per sample and a summary.
"""
import argparse
import hashlib
import io
import json
import mmap
import os
import tarfile

import numpy as np


class Store:
    def __init__(self, directory):
        self.directory = directory
        with open(os.path.join(directory, "manifest.json")) as f:
            self.manifest = json.load(f)
        if self.manifest.get("format") != "nbv-store" or self.manifest.get("version") not in (4, 5, 6):
            raise ValueError(f"{directory}: unsupported store (format {self.manifest.get('format')}, "
                             f"version {self.manifest.get('version')}); rebuild it with this version of nbv_label")
        with open(os.path.join(directory, "index.jsonl"), "rb") as f:
            index = f.read()
        if hashlib.sha256(index).hexdigest() != self.manifest["index_sha256"]:
            raise ValueError(f"{directory}/index.jsonl does not match its SHA-256 in the manifest")
        self.records = [json.loads(line) for line in index.decode().splitlines()]
        self._maps = {}

    def split(self, name):
        return [r for r in self.records if r["split"] == name]

    def _member(self, record, field):
        shard = record["shard"]
        if shard not in self._maps:
            f = open(os.path.join(self.directory, "shards", shard), "rb")
            self._maps[shard] = mmap.mmap(f.fileno(), 0, access=mmap.ACCESS_READ)
        offset, size, sha256 = record["members"][field]
        data = self._maps[shard][offset:offset + size]
        if len(data) != size or hashlib.sha256(data).hexdigest() != sha256:
            raise ValueError(f"{shard}: {record['key']}.{field}: SHA-256 does not match the index "
                             "(the shard was modified)")
        return data

    def load(self, record):
        """A sample as a dict: every .npy (or .npy.zst) member as an array, plus 'meta'."""
        sample = {}
        for field in record["members"]:
            data = self._member(record, field)
            if field.endswith(".npy.zst"):
                sample[field[:-8]] = np.load(io.BytesIO(decompress(data, f"{record['key']}.{field}")))
            elif field.endswith(".npy"):
                sample[field[:-4]] = np.load(io.BytesIO(data))
            else:
                sample["meta"] = json.loads(data)
        return sample


# The C++ reader's bound: a frame's header declares its size, and a sane member is far smaller.
MAX_DECOMPRESSED_MEMBER_BYTES = 1 << 30


def decompress(frame, what):
    """One zstd frame that declares its size, bounded before anything is allocated."""
    try:
        import zstandard
    except ImportError:
        raise SystemExit(f"{what} is zstd-compressed: install Debian's python3-zstandard")
    size = zstandard.frame_content_size(frame)
    if size < 0 or size > MAX_DECOMPRESSED_MEMBER_BYTES:
        raise ValueError(f"{what}: the zstd frame declares no size or more than "
                         f"{MAX_DECOMPRESSED_MEMBER_BYTES} bytes")
    return zstandard.ZstdDecompressor().decompress(frame, max_output_size=size)


def iterate_tar(store, path):
    """WebDataset-style iteration: group members by key (text before the first '.'). Each member is
    checked against its SHA-256 in the store's (verified) index, as the random-access path does."""
    expected = {(r["key"], field): sha256 for r in store.records
                for field, (_, _, sha256) in r["members"].items()}
    current, sample = None, {}
    with tarfile.open(path) as tar:
        for member in tar:
            key, field = member.name.split(".", 1)
            data = tar.extractfile(member).read()
            if expected.get((key, field)) != hashlib.sha256(data).hexdigest():
                raise ValueError(f"{path}: {member.name}: not in the index or SHA-256 does not "
                                 "match (the shard was modified)")
            if key != current and sample:
                yield current, sample
                sample = {}
            current = key
            sample[field] = data
    if sample:
        yield current, sample


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("store")
    parser.add_argument("--split", default="train")
    args = parser.parse_args()
    store = Store(args.store)
    records = store.split(args.split) or store.records
    rris = []
    for record in records:
        sample = store.load(record)
        points, rri, valid = sample["points_world"], sample["rri"], sample["candidates_valid"].astype(bool)
        assert points.dtype == np.float32 and points.shape[1] == 3
        assert sample["candidates_T_world_cam"].shape == (rri.shape[0], 3, 4)
        rris.extend(rri[valid].tolist())
        best = int(np.argmax(np.where(valid, rri, -np.inf)))
        line = (f"{record['key']}: {points.shape[0]} points, {rri.shape[0]} candidates, "
                f"best shell #{sample['candidates_shell_index'][best]} rri {rri[best]:.4f}, "
                f"CD before {sample['meta']['before']['chamfer']:.4f}")
        if "entity_rri" in sample:  # the entities block (version 5): RRI_e per candidate and entity
            entity_rri, entities = sample["entity_rri"], sample["meta"]["entities"]
            assert entity_rri.shape == (rri.shape[0], len(entities))
            assert sample["entity_uid"].tolist() == [e["uid"] for e in entities]
            line += f", entities: {len(entities)} (" + ", ".join(
                f"{e['class'] or e['uid']} best rri_e {entity_rri[:, k].max():.4f}"
                if e["status"] == "ok" else f"{e['class'] or e['uid']} {e['status']}"
                for k, e in enumerate(entities)) + ")"
        if "vin_scene_field" in sample:  # the vin_features block (zstd frames since version 6)
            line += f", scene field {'x'.join(map(str, sample['vin_scene_field'].shape))}"
        print(line)
    tar_samples = sum(1 for shard in store.manifest["shards"]
                      for _ in iterate_tar(store, os.path.join(args.store, shard["name"])))
    assert tar_samples == len(store.records), (tar_samples, len(store.records))
    print(f"summary: {len(records)} samples read by offset, {tar_samples} by tar iteration, "
          f"mean valid rri {np.mean(rris):.4f}")


if __name__ == "__main__":
    main()
