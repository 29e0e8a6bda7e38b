// SPDX-License-Identifier: Apache-2.0
#include "vin/view_heuristics.h"

#include <cmath>

namespace nbv::vin {
namespace {

constexpr double kViewHalfAngleDeg = 50.0;
constexpr double kViewRangeM = 4.0;

}  // namespace

double CoverageHeuristic(const float* unknown,
                         int size,
                         double half_extent_m,
                         const geometry::Rigid3d& T_world_voxel,
                         const geometry::Rigid3d& T_world_cam) {
  const double h = half_extent_m, cell = 2.0 * h / size,
               min_cos = std::cos(kViewHalfAngleDeg * M_PI / 180.0);
  const Eigen::Vector3d centre = T_world_cam.translation,
                        axis = T_world_cam.RotationMatrix().col(2);
  double sum = 0;
  int count = 0;
  for (int z = 0; z < size; z += 2) {
    for (int y = 0; y < size; y += 2) {
      for (int x = 0; x < size; x += 2) {
        const Eigen::Vector3d v(-h + (x + 0.5) * cell, (y + 0.5) * cell, -h + (z + 0.5) * cell);
        const Eigen::Vector3d ray = T_world_voxel * v - centre;
        const double length = ray.norm();
        if (length > kViewRangeM || length < 1e-6 || ray.dot(axis) < min_cos * length) continue;
        sum += unknown[(static_cast<size_t>(z) * size + y) * size + x];
        ++count;
      }
    }
  }
  return count > 0 ? sum / count : 0.0;
}

}  // namespace nbv::vin
