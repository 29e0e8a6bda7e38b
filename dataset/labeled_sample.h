// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

#include "aria/snippetizer.h"
#include "geometry/camera_model.h"
#include "oracle/oracle_labeler.h"
#include "store/sample.h"
#include "store/store_reader.h"
#include "vin/features/vin_features.h"

namespace nbv::dataset {

// Builds the store sample of a labeled snippet (fields in store/sample_schema.h). `blocks` names
// the optional blocks to include ("depths" needs labels.renders); `features` configures the
// vin_features block. The one encoder of labeled snippets: nbv_label --store and the DDS
// store_writer both call it, so their stores are byte-identical.
// The vin_features block is computed here, not passed in, on purpose: it is a pure function of the
// snippet, the labeled candidates' poses, the camera and `features`, and computing it in the one
// encoder is what guarantees that a block always matches the sample's own points and candidates
// (a caller cannot pass features of another snippet) and that both writers store identical bytes.
store::Sample MakeSample(const aria::Snippet& snippet,
                         const oracle::SnippetLabels& labels,
                         const geometry::CameraModel& camera,
                         const std::vector<std::string>& blocks,
                         const vin::FeatureOptions& features = {});

// A stored sample read back into what its pipeline messages carried: the snippet (point uids,
// exact poses, episode fields from its index), the labels with the whole candidate shell, and the
// candidate camera. The inverse of MakeSample: MakeSample(ReadLabeledSample(s)) with s's blocks
// gives s's bytes (tested), which store_replay relies on. Stage times are not stored (zero).
// Throws ParseError naming shard, key and field for a missing member, a shape that disagrees with
// another, a non-finite value or an unknown name.
struct LabeledSnippet {
  aria::Snippet snippet;
  oracle::SnippetLabels labels;
  geometry::CameraModel camera = geometry::CameraModel::Pinhole(1, 1, 0, 0, 1, 1);
};
LabeledSnippet ReadLabeledSample(const store::LoadedSample& sample);

// The vin_features block of a stored sample read back (the inverse of MakeSample's), with the
// candidate and reference poses it was computed for. `half_extent_m` is the cube's half extent the
// features were computed with (the run's). Throws ParseError naming shard, key and field for a
// missing block or inconsistent shapes.
struct StoredVinFeatures {
  vin::SnippetFeatures features;
  geometry::Rigid3d T_world_reference;
  std::vector<geometry::Rigid3d> T_world_frames;  // the snippet's rig poses
  std::vector<geometry::Rigid3d> T_world_cams;
};
StoredVinFeatures ReadVinFeatures(const store::LoadedSample& sample, double half_extent_m);

}  // namespace nbv::dataset
