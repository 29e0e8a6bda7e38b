// SPDX-License-Identifier: Apache-2.0
#include "geometry/rig_frames.h"

#include <catch2/catch.hpp>
#include <random>

namespace nbv::geometry {
namespace {

// A raw Aria device pose when worn upright and looking along world +Y: x down, y left, z forward.
Rigid3d UprightDevice() {
  Eigen::Matrix3d R;
  R.col(0) = -Eigen::Vector3d::UnitZ();  // x: down
  R.col(1) = -Eigen::Vector3d::UnitX();  // y: left (looking along +Y, left is -X)
  R.col(2) = Eigen::Vector3d::UnitY();   // z: forward
  return Rigid3d(R, Eigen::Vector3d(1, 2, 1.6));
}

TEST_CASE("RotateYawCw90: turns a raw Aria device frame into LUF", "[geometry]") {
  const Rigid3d luf = RotateYawCw90(UprightDevice());
  const Eigen::Matrix3d R = luf.RotationMatrix();
  CHECK((R.col(0) - (-Eigen::Vector3d::UnitX())).norm() < 1e-12);  // x: left
  CHECK((R.col(1) - Eigen::Vector3d::UnitZ()).norm() < 1e-12);     // y: up
  CHECK((R.col(2) - Eigen::Vector3d::UnitY()).norm() < 1e-12);     // z: forward, unchanged
  CHECK(luf.translation == UprightDevice().translation);
  CHECK((UndoRotateYawCw90(luf).ToMatrix() - UprightDevice().ToMatrix()).norm() < 1e-12);
}

TEST_CASE("GravityAlign: keeps heading and translation, +Y is world up", "[geometry]") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(-0.6, 0.6);
  for (int trial = 0; trial < 50; ++trial) {
    const double yaw = angle(rng) * 5, pitch = angle(rng), roll = angle(rng);
    const Rigid3d level_luf = RotateYawCw90(UprightDevice());
    const Eigen::Matrix3d tilt = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(pitch, level_luf.RotationMatrix().col(0)) *
                                  Eigen::AngleAxisd(roll, level_luf.RotationMatrix().col(2)))
                                     .toRotationMatrix();
    const Rigid3d tilted(tilt * level_luf.RotationMatrix(), level_luf.translation);
    const Rigid3d aligned = GravityAlign(tilted, kWorldUp);
    const Eigen::Matrix3d R = aligned.RotationMatrix();
    CHECK((R.col(1) - kWorldUp).norm() < 1e-9);
    CHECK(std::abs(R.col(2).z()) < 1e-9);
    // The heading is the horizontal part of the original forward axis.
    Eigen::Vector3d forward = tilted.RotationMatrix().col(2);
    forward.z() = 0;
    CHECK((R.col(2) - forward.normalized()).norm() < 1e-9);
    CHECK(aligned.translation == tilted.translation);
    CHECK(std::abs(R.determinant() - 1.0) < 1e-9);
  }
}

TEST_CASE("GravityAlign: a vertical forward axis falls back to left x up", "[geometry]") {
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d::UnitX();  // left
  R.col(1) = Eigen::Vector3d::UnitY();  // "up" tilted to horizontal
  R.col(2) = Eigen::Vector3d::UnitZ();  // looking straight up
  const Rigid3d aligned = GravityAlign(Rigid3d(R, Eigen::Vector3d::Zero()), kWorldUp);
  CHECK((aligned.RotationMatrix().col(2) - Eigen::Vector3d::UnitX().cross(kWorldUp)).norm() < 1e-9);
  CHECK((aligned.RotationMatrix().col(1) - kWorldUp).norm() < 1e-9);
}

TEST_CASE("GravityAlign: levels against the given up, whatever the world's axes", "[geometry]") {
  // A Y-up world: the Z-up world turned by -90 deg about X (z -> y). Aligning in it gives the
  // turned alignment of the Z-up world.
  const Eigen::Matrix3d z_to_y = Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX()).matrix();
  const Eigen::Vector3d y_up = UpFromGravity(Eigen::Vector3d(0, -9.81, 0));
  CHECK((y_up - Eigen::Vector3d::UnitY()).norm() < 1e-12);
  CHECK((z_to_y * kWorldUp - y_up).norm() < 1e-12);
  const Rigid3d tilted(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).matrix() *
                           RotateYawCw90(UprightDevice()).RotationMatrix(),
                       Eigen::Vector3d(1, 2, 3));
  const Rigid3d turned(z_to_y * tilted.RotationMatrix(), z_to_y * tilted.translation);
  const Eigen::Matrix3d expected = z_to_y * GravityAlign(tilted, kWorldUp).RotationMatrix();
  CHECK((GravityAlign(turned, y_up).RotationMatrix() - expected).norm() < 1e-12);
}

TEST_CASE("UpFromGravity: refuses a gravity that is not about 1 g", "[geometry]") {
  CHECK((UpFromGravity(Eigen::Vector3d(0, 0, -9.81)) - kWorldUp).norm() < 1e-12);
  CHECK_THROWS_WITH(UpFromGravity(Eigen::Vector3d::Zero()), Catch::Contains("norm outside"));
  CHECK_THROWS(UpFromGravity(Eigen::Vector3d(0, 0, -9810)));  // mm/s^2
  CHECK_THROWS(UpFromGravity(Eigen::Vector3d(0, std::nan(""), -9.81)));
  CHECK_FALSE(IsPlausibleGravity(Eigen::Vector3d(0, 0, 1)));
}

}  // namespace
}  // namespace nbv::geometry
