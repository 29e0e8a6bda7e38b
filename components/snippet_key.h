// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <utility>

#include "util/random.h"

namespace nbv::components {

// Topics are keyed by (scene id, snippet id).
using SnippetKey = std::pair<std::string, int>;

// Which of `count` workers owns a snippet (mesh_oracle --shard i/N): a stable hash of the key.
inline int ShardOf(const SnippetKey& key, int count) {
  return static_cast<int>(DeriveSeed(HashString(key.first), static_cast<uint64_t>(key.second)) % static_cast<uint64_t>(count));
}

}  // namespace nbv::components
