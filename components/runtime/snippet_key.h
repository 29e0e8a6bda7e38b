// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "components/dds/dds.h"

namespace nbv::components {

// Topics are keyed by (scene id, snippet id).
using SnippetKey = std::pair<std::string, int>;

// Two scenes that share an id are told apart by the hashes of their meshes (ContentSha256): the
// parts of one snippet that name a mesh (`what`, hash; "" names none) must all name the same.
// Returns why they do not, or "" when they agree.
inline std::string MeshMismatch(const SnippetKey& key,
                                const std::vector<std::pair<std::string, std::string>>& parts) {
  const std::pair<std::string, std::string>* first = nullptr;
  for (const auto& part : parts) {
    if (part.second.empty()) continue;
    if (first == nullptr) {
      first = &part;
    } else if (part.second != first->second) {
      return key.first + "/" + std::to_string(key.second) + ": refused: the " + first->first +
             " is of a scene with mesh " + first->second.substr(0, 12) + "..., the " + part.first +
             " of one with mesh " + part.second.substr(0, 12) + "...: two scenes share the id '" +
             key.first + "'; give them distinct ids";
    }
  }
  return "";
}

// A snippet and its scene's calibration come from one source, so they name the same mesh exactly,
// "" included (a scene without a mesh): a snippet without a mesh of a scene id that has one (or the
// reverse) is another scene of the same id. Returns why they disagree, or "".
inline std::string SceneMeshDisagreement(const SnippetKey& key,
                                         const std::string& snippet_mesh_sha256,
                                         const std::string& calibration_mesh_sha256) {
  if (snippet_mesh_sha256 == calibration_mesh_sha256) return "";
  const auto name = [](const std::string& sha256) {
    return sha256.empty() ? std::string("no mesh") : "mesh " + sha256.substr(0, 12) + "...";
  };
  return key.first + "/" + std::to_string(key.second) +
         ": refused: the snippet is of a scene with " + name(snippet_mesh_sha256) +
         ", the scene calibration of one with " + name(calibration_mesh_sha256) +
         ": two scenes share the id '" + key.first + "'; give them distinct ids";
}

// Disposes the instance of `key` on a writer of any snippet-keyed message type.
template <typename Message>
void DisposeSnippet(dds::Writer<Message>* writer, const SnippetKey& key) {
  Message key_sample{};
  key_sample.scene_id = const_cast<char*>(key.first.c_str());
  key_sample.snippet_id = key.second;
  writer->Dispose(key_sample);
}

}  // namespace nbv::components
