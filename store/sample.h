// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <map>
#include <string>
#include <vector>

namespace nbv::store {

// One labeled snippet as the store holds it: a key, and its members `<key>.<field>.npy` plus
// `<key>.meta.json` (field list in sample_schema.h, meta fields in docs/offline_store.md).
struct Sample {
  std::string key;  // "<scene id>_<snippet index, 6 digits>"; no '.', as WebDataset requires
  std::string scene_id;
  int snippet_id = 0;
  std::map<std::string, std::string> members;  // member name -> bytes (sorted: deterministic tars)
};

// The store key of a snippet. Scene ids may not contain '.', '/' or whitespace (ConfigError).
std::string SampleKey(const std::string& scene_id, int snippet_id);

}  // namespace nbv::store
