// SPDX-License-Identifier: Apache-2.0
#include "scene_gen/slam_simulator.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <map>

namespace nbv::scene_gen {
namespace {

using Eigen::Vector3d;

// A pinhole camera at height 1 m, 2 m in front of the origin (y = -2), looking along +y, moving
// along x from -half_span to +half_span in `count` frames at 10 Hz.
std::vector<DeviceFrame> SidewaysWalk(double half_span, int count) {
  Eigen::Matrix3d R;
  R.col(0) = Vector3d::UnitX();   // right
  R.col(1) = -Vector3d::UnitZ();  // down
  R.col(2) = Vector3d::UnitY();   // forward
  std::vector<DeviceFrame> frames;
  for (int i = 0; i < count; ++i) {
    DeviceFrame frame;
    frame.timestamp_us = 100000 * i;
    frame.T_world_device.rotation = Eigen::Quaterniond(R);
    frame.T_world_device.translation =
        Vector3d(-half_span + 2.0 * half_span * i / (count - 1), -2.0, 1.0);
    frames.push_back(frame);
  }
  return frames;
}

std::vector<geometry::CameraCalibration> OneCamera() {
  geometry::CameraCalibration camera;
  camera.serial_number = "test";
  camera.model = geometry::CameraModel::Pinhole(300, 300, 319.5, 239.5, 640, 480);
  return {camera};
}

// Only the features under test: every density but the one set afterwards is zero.
SlamOptions NoFeatures() {
  SlamOptions options;
  options.wall_density_per_m2 = options.floor_density_per_m2 = options.ceiling_density_per_m2 =
      options.furniture_density_per_m2 = options.clutter_density_per_m2 = 0;
  options.contour_density_per_m2 = 0;
  options.edge_spacing_m = 1e3;  // no crease features
  options.detection_probability = 1.0;
  return options;
}

std::map<uint64_t, std::vector<int64_t>> ObservationTimes(const SlamResult& result) {
  std::map<uint64_t, std::vector<int64_t>> times;
  for (const auto& row : result.observations.rows) times[row.uid].push_back(row.timestamp_us);
  return times;
}

TEST_CASE("SimulateSlam: outline points of a curved surface are seen only near grazing",
          "[scene_gen]") {
  MeshBuilder builder;
  builder.AddFrustum({}, 0.3, 0.3, 0.0, 2.0, 32, 0.2, Material::kFurniture);
  const geometry::MeshRaycaster raycaster(builder.mesh());
  const std::vector<DeviceFrame> frames = SidewaysWalk(1.0, 30);
  SlamOptions options = NoFeatures();
  options.contour_density_per_m2 = 3000;
  options.contour_band_deg = 8;
  options.bearing_std_rad = 1e-7;  // positions stay on the surface
  const SlamResult result = SimulateSlam(builder, raycaster, frames, OneCamera(), options, 3);
  REQUIRE(result.points.size() > 50);
  // 90 deg minus the angle between the normal and the ray to each observing camera: 0 on the
  // outline.
  auto facing_range_deg = [&](const SlamResult& slam) {
    const auto times = ObservationTimes(slam);
    double lowest = 90, highest = -90;
    for (const aria::SemidensePoint& point : slam.points) {
      const Vector3d normal = Vector3d(point.p_world.x(), point.p_world.y(), 0).normalized();
      for (const int64_t t : times.at(point.uid)) {
        const Vector3d centre = frames[t / 100000].T_world_device.translation;
        const double facing =
            std::asin(normal.dot((centre - point.p_world).normalized())) * 180.0 / M_PI;
        lowest = std::min(lowest, facing);
        highest = std::max(highest, facing);
      }
    }
    return std::make_pair(lowest, highest);
  };
  const auto [lowest, highest] = facing_range_deg(result);
  CHECK(lowest > -0.5);
  CHECK(highest < 8.0 + 0.1);
  CHECK(highest > 4.0);
  // The same surface with texture instead is seen head-on too.
  SlamOptions textured = NoFeatures();
  textured.furniture_density_per_m2 = 3000;
  const SlamResult head_on = SimulateSlam(builder, raycaster, frames, OneCamera(), textured, 3);
  REQUIRE(head_on.points.size() > 50);
  CHECK(facing_range_deg(head_on).second > 60.0);
}

TEST_CASE("SimulateSlam: uncertainty is that of triangulating the track", "[scene_gen]") {
  // A textured wall facing the walk, 3 m from it.
  MeshBuilder builder;
  builder.AddQuad(Vector3d(-3, 1, 0), Vector3d(6, 0, 0), Vector3d(0, 0, 3), 0.5, Material::kWall);
  const geometry::MeshRaycaster raycaster(builder.mesh());
  SlamOptions options = NoFeatures();
  options.wall_density_per_m2 = 200;
  options.mean_track_length = 6;

  auto median_inv_dist_std = [](const SlamResult& result) {
    std::vector<float> values;
    for (const auto& point : result.points) values.push_back(point.inv_dist_std);
    std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
    return static_cast<double>(values[values.size() / 2]);
  };
  const std::vector<DeviceFrame> fast = SidewaysWalk(1.5, 40);
  const std::vector<DeviceFrame> slow = SidewaysWalk(0.5, 40);
  const SlamResult wide = SimulateSlam(builder, raycaster, fast, OneCamera(), options, 5);
  const SlamResult narrow = SimulateSlam(builder, raycaster, slow, OneCamera(), options, 5);
  REQUIRE(wide.points.size() > 200);
  REQUIRE(narrow.points.size() > 200);
  // Three times the parallax, a third of the inverse-depth uncertainty.
  CHECK(median_inv_dist_std(narrow) / median_inv_dist_std(wide) == Approx(3.0).epsilon(0.15));

  // Twice the bearing noise, twice the uncertainty of every point (same tracks).
  SlamOptions noisier = options;
  noisier.bearing_std_rad = 2 * options.bearing_std_rad;
  const SlamResult doubled = SimulateSlam(builder, raycaster, fast, OneCamera(), noisier, 5);
  REQUIRE(doubled.points.size() == wide.points.size());
  const auto times = ObservationTimes(wide);
  for (size_t i = 0; i < wide.points.size(); ++i) {
    const aria::SemidensePoint& point = wide.points[i];
    CHECK(doubled.points[i].inv_dist_std == Approx(2 * point.inv_dist_std).epsilon(1e-5));
    // dist_std = inv_dist_std d^2, d between the nearest and farthest observing camera (measured
    // to the point's noisy position).
    const double d = std::sqrt(point.dist_std / point.inv_dist_std);
    double nearest = 1e9, farthest = 0;
    for (const int64_t t : times.at(point.uid)) {
      const double distance = (fast[t / 100000].T_world_device.translation - point.p_world).norm();
      nearest = std::min(nearest, distance);
      farthest = std::max(farthest, distance);
    }
    CHECK(d >= nearest - 4 * point.dist_std);
    CHECK(d <= farthest + 4 * point.dist_std);
  }
}

}  // namespace
}  // namespace nbv::scene_gen
