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

// The coverage heuristic of the baselines (nbv_vin eval and the planner's `coverage` policy): the
// mean `unknown` evidence (SceneChannel kUnknown) along 9 x 9 rays spread over the candidate's
// view cone (50 deg half angle, about the 120 px pinhole's field of view), sampled every 0.2 m to
// 4 m; a ray stops after the first voxel with points in it (kOccupiedByPoints), and samples outside
// the field's cube count as unknown (the snippet has no evidence there: candidates looking away
// from where the wearer looked see mostly such space). `channels` is the field's kNumSceneChannels
// x size^3 values in [channel][z][y][x] order, the cube spanning [-h, h] x [0, 2h] x [-h, h] in the
// voxel frame. In [0, 1].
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
