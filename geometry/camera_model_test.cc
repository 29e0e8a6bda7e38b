// SPDX-License-Identifier: Apache-2.0
#include "geometry/camera_model.h"

#include <catch2/catch.hpp>
#include <random>

#include "util/errors.h"

namespace nbv::geometry {
namespace {

// A strongly distorted fisheye (Aria-like values with non-zero thin-prism terms).
CameraModel TestFisheye() {
  return CameraModel::Fisheye624({240.0,
                                  318.2,
                                  241.7,
                                  0.39,
                                  -0.31,
                                  -0.25,
                                  1.3,
                                  -1.6,
                                  0.62,
                                  0.0012,
                                  -0.0007,
                                  0.0009,
                                  -0.0002,
                                  -0.0011,
                                  0.0003},
                                 640,
                                 480,
                                 330.0,
                                 1.4);
}

std::vector<CameraModel> Models() {
  return {TestFisheye(), CameraModel::Pinhole(50.7, 52.1, 60.6, 59.1, 120, 124)};
}

TEST_CASE("CameraModel: unproject(project(p)) recovers the direction", "[geometry]") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (const CameraModel& camera : Models()) {
    int tested = 0;
    for (int trial = 0; trial < 2000; ++trial) {
      const Eigen::Vector3d p(uniform(rng), uniform(rng), std::abs(uniform(rng)) + 0.05);
      const std::optional<Eigen::Vector2d> uv = camera.Project(p);
      if (!uv) continue;
      ++tested;
      const Eigen::Vector3d ray = camera.Unproject(*uv);
      CHECK(ray.z() == 1.0);
      CHECK((ray.normalized() - p.normalized()).norm() < 1e-9);
    }
    CHECK(tested > 200);
  }
}

TEST_CASE("CameraModel: project(unproject(uv)) recovers the pixel", "[geometry]") {
  for (const CameraModel& camera : Models()) {
    for (int v = 0; v < camera.height(); v += 7) {
      for (int u = 0; u < camera.width(); u += 7) {
        const Eigen::Vector2d uv(u, v);
        if (!camera.IsPixelValid(uv)) continue;
        CHECK((camera.ProjectUnchecked(camera.Unproject(uv)) - uv).norm() < 1e-7);
      }
    }
  }
}

TEST_CASE("CameraModel: validity rules", "[geometry]") {
  const CameraModel fisheye = TestFisheye();
  CHECK_FALSE(fisheye.Project(Eigen::Vector3d(0, 0, -1)).has_value());              // behind
  CHECK_FALSE(fisheye.Project(Eigen::Vector3d(std::tan(1.45), 0, 1)).has_value());  // > 1.4 rad
  CHECK(fisheye.Project(Eigen::Vector3d(0, 0, 1)).has_value());
  CHECK((*fisheye.Project(Eigen::Vector3d(0, 0, 1)) - Eigen::Vector2d(318.2, 241.7)).norm() <
        1e-12);
  CHECK_FALSE(fisheye.IsPixelValid(Eigen::Vector2d(-0.6, 240)));
  CHECK(fisheye.IsPixelValid(Eigen::Vector2d(-0.5, 240)));
  CHECK_FALSE(fisheye.IsPixelValid(Eigen::Vector2d(639.5, 240)));
  CHECK_FALSE(fisheye.IsPixelValid(Eigen::Vector2d(1, 1)));  // outside the valid radius
  const CameraModel pinhole = CameraModel::Pinhole(100, 100, 49.5, 49.5, 100, 100);
  CHECK_FALSE(pinhole.Project(Eigen::Vector3d(0, 0, -1)).has_value());
  CHECK_FALSE(pinhole.Project(Eigen::Vector3d(1, 0, 1)).has_value());  // u = 149.5
  CHECK(pinhole.Project(Eigen::Vector3d(0.4, 0, 1)).has_value());
  CHECK_FALSE(pinhole.Project(Eigen::Vector3d(NAN, 0, 1)).has_value());
}

TEST_CASE("CameraModel: rescale follows p_s = s (p + 0.5) - 0.5", "[geometry]") {
  for (const CameraModel& camera : Models()) {
    const CameraModel half = camera.Rescale(0.5);
    CHECK(half.width() == camera.width() / 2);
    CHECK(half.height() == camera.height() / 2);
    const Eigen::Vector3d p(0.1, -0.05, 1.0);
    const Eigen::Vector2d full = camera.ProjectUnchecked(p);
    CHECK((half.ProjectUnchecked(p) - (0.5 * (full.array() + 0.5) - 0.5).matrix()).norm() < 1e-9);
  }
  CHECK(TestFisheye().Rescale(2.0).valid_radius_px() == 660.0);
}

TEST_CASE("CameraModel: rotating 90 deg CW moves pixel (u, v) to (H-1-v, u)", "[geometry]") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uniform(-0.6, 0.6);
  for (const CameraModel& camera : Models()) {
    CameraCalibration calibration;
    calibration.model = camera;
    const CameraCalibration rotated = calibration.RotateCw90();
    CHECK(rotated.model.width() == camera.height());
    CHECK(rotated.model.height() == camera.width());
    for (int trial = 0; trial < 100; ++trial) {
      const Eigen::Vector3d p_device(uniform(rng), uniform(rng), 1.0);
      const Eigen::Vector2d uv =
          camera.ProjectUnchecked(calibration.T_device_camera.Inverse() * p_device);
      const Eigen::Vector2d uv_rotated =
          rotated.model.ProjectUnchecked(rotated.T_device_camera.Inverse() * p_device);
      CHECK((uv_rotated - Eigen::Vector2d(camera.height() - 1 - uv.y(), uv.x())).norm() < 1e-9);
    }
  }
}

TEST_CASE("CameraModel: pinhole from a fisheye keeps f and c", "[geometry]") {
  const CameraModel pinhole = TestFisheye().ToPinholeDroppingDistortion();
  CHECK(pinhole.type() == CameraModelType::kPinhole);
  CHECK(pinhole.fx() == 240.0);
  CHECK(pinhole.fy() == 240.0);
  CHECK(pinhole.cx() == 318.2);
  CHECK(pinhole.cy() == 241.7);
  CHECK(CameraModelTypeFromString("fisheye624") == CameraModelType::kFisheye624);
  CHECK_THROWS_AS(CameraModelTypeFromString("kb4"), ConfigError);
}

}  // namespace
}  // namespace nbv::geometry
