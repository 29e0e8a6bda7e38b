// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <set>
#include <string>

#include "store/sample.h"
#include "store/store_options.h"

namespace nbv::store {

struct FinalizeSummary {
  size_t samples = 0, shards = 0;
  std::map<std::string, size_t> per_split;
};

// Writes an offline store (docs/offline_store.md). Crash-safe and resumable:
//  - Add() makes a sample durable before it returns: it is written as its own small tar under
//    pending/, fsynced and renamed into place. Only then does it count as stored (the DDS
//    store_writer acknowledges a sample at that point).
//  - Open() on an unfinalised store resumes it: every pending sample is kept, half-written
//    temporaries are removed, and Add() of a stored key is a no-op, so nothing is duplicated.
//  - Finalize() packs the pending samples, sorted by key, into shards of samples_per_shard, writes
//    index, splits and provenance, and last the manifest: the store exists once the manifest does,
//    and is never modified again. Shard and manifest bytes depend only on the samples and options,
//    not on the order samples arrived in.
// Not thread-safe: one writer per store.
class StoreWriter {
 public:
  // Creates `directory` or resumes it. Throws ConfigError if it holds a finalised store, or
  // if it was started with other options or signatures (naming the one that differs).
  StoreWriter(const std::string& directory, const StoreOptions& options);

  // Returns false (and writes nothing) if the key is already stored.
  bool Add(const Sample& sample);
  bool Contains(const std::string& key) const { return stored_.count(key) > 0; }
  size_t size() const { return stored_.size(); }

  FinalizeSummary Finalize();

 private:
  std::string directory_;
  StoreOptions options_;
  std::set<std::string> stored_;
};

// True if `directory` holds a finalised store (its manifest exists).
bool IsFinalizedStore(const std::string& directory);

}  // namespace nbv::store
