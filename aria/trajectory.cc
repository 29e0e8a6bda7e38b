// SPDX-License-Identifier: Apache-2.0
#include "aria/trajectory.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "geometry/rig_frames.h"
#include "util/csv_reader.h"
#include "util/errors.h"
#include "util/statistics.h"

namespace nbv::aria {
namespace {

// Reads a 3-vector whose three columns are all present and non-empty, else nullopt.
std::optional<Eigen::Vector3d> OptionalVector(const CsvReader& csv, const int (&columns)[3]) {
  Eigen::Vector3d value;
  for (int i = 0; i < 3; ++i) {
    const std::optional<double> component = csv.OptionalDouble(columns[i]);
    if (!component) return std::nullopt;
    value[i] = *component;
  }
  return value;
}

}  // namespace

double Trajectory::duration_s() const {
  if (poses.size() < 2) return 0.0;
  return (poses.back().timestamp_us - poses.front().timestamp_us) * 1e-6;
}

double Trajectory::median_rate_hz() const {
  if (poses.size() < 2) return 0.0;
  std::vector<int64_t> steps;
  steps.reserve(poses.size() - 1);
  for (size_t i = 1; i < poses.size(); ++i)
    steps.push_back(poses[i].timestamp_us - poses[i - 1].timestamp_us);
  return 1e6 / static_cast<double>(UpperMedian(std::move(steps)));
}

Trajectory ReadTrajectoryCsv(const std::string& path, double world_bound_m) {
  CsvReader csv(path);
  const int timestamp = csv.RequireColumn("tracking_timestamp_us");
  const int graph_uid = csv.Column("graph_uid");
  const int position[3] = {csv.RequireColumn("tx_world_device"),
                           csv.RequireColumn("ty_world_device"),
                           csv.RequireColumn("tz_world_device")};
  const int quaternion[4] = {csv.RequireColumn("qx_world_device"),
                             csv.RequireColumn("qy_world_device"),
                             csv.RequireColumn("qz_world_device"),
                             csv.RequireColumn("qw_world_device")};
  const int gravity[3] = {
      csv.Column("gravity_x_world"), csv.Column("gravity_y_world"), csv.Column("gravity_z_world")};
  const int linear_velocity[3] = {csv.Column("device_linear_velocity_x_device"),
                                  csv.Column("device_linear_velocity_y_device"),
                                  csv.Column("device_linear_velocity_z_device")};
  const int angular_velocity[3] = {csv.Column("angular_velocity_x_device"),
                                   csv.Column("angular_velocity_y_device"),
                                   csv.Column("angular_velocity_z_device")};
  const int quality = csv.Column("quality_score");

  Trajectory trajectory;
  trajectory.path = path;
  while (csv.Next()) {
    TrajectoryPose pose;
    pose.timestamp_us = csv.Int64(timestamp);
    if (trajectory.poses.empty() && graph_uid != CsvReader::kAbsent) {
      trajectory.graph_uid = std::string(csv.String(graph_uid));
    }
    Eigen::Vector3d t;
    for (int i = 0; i < 3; ++i) {
      t[i] = csv.Double(position[i]);
      if (!std::isfinite(t[i])) csv.Fail(position[i], "non-finite pose");
      if (std::abs(t[i]) > world_bound_m)
        csv.Fail(position[i], geometry::OutsideWorldMessage(t[i], world_bound_m));
    }
    double q[4];
    for (int i = 0; i < 4; ++i) {
      q[i] = csv.Double(quaternion[i]);
      if (!std::isfinite(q[i])) csv.Fail(quaternion[i], "non-finite pose");
    }
    const Eigen::Quaterniond rotation = geometry::QuaternionFromXyzw(q[0], q[1], q[2], q[3]);
    if (rotation.norm() < 1e-6) csv.Fail(quaternion[3], "zero quaternion");
    pose.T_world_device = geometry::Rigid3d(rotation, t);
    pose.gravity_world = OptionalVector(csv, gravity);
    if (pose.gravity_world && !geometry::IsPlausibleGravity(*pose.gravity_world)) {
      csv.Fail(gravity[0], "gravity norm outside [4.9, 19.6] m/s^2 (not about 1 g)");
    }
    pose.linear_velocity_device = OptionalVector(csv, linear_velocity);
    pose.angular_velocity_device = OptionalVector(csv, angular_velocity);
    pose.quality_score = csv.OptionalDouble(quality);
    if (!trajectory.poses.empty() && pose.timestamp_us <= trajectory.poses.back().timestamp_us) {
      csv.Fail(timestamp,
               "timestamps must strictly increase (previous row: " +
                   std::to_string(trajectory.poses.back().timestamp_us) + ")");
    }
    trajectory.poses.push_back(pose);
  }
  if (trajectory.poses.empty()) throw ParseError(path, "trajectory has a header but no rows");
  return trajectory;
}

}  // namespace nbv::aria
