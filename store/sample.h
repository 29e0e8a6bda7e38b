// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "store/sample_schema.h"
#include "store/store_options.h"

namespace nbv::store {

// One labeled snippet as the store holds it: a key, and its members `<key>.<field>.npy` plus
// `<key>.meta.json` (field list in sample_schema.h, meta fields in docs/offline_store.md).
struct Sample {
  std::string key;  // "<scene id>_<snippet index, 6 digits>"; no '.', as WebDataset requires
  std::string scene_id;
  int snippet_id = 0;
  std::map<std::string, std::string> members;  // member name -> bytes (sorted: deterministic tars)
};

// The member name of `field` ("rri") in a sample, without the key: "rri.npy", or "rri.npy.zst"
// for a zstd frame.
std::string NpyMemberName(const std::string& field, bool zstd);
// Whether a store with `compression` holds `field`'s member as a zstd frame: the compressed blocks'
// (IsCompressedBlock) under kZstd.
bool StoredAsZstd(const FieldSpec& field, StoreCompression compression);

// The sample with the members of the compressed blocks (IsCompressedBlock) as zstd frames,
// `<key>.<field>.npy.zst`, under kZstd; unchanged under kNone.
Sample CompressMembers(Sample sample, StoreCompression compression);

// The .npy bytes of `field` ("rri") among a loaded sample's members (named "rri.npy" or, zstd
// compressed, "rri.npy.zst"); nullopt when it has neither. Throws ParseError naming `where` and
// the member for a frame that does not decompress within kMaxDecompressedMemberBytes.
std::optional<std::string> NpyMemberBytes(const std::map<std::string, std::string>& members,
                                          const std::string& field,
                                          const std::string& where);

// The store key of a snippet. Scene ids may not contain '.', '/' or whitespace (ConfigError).
std::string SampleKey(const std::string& scene_id, int snippet_id);

}  // namespace nbv::store
