// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <vector>

#include "geometry/rigid3d.h"
#include "util/random.h"
#include "vin/features/vin_features.h"

namespace nbv::vin {

// The baselines the VIN is compared with, by name, in the one place both nbv_vin eval and the
// planner's policies take them from.
inline constexpr char kCoverageBaseline[] = "coverage";
inline constexpr char kSemidenseEmptinessBaseline[] = "semidense_emptiness";
inline constexpr char kRandomBaseline[] = "random";
// The entity coverage heuristic lives with the entity labels (oracle::EntityCoverageScores).
inline constexpr char kEntityCoverageBaseline[] = "entity_coverage";

// One ray over a candidate's view through the scene field (MarchViewRay), sampled every
// range / steps from the centre out to the range: the sums of the samples' `unknown` and `free`
// evidence (SceneChannel kUnknown, kFree; a sample outside the field's cube counts as wholly
// unknown), the same `unknown` weighted by (distance / range)^2 (a frustum's volume grows so), the
// sample at which it stopped at the first voxel with points (kOccupiedByPoints; 0: none within the
// range), and whether it left the cube before that.
struct ViewRay {
  double unknown = 0, free = 0, unknown_volume = 0;
  int hit_step = 0;
  bool left_field = false;
};

// The rays_per_side^2 rays spread evenly over the view cone of T_world_cam (50 deg half angle,
// tangent-plane grid, about the 120 px pinhole's field of view), 20 samples to 4 m each, in row
// order. `channels`: see CoverageHeuristic. The one ray march of the coverage heuristic and of
// the network's view-ray features.
std::vector<ViewRay> MarchViewRays(const float* channels,
                                   int size,
                                   double half_extent_m,
                                   const geometry::Rigid3d& T_world_voxel,
                                   const geometry::Rigid3d& T_world_cam,
                                   int rays_per_side);
inline constexpr int kViewRaySteps = 20;

// A candidate's view-conditioned evidence (issue 31, the network's optional view-ray branch):
// MarchViewRays summarised, each in [0, 1].
struct ViewRayFeatures {
  enum Index {
    kUnobservedLength,     // mean unknown samples per ray / steps (the coverage heuristic's)
    kFreeLength,           // mean free evidence per ray / steps
    kHitDepthMean,         // mean depth of the first surface / range (1 without one)
    kHitDepthStd,          // its standard deviation over the rays
    kHitFraction,          // rays that reach a surface
    kLeftFieldFraction,    // rays that leave the field first
    kFrontierHitFraction,  // rays that reach a surface through unknown space (>= 1 sample)
    kUnobservedVolume,     // sum of unknown (d / range)^2 over sum of (d / range)^2
    kCount
  };
};
std::vector<std::array<float, ViewRayFeatures::kCount>> ViewRayFeaturesOf(
    const float* channels,
    int size,
    double half_extent_m,
    const geometry::Rigid3d& T_world_voxel,
    const std::vector<geometry::Rigid3d>& T_world_cams,
    int rays_per_side);

// The same rays as an image (issue 31, the network's optional view-ray map): per candidate, each
// ray's evidence in a channel of its own, [Nq][kCount][rays_per_side][rays_per_side] in row order
// (MarchViewRays'), each in [0, 1]: the layout the pooled features average away.
struct ViewRayMap {
  enum Channel {
    kUnobservedLength,  // unknown / steps
    kFreeLength,        // free / steps
    kHitDepth,          // hit_step / steps (1 without a surface)
    kLeftField,         // 1 when the ray left the field before any surface
    kUnobservedVolume,  // unknown_volume / sum of (d / range)^2
    kCount
  };
};
std::vector<float> ViewRayMapOf(const float* channels,
                                int size,
                                double half_extent_m,
                                const geometry::Rigid3d& T_world_voxel,
                                const std::vector<geometry::Rigid3d>& T_world_cams,
                                int rays_per_side);

// The coverage heuristic of the baselines (nbv_vin eval and the planner's `coverage` policy): the
// mean `unknown` evidence (SceneChannel kUnknown) along 9 x 9 rays spread over the candidate's
// view cone (50 deg half angle, about the 120 px pinhole's field of view), sampled every 0.2 m to
// 4 m; a ray stops after the first voxel with points in it (kOccupiedByPoints), and samples outside
// the field's cube count as unknown (the snippet has no evidence there: candidates looking away
// from where the wearer looked see mostly such space). MarchViewRays with 9 x 9 rays. `channels` is
// the field's kNumSceneChannels x size^3 values in [channel][z][y][x] order, the cube spanning [-h,
// h] x [0, 2h] x [-h, h] in the voxel frame. In [0, 1].
double CoverageHeuristic(const float* channels,
                         int size,
                         double half_extent_m,
                         const geometry::Rigid3d& T_world_voxel,
                         const geometry::Rigid3d& T_world_cam);

// The coverage baseline of each candidate: CoverageHeuristic of `field`.
std::vector<double> CoverageScores(const float* channels,
                                   int size,
                                   double half_extent_m,
                                   const geometry::Rigid3d& T_world_voxel,
                                   const std::vector<geometry::Rigid3d>& T_world_cams);

// The semi-dense emptiness baseline of each candidate: the empty share of its projection grid
// (ProjectionStats::kEmptyFraction of its semi-dense statistics).
std::vector<double> SemidenseEmptinessScores(
    const std::vector<std::array<float, ProjectionStats::kCount>>& semidense_stats);

// The random baseline: `count` uniform scores in [0, 1), the next ones of `rng`.
std::vector<double> RandomScores(size_t count, Rng* rng);

}  // namespace nbv::vin
