// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <map>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <set>
#include <string>

#include "store/sample.h"
#include "store/store_options.h"
#include "util/file_lock.h"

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
//  - Open() on a finalised store of the same options succeeds and writes nothing: Contains() knows
//    its keys, Add() of one of them is a no-op, Add() of another key throws ConfigError (stores are
//    immutable), Finalize() returns the store's summary. What a finalise killed after the manifest
//    left behind (pending/) is removed then, so a restarted writer finishes cleanly.
// Not thread-safe. One writer per store: the writer holds an exclusive lock on `<directory>.lock`
// (beside the store, so that the store's own files stay exactly its data) while it lives, and a
// second writer, in this process or another, is refused with the holder's pid.
class StoreWriter {
 public:
  // Creates `directory`, resumes it, or opens it finalised. Throws ConfigError if it was started
  // or finalised with other options or signatures (naming the one that differs).
  StoreWriter(const std::string& directory, const StoreOptions& options);

  // Returns false (and writes nothing) if the key is already stored. Throws ConfigError for a
  // sample labeled on another mesh than the stored samples of its scene (its meta's mesh_sha256),
  // stored key or not: two scenes that share an id never mix in a store.
  bool Add(const Sample& sample);
  // The mesh (meta mesh_sha256) the stored samples of `scene_id` were labeled on; "" when the store
  // holds no sample of that scene.
  std::string SceneMeshSha256(const std::string& scene_id);
  // Throws ConfigError when the store holds samples of `scene_id` labeled on another mesh than
  // `mesh_sha256` (`what` names the newcomer in the message), and remembers the scene's mesh.
  void CheckSceneMesh(const std::string& scene_id,
                      const std::string& mesh_sha256,
                      const std::string& what);
  bool Contains(const std::string& key) const { return stored_.count(key) > 0; }
  size_t size() const { return stored_.size(); }

  FinalizeSummary Finalize();
  bool finalized() const { return finalized_.has_value(); }

 private:
  void OpenFinalized(const nlohmann::json& wanted);

  std::string directory_;
  StoreOptions options_;
  std::unique_ptr<FileLock> lock_;  // one writer per store: <directory>.lock
  std::set<std::string> stored_;
  std::map<std::string, std::string> scene_meshes_;  // SceneMeshSha256's answers, as found
  std::optional<FinalizeSummary> finalized_;
};

// True if `directory` holds a finalised store (its manifest exists).
bool IsFinalizedStore(const std::string& directory);

}  // namespace nbv::store
