// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <vector>

#include "geometry/rigid3d.h"
#include "util/npy.h"
#include "vin/features/vin_features.h"
#include "vin/net/entity_features.h"
#include "vin/net/vin_model.h"
#include "vin/net/vin_run.h"

namespace nbv::vin {

// Network inputs (B = 1) of one snippet from its parameter-free features and candidate poses; the
// one place that turns features into tensors, for training, evaluation and vin_scorer.
// `pool_grid` is the run's G_pool (RunShape), whose voxel-token centres the inputs carry.
// `T_world_frames` are the snippet's rig poses (the trajectory encoder's input).
VinInputs MakeInputs(const SnippetFeatures& features,
                     int pool_grid,
                     const geometry::Rigid3d& T_world_reference,
                     const std::vector<geometry::Rigid3d>& T_world_frames,
                     const std::vector<geometry::Rigid3d>& T_world_cams);

// Conditions `inputs` (B = 1) on one entity for an entity model: its box mask becomes the scene
// field's seventh channel and its per-candidate features the inputs' entity_features. Throws
// ConfigError when the features are not of the inputs' field size and candidates.
void AddEntityInputs(const EntityFeatures& entity, VinInputs* inputs);

// The view-ray inputs a run of `shape` takes (none, the pooled features, the map or both): for
// each candidate, ViewRayFeaturesOf the field as the inputs' view_rays [1, Nq,
// ViewRayFeatures::kCount] and ViewRayMapOf it as view_ray_map [1, Nq, ViewRayMap::kCount, G, G],
// G = shape.view_ray_grid.
void AddViewRayInputs(const RunShape& shape,
                      const SceneField& field,
                      const std::vector<geometry::Rigid3d>& T_world_cams,
                      VinInputs* inputs);

// A parsed .npy array as a tensor of the same dtype and shape.
torch::Tensor TensorFromNpy(const NpyArray& array);

}  // namespace nbv::vin
