// SPDX-License-Identifier: Apache-2.0
#include "vin/features/view_heuristics.h"

#include <algorithm>
#include <cmath>

namespace nbv::vin {
namespace {

constexpr double kViewHalfAngleDeg = 50.0;
constexpr double kViewRangeM = 4.0;

// Sum of (d / range)^2 over one ray's samples: the unknown volume of a ray that sees nothing.
double RayVolumeWeight() {
  double weight = 0;
  for (int k = 1; k <= kViewRaySteps; ++k)
    weight += static_cast<double>(k * k) / (kViewRaySteps * kViewRaySteps);
  return weight;
}

// One ray's evidence as the map's channels (ViewRayMap), each in [0, 1]: the per-ray values the
// pooled features average too.
std::array<double, ViewRayMap::kCount> NormalizedRay(const ViewRay& ray, double volume_weight) {
  std::array<double, ViewRayMap::kCount> r{};
  r[ViewRayMap::kUnobservedLength] = ray.unknown / kViewRaySteps;
  r[ViewRayMap::kFreeLength] = ray.free / kViewRaySteps;
  r[ViewRayMap::kHitDepth] =
      ray.hit_step > 0 ? static_cast<double>(ray.hit_step) / kViewRaySteps : 1.0;
  r[ViewRayMap::kLeftField] = ray.left_field && ray.hit_step == 0 ? 1.0 : 0.0;
  r[ViewRayMap::kUnobservedVolume] = ray.unknown_volume / volume_weight;
  return r;
}

}  // namespace

std::vector<ViewRay> MarchViewRays(const float* channels,
                                   int size,
                                   double half_extent_m,
                                   const geometry::Rigid3d& T_world_voxel,
                                   const geometry::Rigid3d& T_world_cam,
                                   int rays_per_side) {
  const double spread = std::tan(kViewHalfAngleDeg * M_PI / 180.0);
  const geometry::Rigid3d T_voxel_cam = T_world_voxel.Inverse() * T_world_cam;
  const Eigen::Matrix3d R = T_voxel_cam.RotationMatrix();
  const size_t voxels = static_cast<size_t>(size) * size * size;
  const float* unknown = channels + kUnknown * voxels;
  const float* free = channels + kFree * voxels;
  const float* occupied = channels + kOccupiedByPoints * voxels;
  const int n = rays_per_side;
  std::vector<ViewRay> rays(static_cast<size_t>(n) * n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const double u = n > 1 ? 2.0 * i / (n - 1) - 1 : 0.0, v = n > 1 ? 2.0 * j / (n - 1) - 1 : 0.0;
      const Eigen::Vector3d direction =
          R * Eigen::Vector3d(spread * u, spread * v, 1.0).normalized();
      ViewRay& ray = rays[static_cast<size_t>(j) * n + i];
      for (int k = 1; k <= kViewRaySteps; ++k) {
        const double distance = static_cast<double>(k) / kViewRaySteps;  // of the range
        const Eigen::Vector3d p =
            T_voxel_cam.translation + direction * (kViewRangeM * k / kViewRaySteps);
        int x, y, z;
        if (!VoxelIndices(p, size, half_extent_m, &x, &y, &z)) {
          ray.unknown += 1.0;
          ray.unknown_volume += distance * distance;
          ray.left_field = true;
          continue;
        }
        const size_t voxel = (static_cast<size_t>(z) * size + y) * size + x;
        ray.unknown += unknown[voxel];
        ray.unknown_volume += unknown[voxel] * distance * distance;
        ray.free += free[voxel];
        if (occupied[voxel] > 0.5f) {
          ray.hit_step = k;
          break;
        }
      }
    }
  }
  return rays;
}

