// SPDX-License-Identifier: Apache-2.0
#include "vin/net/vin_inputs.h"

#include <cmath>
#include <cstring>
#include <map>

#include "util/errors.h"
#include "vin/features/view_heuristics.h"

namespace nbv::vin {

VinInputs MakeInputs(const SnippetFeatures& features,
                     int pool_grid,
                     const geometry::Rigid3d& T_world_reference,
                     const std::vector<geometry::Rigid3d>& T_world_frames,
                     const std::vector<geometry::Rigid3d>& T_world_cams) {
  const geometry::Rigid3d T_reference_world = T_world_reference.Inverse();
  const int64_t count = static_cast<int64_t>(T_world_cams.size());
  const auto relative_poses = [&](const std::vector<geometry::Rigid3d>& T_world_x) {
    std::vector<float> poses;
    for (const geometry::Rigid3d& pose : T_world_x) {
      const Eigen::Matrix4d m = (T_reference_world * pose).ToMatrix();
      for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) poses.push_back(static_cast<float>(m(r, c)));
      }
    }
    return poses;
  };
  // Pooled voxel centres relative to the grid's centre, rotated into the reference frame and
  // normalised by the half extent (the original's pos_grid_from_pts_world): each in [-1, 1]^3.
  const SceneField& field = features.field;
  const Eigen::Matrix3d R_reference_world = T_reference_world.RotationMatrix();
  const Eigen::Vector3d grid_centre_world =
      field.T_world_voxel * Eigen::Vector3d(0.0, field.half_extent_m, 0.0);
  std::vector<float> positions;
  for (const Eigen::Vector3d& centre : field.PooledCellCentres(pool_grid)) {
    const Eigen::Vector3d p = R_reference_world *
                              (field.T_world_voxel * centre - grid_centre_world) /
                              field.half_extent_m;
    positions.insert(
        positions.end(),
        {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
  }
  std::vector<float> stats, voxel_stats;
  for (int64_t c = 0; c < count; ++c) {
    stats.insert(
        stats.end(), features.semidense_stats[c].begin(), features.semidense_stats[c].end());
    voxel_stats.insert(
        voxel_stats.end(), features.voxel_stats[c].begin(), features.voxel_stats[c].end());
  }
  const int64_t v = field.size,
                g = static_cast<int64_t>(std::lround(
                    std::sqrt(features.semidense_grids.size() / std::max<int64_t>(1, 3 * count))));
  VinInputs in;
  in.T_rig_cam = torch::tensor(relative_poses(T_world_cams)).reshape({1, count, 4, 4});
  in.T_rig_frames = torch::tensor(relative_poses(T_world_frames)).reshape({1, -1, 4, 4});
  in.token_positions = torch::tensor(positions).reshape({1, -1, 3});
  in.scene_field = torch::tensor(field.channels).reshape({1, kNumSceneChannels, v, v, v});
  in.semidense_stats = torch::tensor(stats).reshape({1, count, 5});
  in.semidense_grid = torch::tensor(features.semidense_grids).reshape({1, count, 3, g, g});
  in.voxel_stats = torch::tensor(voxel_stats).reshape({1, count, 5});
  return in;
}

void AddEntityInputs(const EntityFeatures& entity, VinInputs* inputs) {
  const int64_t v = inputs->scene_field.size(2), count = inputs->T_rig_cam.size(1);
  if (static_cast<int64_t>(entity.box_mask.size()) != v * v * v ||
      static_cast<int64_t>(entity.candidates.size()) != count) {
    throw ConfigError("entity features for " + std::to_string(entity.candidates.size()) +
                      " candidates and " + std::to_string(entity.box_mask.size()) +
                      " voxels, the inputs have " + std::to_string(count) + " and " +
                      std::to_string(v * v * v));
  }
  const torch::Tensor mask = torch::tensor(entity.box_mask).reshape({1, 1, v, v, v});
  inputs->scene_field = torch::cat({inputs->scene_field, mask}, 1);
  std::vector<float> rows;
  for (const auto& row : entity.candidates) rows.insert(rows.end(), row.begin(), row.end());
  inputs->entity_features = torch::tensor(rows).reshape({1, count, EntityFeatures::kCount});
}

void AddViewRayInputs(const RunShape& shape,
                      const SceneField& field,
                      const std::vector<geometry::Rigid3d>& T_world_cams,
                      VinInputs* inputs) {
  const int64_t count = static_cast<int64_t>(T_world_cams.size()), n = shape.view_ray_grid;
  if (shape.view_ray_features > 0) {
    std::vector<float> rows;
    for (const auto& row : ViewRayFeaturesOf(field.channels.data(),
                                             field.size,
                                             field.half_extent_m,
                                             field.T_world_voxel,
                                             T_world_cams,
                                             shape.view_ray_grid))
      rows.insert(rows.end(), row.begin(), row.end());
    inputs->view_rays =
        torch::tensor(rows).reshape({1, count, static_cast<int64_t>(ViewRayFeatures::kCount)});
  }
  if (shape.view_ray_map_channels > 0) {
    inputs->view_ray_map = torch::tensor(ViewRayMapOf(field.channels.data(),
                                                      field.size,
                                                      field.half_extent_m,
                                                      field.T_world_voxel,
                                                      T_world_cams,
                                                      shape.view_ray_grid))
                               .reshape({1, count, ViewRayMap::kCount, n, n});
  }
}

torch::Tensor TensorFromNpy(const NpyArray& array) {
  std::vector<int64_t> shape(array.shape.begin(), array.shape.end());
  static const std::map<std::string, torch::Dtype> kDtypes = {{"<f4", torch::kFloat},
                                                              {"<f8", torch::kDouble},
                                                              {"<i4", torch::kInt},
                                                              {"<i8", torch::kLong},
                                                              {"|u1", torch::kUInt8}};
  const auto dtype = kDtypes.find(array.descriptor);
  if (dtype == kDtypes.end()) {
    throw ConfigError("TensorFromNpy: unsupported dtype '" + array.descriptor + "'");
  }
  torch::Tensor tensor = torch::empty(shape, torch::TensorOptions().dtype(dtype->second));
  std::memcpy(tensor.data_ptr(), array.data.data(), array.data.size());
  return tensor;
}

}  // namespace nbv::vin
