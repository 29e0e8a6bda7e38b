// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include "aria/snippetizer.h"
#include "dataset/labeled_sample.h"
#include "geometry/camera_model.h"
#include "oracle/oracle_labeler.h"

namespace nbv::testing {

// A labeled snippet with pseudo-random but deterministic content (from scene id and index), for
// store tests that need many samples without running the oracle.
struct FakeLabeledSnippet {
  aria::Snippet snippet;
  oracle::SnippetLabels labels;
  geometry::CameraModel camera = geometry::CameraModel::Pinhole(50, 50, 59.5, 59.5, 8, 6);
};
FakeLabeledSnippet MakeFakeLabeledSnippet(const std::string& scene_id, int snippet_index);

// MakeSample of the fake snippet (with the optional depths and vin_features blocks when asked).
store::Sample FakeSample(const std::string& scene_id, int snippet_index, bool with_blocks = false);

// A finalised store at `dir` of `samples` fake samples, snippet i of scene "scene<i % scenes>",
// every one in the train split (no val: training validates on train), with the vin_features block.
void WriteFakeTrainStore(const std::string& dir, int samples, int scenes);

}  // namespace nbv::testing
