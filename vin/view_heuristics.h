// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "geometry/rigid3d.h"

namespace nbv::vin {

// The coverage heuristic of the baselines (nbv_vin eval and the planner's `coverage` policy): the
// mean `unknown` evidence (SceneChannel kUnknown) of the scene-field voxels inside the candidate's
// view cone (50 deg half angle, about the 120 px pinhole's field of view; 4 m range), visiting
// every second voxel per axis. `unknown` is the channel's size^3 values in [z][y][x] order, the
// cube spanning [-h, h] x [0, 2h] x [-h, h] in the voxel frame. 0 when no voxel is in view.
double CoverageHeuristic(const float* unknown,
                         int size,
                         double half_extent_m,
                         const geometry::Rigid3d& T_world_voxel,
                         const geometry::Rigid3d& T_world_cam);

}  // namespace nbv::vin
