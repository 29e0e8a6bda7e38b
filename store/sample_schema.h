// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

namespace nbv::store {

// The store's format version. Any change to the layout or to a field bumps it; readers refuse
// other versions ("rebuild the store with this version of nbv_label").
// 2: per-member SHA-256 in the index, split file hashes. 3: point uids and the whole candidate
// shell, so that a sample holds everything its pipeline messages carried (store_replay republishes
// them). 4: the RGB extrinsic of the snippet (T_rig_rgb_qt), and vin_features on a voxel grid
// anchored at the last RGB pose. 5: the optional entities block (per-entity RRI_e; a version 4
// store is a version 5 store without it, and stays readable). 6: the members of the bulky optional
// blocks may be zstd frames, `<key>.<field>.npy.zst` (manifest options.compression); a version 4
// or 5 store is a version 6 store without compression, and stays readable.
constexpr int kStoreFormatVersion = 6;
constexpr int kOldestReadableStoreVersion = 4;

// The zstd level of compressed members: measured on the scene field (docs/offline_store.md), a
// higher level costs more labeling time than the bytes it saves are worth.
constexpr int kStoreZstdLevel = 3;
// The most bytes a compressed member may declare it decompresses to: a frame's header is outside
// data, and the largest member of a sane sample (60 depth maps) is a few tens of MB.
constexpr size_t kMaxDecompressedMemberBytes = size_t{1} << 30;

// One .npy member of a sample: `<key>.<name>.npy`. Shapes use symbolic sizes: N = semi-dense
// points, F = frames (20), S = shell draws, C = kept candidates, H x W = candidate image size,
// E = labeled entities.
struct FieldSpec {
  std::string name;
  std::string dtype;               // numpy descriptor, e.g. "<f4"
  std::vector<std::string> shape;  // e.g. {"N", "3"}
  std::string block;  // "snippet", "candidates", "oracle" (minimal payload) or an optional block
  std::string description;
};

// Every field of the current format version. Optional blocks: "depths", "vin_features",
// "entities".
const std::vector<FieldSpec>& SampleFields();
// The optional blocks a store may declare in its manifest.
const std::vector<std::string>& OptionalBlocks();
bool IsOptionalBlock(const std::string& block);
// Whether a store with compression compresses a block's members: the bulky optional blocks
// (depths, vin_features). The minimal payload stays plain .npy, so it can be memory-mapped.
bool IsCompressedBlock(const std::string& block);

}  // namespace nbv::store
