// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <map>
#include <string>
#include <vector>

#include "util/parameters.h"

namespace nbv::store {

enum class SplitLevel { kScene, kSnippet };
const EnumNames<SplitLevel>& SplitLevelNames();
std::string ToString(SplitLevel level);
SplitLevel SplitLevelFromString(const std::string& name);  // throws ConfigError

// How the members of the compressed blocks (IsCompressedBlock) are stored: plain .npy, or one zstd
// frame each (`.npy.zst`, level kStoreZstdLevel).
enum class StoreCompression { kNone, kZstd };
const EnumNames<StoreCompression>& StoreCompressionNames();
std::string ToString(StoreCompression compression);

struct StoreOptions {
  int samples_per_shard = 16;
  // kScene (default): a hash of the scene id decides the split, so no scene is in two splits.
  // kSnippet: a hash of the sample key, as the original (scenes leak across splits).
  SplitLevel split_level = SplitLevel::kScene;
  double train_fraction = 0.8;  // the rest goes to val and test
  double val_fraction = 0.1;
  std::vector<std::string> blocks;  // optional blocks to materialise ("depths")
  StoreCompression compression = StoreCompression::kZstd;
  // Signatures of the configurations that produced the samples (e.g. "oracle_config" ->
  // sha256 of its YAML); a store resumes only with the same options and signatures.
  std::map<std::string, std::string> signatures;

  bool Check(std::string* error) const;
};

// Registers store.samples_per_shard, store.split_level, store.train_fraction, store.val_fraction,
// store.blocks, store.compression.
void RegisterParameters(StoreOptions* options, ParameterSet* parameters);

// The split of a sample ("train", "val" or "test") under the options' policy.
std::string SplitOf(const StoreOptions& options,
                    const std::string& scene_id,
                    const std::string& key);

}  // namespace nbv::store
