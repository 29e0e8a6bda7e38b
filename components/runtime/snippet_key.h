// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <utility>

#include "components/dds/dds.h"

namespace nbv::components {

// Topics are keyed by (scene id, snippet id).
using SnippetKey = std::pair<std::string, int>;

// Disposes the instance of `key` on a writer of any snippet-keyed message type.
template <typename Message>
void DisposeSnippet(dds::Writer<Message>* writer, const SnippetKey& key) {
  Message key_sample{};
  key_sample.scene_id = const_cast<char*>(key.first.c_str());
  key_sample.snippet_id = key.second;
  writer->Dispose(key_sample);
}

}  // namespace nbv::components
