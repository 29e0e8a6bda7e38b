// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "geometry/rig_frames.h"
#include "geometry/rigid3d.h"

namespace nbv::aria {

// One row of an Aria trajectory. Optional fields are absent (nullopt) when the file has no such
// column or leaves the field empty; they are never filled with zeros.
struct TrajectoryPose {
  int64_t timestamp_us = 0;          // tracking_timestamp_us (device clock)
  geometry::Rigid3d T_world_device;  // tx..tz_world_device, qx..qw_world_device (x,y,z,w order)
  std::optional<Eigen::Vector3d> gravity_world;            // gravity_{x,y,z}_world, m/s^2
  std::optional<Eigen::Vector3d> linear_velocity_device;   // device_linear_velocity_*_device, m/s
  std::optional<Eigen::Vector3d> angular_velocity_device;  // angular_velocity_*_device, rad/s
  std::optional<double> quality_score;
};

struct Trajectory {
  std::string path;
  std::string graph_uid;              // of the first row; "simulated" in ASE
  std::vector<TrajectoryPose> poses;  // in file order; timestamps strictly increase

  double duration_s() const;
  // Median time between rows in Hz (0 for fewer than two rows).
  double median_rate_hz() const;
};

// Reads an ASE trajectory.csv (10 columns) or an MPS closed_loop_trajectory.csv (20 documented
// columns plus any extras); columns are found by header name. Throws ParseError with file and line
// for a missing required column, a non-numeric value, a non-finite or zero quaternion, a
// non-increasing timestamp, or a file without rows.
Trajectory ReadTrajectoryCsv(const std::string& path,
                             double world_bound_m = geometry::kMaxWorldCoordinateM);

}  // namespace nbv::aria
