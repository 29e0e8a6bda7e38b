// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "geometry/rigid3d.h"
#include "scene_gen/scene_layout.h"
#include "util/random.h"

namespace nbv::scene_gen {

struct WalkOptions {
  double duration_s = 45.0;       // length of the recording
  double frame_rate_hz = 10.0;    // ASE trajectories are 10 Hz
  double min_eye_height_m = 1.5;  // eye height is drawn per scene in [min, max]
  double max_eye_height_m = 1.75;
  double walking_speed_mps = 0.6;   // mean speed while walking
  double clearance_m = 0.3;         // the device never comes closer to the mesh
  double planning_margin_m = 0.12;  // extra 2D clearance the planner keeps on top of clearance_m
  double grid_resolution_m = 0.05;  // of the 2D planning grid
  double look_around_deg = 35.0;    // amplitude of the slow head yaw sweeps
  double pause_probability = 0.6;   // at each look-around point

  bool Check(std::string* error) const;
};

struct WalkFrame {
  int64_t timestamp_us = 0;
  // The walker's head in Aria's raw axes: x down, y left, z along the gaze when upright.
  geometry::Rigid3d T_world_head;
};

// An egocentric walk-through: look-around points in every reachable room, joined through the
// doors by A* paths on a 2D grid that keeps clearance_m + planning_margin_m from walls and
// furniture, smoothed, walked at a varying speed with pauses, with natural head yaw / pitch /
// roll. Throws ConfigError when the scene has no walkable space.
std::vector<WalkFrame> PlanWalk(const SceneGeometry& scene, const WalkOptions& options, Rng* rng);

}  // namespace nbv::scene_gen
