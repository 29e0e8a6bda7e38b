// SPDX-License-Identifier: Apache-2.0
#include "aria/mps_export.h"

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "aria/calibration.h"
#include "util/atomic_file.h"
#include "util/errors.h"

namespace nbv::aria {

namespace {

std::string Row(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string Row(const char* format, ...) {
  char buffer[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buffer, sizeof(buffer), format, args);
  va_end(args);
  return buffer;
}

void WriteTrajectory(const Trajectory& trajectory, const std::string& path, double rate_hz) {
  const std::vector<TrajectoryPose>& poses = trajectory.poses;
  if (poses.size() < 2) throw ConfigError(trajectory.path + ": fewer than two poses to resample");
  const std::string graph = trajectory.graph_uid.empty() ? "simulated" : trajectory.graph_uid;
  AtomicFile out(path);
  out.Write(
      "graph_uid,tracking_timestamp_us,utc_timestamp_ns,tx_world_device,ty_world_device,"
      "tz_world_device,qx_world_device,qy_world_device,qz_world_device,qw_world_device,"
      "device_linear_velocity_x_device,device_linear_velocity_y_device,"
      "device_linear_velocity_z_device,angular_velocity_x_device,angular_velocity_y_device,"
      "angular_velocity_z_device,gravity_x_world,gravity_y_world,gravity_z_world,quality_score\n");
  const int64_t period_us = static_cast<int64_t>(std::llround(1e6 / rate_hz));
  size_t segment = 0;
  for (int64_t t = poses.front().timestamp_us; t <= poses.back().timestamp_us; t += period_us) {
    while (segment + 2 < poses.size() && poses[segment + 1].timestamp_us < t) ++segment;
    const TrajectoryPose &a = poses[segment], &b = poses[segment + 1];
    const double span_s = (b.timestamp_us - a.timestamp_us) * 1e-6;
    const double alpha = std::clamp((t - a.timestamp_us) * 1e-6 / span_s, 0.0, 1.0);
    const Eigen::Vector3d position =
        (1 - alpha) * a.T_world_device.translation + alpha * b.T_world_device.translation;
    const Eigen::Quaterniond q = a.T_world_device.rotation.slerp(alpha, b.T_world_device.rotation);
    const Eigen::Vector3d velocity =
        q.conjugate() * ((b.T_world_device.translation - a.T_world_device.translation) / span_s);
    const Eigen::AngleAxisd turn(a.T_world_device.rotation.conjugate() * b.T_world_device.rotation);
    const Eigen::Vector3d angular = turn.axis() * (turn.angle() / span_s);
    out.Write(Row("%s,%" PRId64
                  ",-1,%.9f,%.9f,%.9f,%.11f,%.11f,%.11f,%.11f,%.6f,%.6f,%.6f,%.6f,%.6f,"
                  "%.6f,0.0,0.0,-9.81,1.0\n",
                  graph.c_str(),
                  t,
                  position.x(),
                  position.y(),
                  position.z(),
                  q.x(),
                  q.y(),
                  q.z(),
                  q.w(),
                  velocity.x(),
                  velocity.y(),
                  velocity.z(),
                  angular.x(),
                  angular.y(),
                  angular.z()));
  }
  out.Commit();
}

void WritePoints(const AriaScene& scene, const std::string& path) {
  const std::string graph =
      scene.trajectory.graph_uid.empty() ? "simulated" : scene.trajectory.graph_uid;
  AtomicFile out(path, /*gzip=*/true);
  out.Write("uid,graph_uid,px_world,py_world,pz_world,inv_dist_std,dist_std\n");
  for (const SemidensePoint& p : scene.points) {
    out.Write(Row("%" PRIu64 ",%s,%.6f,%.6f,%.6f,%.9g,%.9g\n",
                  p.uid,
                  graph.c_str(),
                  p.p_world.x(),
                  p.p_world.y(),
                  p.p_world.z(),
                  p.inv_dist_std,
                  p.dist_std));
  }
  out.Commit();
}

void WriteObservations(const Observations& observations, const std::string& path) {
  AtomicFile out(path, /*gzip=*/true);
  out.Write("uid,frame_tracking_timestamp_us,camera_serial,u,v\n");
  for (const Observations::Row& row : observations.rows) {
    out.Write(Row("%" PRIu64 ",%" PRId64 ",%s,%.3f,%.3f\n",
                  row.uid,
                  row.timestamp_us,
                  observations.camera_serials.at(row.camera).c_str(),
                  row.u,
                  row.v));
  }
  out.Commit();
}

void WriteOnlineCalibration(const AriaScene& scene, const std::string& path) {
  const nlohmann::json cameras = nlohmann::json::parse(CalibrationJson(scene.cameras));
  nlohmann::json sizes = nlohmann::json::array();
  for (const geometry::CameraCalibration& camera : scene.cameras)
    sizes.push_back({camera.model.width(), camera.model.height()});
  AtomicFile out(path);
  const std::vector<TrajectoryPose>& poses = scene.trajectory.poses;
  for (int64_t t = poses.front().timestamp_us; t <= poses.back().timestamp_us; t += 1000000) {
    nlohmann::json line{{"tracking_timestamp_us", t},
                        {"utc_timestamp_ns", -1},
                        {"ImageSizes", sizes},
                        {"ImuCalibrations", nlohmann::json::array()},
                        {"CameraCalibrations", cameras.at("CameraCalibrations")}};
    out.Write(line.dump() + "\n");
  }
  out.Commit();
}

}  // namespace

void WriteMpsLayout(const AriaScene& scene, const std::string& dir, double trajectory_rate_hz) {
  if (!(std::isfinite(trajectory_rate_hz) && trajectory_rate_hz >= 10 && trajectory_rate_hz <= 1e6))
    throw ConfigError("trajectory rate " + std::to_string(trajectory_rate_hz) +
                      " Hz; violated: 10 <= rate <= 1e6");
  if (scene.trajectory.poses.empty()) throw ConfigError(scene.directory + ": no trajectory");
  const std::string slam = dir + "/slam";
  std::filesystem::create_directories(slam);
  WriteTrajectory(scene.trajectory, slam + "/closed_loop_trajectory.csv", trajectory_rate_hz);
  WritePoints(scene, slam + "/semidense_points.csv.gz");
  if (!scene.observations.empty())
    WriteObservations(scene.observations, slam + "/semidense_observations.csv.gz");
  WriteOnlineCalibration(scene, slam + "/online_calibration.jsonl");
}

}  // namespace nbv::aria
