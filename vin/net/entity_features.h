// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <vector>

#include "aria/entities.h"
#include "geometry/camera_model.h"
#include "geometry/rigid3d.h"
#include "vin/features/vin_features.h"

namespace nbv::vin {

// What conditions the VIN on one entity (docs/entities.md, "The entity VIN"): a scene-field
// channel marking the entity's box, appended after the six SceneChannels, and per-candidate box
// features appended to the head's input. Computed from the points and poses alone, as the rest of
// the features, so that the entity model runs where there is no mesh.
struct EntityFeatures {
  // The order of `candidates`' columns: the network's input order.
  enum Index : int {
    kInView = 0,        // share of the box's surface samples in the candidate's view
    kUnobservedInView,  // of those, the share with no point within 0.1 m (entity coverage)
    kObservedShare,     // share of the box's samples already observed (the same per candidate)
    kCentreDistance,    // camera centre to the box centre, / 4 m (the voxel cube's side)
    kBoxDistance,       // camera centre to the box (0 inside), / 4 m
    kFacing,            // cosine of the angle between the optical axis and the box centre
    kBoxDiagonal,       // the box's diagonal, / 4 m (the same per candidate)
    kCount
  };
  // size^3 values in [z][y][x] order: 1 where the voxel's centre lies in the box grown by half a
  // voxel (so that a box thinner than a voxel still marks one), else 0.
  std::vector<float> box_mask;
  std::vector<std::array<float, kCount>> candidates;
};

// The entity features of `entity` for candidates `T_world_cams` (RDF cameras of `camera`) with the
// snippet's scene field frame and `points` (P_t). Box views use the oracle's depth range (z in
// (1 mm, 20 m)). Deterministic for any num_threads.
EntityFeatures ComputeEntityFeatures(const aria::Entity& entity,
                                     const SceneField& field,
                                     const std::vector<Eigen::Vector3f>& points,
                                     const std::vector<geometry::Rigid3d>& T_world_cams,
                                     const geometry::CameraModel& camera,
                                     int num_threads);

}  // namespace nbv::vin
