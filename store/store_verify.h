// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

namespace nbv::store {

// A problem found by VerifyStore: where (shard, key) and what.
struct StoreProblem {
  std::string shard;  // may be empty (manifest, index)
  std::string key;    // may be empty
  std::string message;
};

// Checks a finalised store end to end: the manifest (format, version, schema), the index, every
// shard's SHA-256 and tar structure (a truncated shard or corrupt header), every member against the
// index and the schema (dtype, rank, consistent N / C / F per sample, parsable meta.json), missing
// members of required and declared blocks, duplicate keys, and pending files an interrupted
// finalise left behind. Returns all problems found.
std::vector<StoreProblem> VerifyStore(const std::string& directory);

}  // namespace nbv::store
