// SPDX-License-Identifier: Apache-2.0
#include "geometry/rig_frames.h"

#include <cmath>
#include <sstream>

#include "util/errors.h"

namespace nbv::geometry {

std::string OutsideWorldMessage(double value, double bound_m) {
  std::ostringstream text;
  text << "coordinate " << value << " m is beyond the world bound of " << bound_m
       << " m (scene.world_bound_m)";
  return text.str();
}

Rigid3d RotateYawCw90(const Rigid3d& T_world_frame) {
  return Rigid3d(T_world_frame.RotationMatrix() * RotationZ(M_PI / 2.0), T_world_frame.translation);
}

Rigid3d UndoRotateYawCw90(const Rigid3d& T_world_frame) {
  return Rigid3d(T_world_frame.RotationMatrix() * RotationZ(-M_PI / 2.0),
                 T_world_frame.translation);
}

bool IsPlausibleGravity(const Eigen::Vector3d& gravity_world) {
  const double norm = gravity_world.norm();
  return norm >= kMinGravityNorm && norm <= kMaxGravityNorm;  // false for NaN too
}

Eigen::Vector3d UpFromGravity(const Eigen::Vector3d& gravity_world) {
  if (!IsPlausibleGravity(gravity_world)) {
    std::ostringstream what;
    what << "gravity (" << gravity_world.transpose() << ") m/s^2 has a norm outside ["
         << kMinGravityNorm << ", " << kMaxGravityNorm << "]";
    throw ConfigError(what.str());
  }
  return -gravity_world.normalized();
}

Rigid3d GravityAlign(const Rigid3d& T_world_frame, const Eigen::Vector3d& up) {
  constexpr double kMinHorizontalNorm = 1e-6;
  const Eigen::Vector3d unit_up = up.normalized();
  const Eigen::Matrix3d rotation = T_world_frame.RotationMatrix();
  auto horizontal = [&](const Eigen::Vector3d& v) {
    return Eigen::Vector3d(v - v.dot(unit_up) * unit_up);
  };

  Eigen::Vector3d forward = horizontal(rotation.col(2));
  if (forward.norm() < kMinHorizontalNorm) forward = horizontal(rotation.col(0).cross(unit_up));
  if (forward.norm() < kMinHorizontalNorm) forward = horizontal(Eigen::Vector3d::UnitX());
  const Eigen::Vector3d z = forward.normalized();
  const Eigen::Vector3d x = unit_up.cross(z).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d aligned;
  aligned.col(0) = x;
  aligned.col(1) = y;
  aligned.col(2) = z;
  return Rigid3d(aligned, T_world_frame.translation);
}

}  // namespace nbv::geometry
