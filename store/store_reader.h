// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <map>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "store/store_options.h"
#include "util/npy.h"

namespace nbv::store {

// Where a member's bytes are in its shard, and their SHA-256 (lowercase hex).
struct MemberRange {
  int64_t offset = 0;
  int64_t size = 0;
  std::string sha256;
};

// One line of index.jsonl.
struct IndexRecord {
  std::string key, scene_id, split, shard;
  int snippet_id = 0;
  std::map<std::string, MemberRange> members;  // field ("rri.npy") -> its bytes in the shard
};

// A loaded sample: its members by field name ("rri.npy", "meta.json").
struct LoadedSample {
  IndexRecord record;
  std::map<std::string, std::string> members;
  // The .npy member `field` ("rri"), decompressed when the store holds it as a zstd frame
  // ("rri.npy.zst"), parsed; throws ParseError if absent.
  NpyArray Array(const std::string& field) const;
  bool Has(const std::string& field) const;  // whether the sample holds `field`, in either form
  // The elements of the .npy member `field`; throws ParseError if absent or not of dtype T.
  template <typename T>
  std::vector<T> Values(const std::string& field) const {
    return NpyValues<T>(Array(field), record.shard + ":" + record.key + "." + field + ".npy");
  }
  const std::string& Meta() const;
};

// Read access to a finalised store: index, splits, samples by key or position. Refuses another
// format version, or a schema it does not know, with a message saying what to rebuild, and an
// index that does not match the manifest's SHA-256. Members are read with one positioned read
// each (shards are uncompressed) and checked against their SHA-256 in the index, so a reader
// never returns bytes that changed after the store was finalised. Versions 4 to 6 are read; the
// compressed members of version 6 are decompressed by LoadedSample::Array. Const methods are
// thread-safe.
class StoreReader {
 public:
  explicit StoreReader(const std::string& directory);
  ~StoreReader();

  const std::string& directory() const { return directory_; }
  const std::vector<IndexRecord>& records() const { return records_; }
  // Positions in records() of a split ("train", "val", "test"), in key order.
  std::vector<size_t> Split(const std::string& split) const;
  // Throws ParseError naming shard, key and member for bytes that do not match their SHA-256 or
  // lie outside the shard.
  LoadedSample Load(size_t position) const;
  LoadedSample Load(const std::string& key) const;  // throws ConfigError for an unknown key
  const nlohmann::json& manifest() const;
  const std::vector<std::string>& blocks() const { return blocks_; }
  // The manifest's options.compression; kNone for stores before version 6, which have none.
  StoreCompression compression() const { return compression_; }

 private:
  std::string directory_;
  std::unique_ptr<nlohmann::json> manifest_;
  std::vector<IndexRecord> records_;
  std::map<std::string, size_t> position_of_;
  std::vector<std::string> blocks_;
  StoreCompression compression_ = StoreCompression::kNone;
};

}  // namespace nbv::store
