// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <map>
#include <string>
#include <vector>

#include "aria/snippets.h"
#include "geometry/camera_model.h"
#include "oracle/oracle_labeler.h"
#include "vin/vin_features.h"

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

// Builds the sample of a labeled snippet. `blocks` names the optional blocks to include;
// `features` configures the vin_features block.
Sample MakeSample(const aria::Snippet& snippet, const oracle::SnippetLabels& labels, const geometry::CameraModel& camera,
                  const std::vector<std::string>& blocks, const vin::FeatureOptions& features = {});

}  // namespace nbv::store