std::vector<std::array<float, ViewRayFeatures::kCount>> ViewRayFeaturesOf(
    const float* channels,
    int size,
    double half_extent_m,
    const geometry::Rigid3d& T_world_voxel,
    const std::vector<geometry::Rigid3d>& T_world_cams,
    int rays_per_side) {
  const double volume_weight = RayVolumeWeight();
  std::vector<std::array<float, ViewRayFeatures::kCount>> features;
  features.reserve(T_world_cams.size());
  for (const geometry::Rigid3d& T_world_cam : T_world_cams) {
    const std::vector<ViewRay> rays =
        MarchViewRays(channels, size, half_extent_m, T_world_voxel, T_world_cam, rays_per_side);
    double unknown = 0, free = 0, depth = 0, depth2 = 0, hits = 0, left = 0, frontier = 0,
           volume = 0;
    for (const ViewRay& ray : rays) {
      const std::array<double, ViewRayMap::kCount> r = NormalizedRay(ray, volume_weight);
      unknown += r[ViewRayMap::kUnobservedLength];
      free += r[ViewRayMap::kFreeLength];
      depth += r[ViewRayMap::kHitDepth];
      depth2 += r[ViewRayMap::kHitDepth] * r[ViewRayMap::kHitDepth];
      hits += ray.hit_step > 0;
      left += r[ViewRayMap::kLeftField];
      frontier += ray.hit_step > 0 && ray.unknown >= 1.0;
      volume += r[ViewRayMap::kUnobservedVolume];
    }
    const double count = static_cast<double>(rays.size());
    const double mean_depth = depth / count;
    std::array<float, ViewRayFeatures::kCount> f{};
    f[ViewRayFeatures::kUnobservedLength] = static_cast<float>(unknown / count);
    f[ViewRayFeatures::kFreeLength] = static_cast<float>(free / count);
    f[ViewRayFeatures::kHitDepthMean] = static_cast<float>(mean_depth);
    f[ViewRayFeatures::kHitDepthStd] =
        static_cast<float>(std::sqrt(std::max(0.0, depth2 / count - mean_depth * mean_depth)));
    f[ViewRayFeatures::kHitFraction] = static_cast<float>(hits / count);
    f[ViewRayFeatures::kLeftFieldFraction] = static_cast<float>(left / count);
    f[ViewRayFeatures::kFrontierHitFraction] = static_cast<float>(frontier / count);
    f[ViewRayFeatures::kUnobservedVolume] = static_cast<float>(volume / count);
    features.push_back(f);
  }
  return features;
}

std::vector<float> ViewRayMapOf(const float* channels,
                                int size,
                                double half_extent_m,
                                const geometry::Rigid3d& T_world_voxel,
                                const std::vector<geometry::Rigid3d>& T_world_cams,
                                int rays_per_side) {
  const double volume_weight = RayVolumeWeight();
  const size_t rays_per_view = static_cast<size_t>(rays_per_side) * rays_per_side;
  std::vector<float> map(T_world_cams.size() * ViewRayMap::kCount * rays_per_view);
  float* out = map.data();
  for (const geometry::Rigid3d& T_world_cam : T_world_cams) {
    const std::vector<ViewRay> rays =
        MarchViewRays(channels, size, half_extent_m, T_world_voxel, T_world_cam, rays_per_side);
    for (size_t r = 0; r < rays_per_view; ++r) {
      const std::array<double, ViewRayMap::kCount> channel = NormalizedRay(rays[r], volume_weight);
      for (int c = 0; c < ViewRayMap::kCount; ++c)
        out[c * rays_per_view + r] = static_cast<float>(channel[static_cast<size_t>(c)]);
    }
    out += ViewRayMap::kCount * rays_per_view;
  }
  return map;
}

double CoverageHeuristic(const float* channels,
                         int size,
                         double half_extent_m,
                         const geometry::Rigid3d& T_world_voxel,
                         const geometry::Rigid3d& T_world_cam) {
  constexpr int kRays = 9;
  double sum = 0;
  for (const ViewRay& ray :
       MarchViewRays(channels, size, half_extent_m, T_world_voxel, T_world_cam, kRays))
    sum += ray.unknown;
  return sum / (kRays * kRays * kViewRaySteps);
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
