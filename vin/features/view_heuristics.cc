// SPDX-License-Identifier: Apache-2.0
#include "vin/features/view_heuristics.h"

#include <cmath>

namespace nbv::vin {
namespace {

constexpr double kViewHalfAngleDeg = 50.0;
constexpr double kViewRangeM = 4.0;

}  // namespace

double CoverageHeuristic(const float* channels,
                         int size,
                         double half_extent_m,
                         const geometry::Rigid3d& T_world_voxel,
                         const geometry::Rigid3d& T_world_cam) {
  const double spread = std::tan(kViewHalfAngleDeg * M_PI / 180.0);
  const geometry::Rigid3d T_voxel_cam = T_world_voxel.Inverse() * T_world_cam;
  const Eigen::Matrix3d R = T_voxel_cam.RotationMatrix();
  constexpr int kRays = 9, kSteps = 20;
  const size_t voxels = static_cast<size_t>(size) * size * size;
  const float* unknown = channels + kUnknown * voxels;
  const float* occupied = channels + kOccupiedByPoints * voxels;
  double sum = 0;
  for (int j = 0; j < kRays; ++j) {
    for (int i = 0; i < kRays; ++i) {
      const Eigen::Vector3d ray =
          R * Eigen::Vector3d(
                  spread * (2.0 * i / (kRays - 1) - 1), spread * (2.0 * j / (kRays - 1) - 1), 1.0)
                  .normalized();
      for (int k = 1; k <= kSteps; ++k) {
        const Eigen::Vector3d p = T_voxel_cam.translation + ray * (kViewRangeM * k / kSteps);
        int x, y, z;
        if (!VoxelIndices(p, size, half_extent_m, &x, &y, &z)) {
          sum += 1.0;
          continue;
        }
        const size_t v = (static_cast<size_t>(z) * size + y) * size + x;
        sum += unknown[v];
        if (occupied[v] > 0.5f) break;
      }
    }
  }
  return sum / (kRays * kRays * kSteps);
}

std::vector<double> CoverageScores(const float* channels,
                                   int size,
                                   double half_extent_m,
                                   const geometry::Rigid3d& T_world_voxel,
                                   const std::vector<geometry::Rigid3d>& T_world_cams) {
  std::vector<double> scores;
  scores.reserve(T_world_cams.size());
  for (const geometry::Rigid3d& T_world_cam : T_world_cams)
    scores.push_back(CoverageHeuristic(channels, size, half_extent_m, T_world_voxel, T_world_cam));
  return scores;
}

std::vector<double> SemidenseEmptinessScores(
    const std::vector<std::array<float, ProjectionStats::kCount>>& semidense_stats) {
  std::vector<double> scores;
  scores.reserve(semidense_stats.size());
  for (const auto& stats : semidense_stats)
    scores.push_back(stats[ProjectionStats::kEmptyFraction]);
  return scores;
}

std::vector<double> RandomScores(size_t count, Rng* rng) {
  std::vector<double> scores(count);
  for (double& score : scores) score = rng->Uniform();
  return scores;
}

}  // namespace nbv::vin
