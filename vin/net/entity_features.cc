// SPDX-License-Identifier: Apache-2.0
#include "vin/net/entity_features.h"

#include <algorithm>
#include <cmath>

#include "oracle/depth_renderer.h"
#include "oracle/entity_labels.h"

namespace nbv::vin {

namespace {

std::vector<float> BoxMask(const aria::Entity& entity, const SceneField& field) {
  const size_t size = static_cast<size_t>(field.size);
  std::vector<float> mask(size * size * size, 0.0f);
  const double half_voxel = field.half_extent_m / field.size;
  Eigen::AlignedBox3d grown = entity.box_in_object;
  grown.min().array() -= half_voxel;
  grown.max().array() += half_voxel;
  const geometry::Rigid3d T_object_voxel = entity.T_world_object.Inverse() * field.T_world_voxel;
  for (int z = 0; z < field.size; ++z) {
    for (int y = 0; y < field.size; ++y) {
      for (int x = 0; x < field.size; ++x) {
        if (grown.contains(T_object_voxel * field.VoxelCentre(x, y, z)))
          mask[(static_cast<size_t>(z) * size + y) * size + x] = 1.0f;
      }
    }
  }
  return mask;
}

}  // namespace

EntityFeatures ComputeEntityFeatures(const aria::Entity& entity,
                                     const SceneField& field,
                                     const std::vector<Eigen::Vector3f>& points,
                                     const std::vector<geometry::Rigid3d>& T_world_cams,
                                     const geometry::CameraModel& camera,
                                     int num_threads) {
  const oracle::RenderOptions render;
  const oracle::EntityView view = oracle::ViewOfEntity(
      entity, points, T_world_cams, camera, render.z_near_m, render.z_far_m, num_threads);
  const double scale = 2.0 * field.half_extent_m;
  const oracle::EntityRegion box = oracle::EntityRegion::Of(entity, 0.0);
  const Eigen::Vector3d centre = entity.T_world_object * entity.box_in_object.center();
  EntityFeatures features;
  features.box_mask = BoxMask(entity, field);
  for (size_t c = 0; c < T_world_cams.size(); ++c) {
    const Eigen::Vector3d camera_centre = T_world_cams[c].translation;
    const Eigen::Vector3d to_centre = centre - camera_centre;
    const Eigen::Vector3d forward = T_world_cams[c].RotationMatrix().col(2);
    const double distance = to_centre.norm();
    std::array<float, EntityFeatures::kCount> row{};
    row[EntityFeatures::kInView] = static_cast<float>(view.in_view[c]);
    row[EntityFeatures::kUnobservedInView] = static_cast<float>(view.unobserved_in_view[c]);
    row[EntityFeatures::kObservedShare] = static_cast<float>(view.observed_share);
    row[EntityFeatures::kCentreDistance] = static_cast<float>(distance / scale);
    row[EntityFeatures::kBoxDistance] = static_cast<float>(box.Distance(camera_centre) / scale);
    row[EntityFeatures::kFacing] =
        distance > 0 ? static_cast<float>(forward.dot(to_centre) / distance) : 1.0f;
    row[EntityFeatures::kBoxDiagonal] =
        static_cast<float>(entity.box_in_object.sizes().norm() / scale);
    features.candidates.push_back(row);
  }
  return features;
}

}  // namespace nbv::vin
