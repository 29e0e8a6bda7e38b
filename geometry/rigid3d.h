// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>

namespace nbv::geometry {

// A rigid transform in SE(3): the one pose type of the project.
//
// Notation: a variable T_a_b maps points from frame b into frame a,
//   p_a = T_a_b * p_b,   T_a_c = T_a_b * T_b_c,   T_b_a = T_a_b.Inverse(),
// so frame names cancel when composing. Aria's T_world_device is a device pose in the world.
// The rotation is a unit Hamilton quaternion (Eigen's convention, as Sophus and Aria use).
struct Rigid3d {
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Rigid3d() = default;
  Rigid3d(const Eigen::Quaterniond& rotation, const Eigen::Vector3d& translation)
      : rotation(rotation.normalized()), translation(translation) {}
  Rigid3d(const Eigen::Matrix3d& rotation_matrix, const Eigen::Vector3d& translation)
      : rotation(Eigen::Quaterniond(rotation_matrix).normalized()), translation(translation) {}

  // From a 4x4 homogeneous matrix; the rotation block is re-orthonormalised via the quaternion.
  static Rigid3d FromMatrix(const Eigen::Matrix4d& matrix) {
    return Rigid3d(Eigen::Matrix3d(matrix.topLeftCorner<3, 3>()), matrix.topRightCorner<3, 1>());
  }

  Eigen::Matrix3d RotationMatrix() const { return rotation.toRotationMatrix(); }
  Eigen::Matrix4d ToMatrix() const {
    Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();
    matrix.topLeftCorner<3, 3>() = RotationMatrix();
    matrix.topRightCorner<3, 1>() = translation;
    return matrix;
  }

  // [qw, qx, qy, qz, tx, ty, tz]: the pose exactly as held, the layout of poses on the wire, in
  // episodes.jsonl ("_qt") and of the store's exact pose members ("_qt"). FromQt assigns the
  // values as given (no renormalisation), so ToQt(FromQt(v)) == v bit for bit.
  std::array<double, 7> ToQt() const {
    return {rotation.w(),
            rotation.x(),
            rotation.y(),
            rotation.z(),
            translation.x(),
            translation.y(),
            translation.z()};
  }
  // Whether 7 values are what FromQt expects: finite, with a unit quaternion (to 1e-6).
  static bool IsValidQt(const double* values) {
    for (int i = 0; i < 7; ++i) {
      if (!std::isfinite(values[i])) return false;
    }
    const double norm = std::sqrt(values[0] * values[0] + values[1] * values[1] +
                                  values[2] * values[2] + values[3] * values[3]);
    return std::abs(norm - 1.0) < 1e-6;
  }
  static Rigid3d FromQt(const double* values) {
    Rigid3d pose;
    pose.rotation = Eigen::Quaterniond(values[0], values[1], values[2], values[3]);
    pose.translation = Eigen::Vector3d(values[4], values[5], values[6]);
    return pose;
  }

  // Row-major [R | t], the layout of every pose array in the store and the dumps.
  std::array<double, 12> ToRowMajor3x4() const {
    const std::array<double, 16> matrix = ToRowMajor4x4();
    std::array<double, 12> values;
    std::copy(matrix.begin(), matrix.begin() + 12, values.begin());
    return values;
  }
  // Row-major 4 x 4, the layout of the poses in JSON outputs (labels.jsonl, episodes.jsonl).
  std::array<double, 16> ToRowMajor4x4() const {
    const Eigen::Matrix4d matrix = ToMatrix();
    std::array<double, 16> values;
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) values[4 * r + c] = matrix(r, c);
    }
    return values;
  }
  static Rigid3d FromRowMajor3x4(const double* values) {
    Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) matrix(r, c) = values[4 * r + c];
    }
    return FromMatrix(matrix);
  }

  Rigid3d Inverse() const {
    const Eigen::Quaterniond inverse_rotation = rotation.conjugate();
    return Rigid3d(inverse_rotation, -(inverse_rotation * translation));
  }

  Eigen::Vector3d operator*(const Eigen::Vector3d& point) const {
    return rotation * point + translation;
  }
  Rigid3d operator*(const Rigid3d& other) const {
    return Rigid3d(rotation * other.rotation, rotation * other.translation + translation);
  }

  bool IsFinite() const { return rotation.coeffs().allFinite() && translation.allFinite(); }
};

// Quaternion storage orders of the Aria files (see docs/file_formats.md):
//   trajectory CSVs: x,y,z,w;  calibration JSON "UnitQuaternion": [w,[x,y,z]];
//   ADT scene_objects.csv: w,x,y,z.
// Eigen's Quaterniond(w,x,y,z) constructor takes w first; these helpers make the order explicit.
inline Eigen::Quaterniond QuaternionFromXyzw(double x, double y, double z, double w) {
  return Eigen::Quaterniond(w, x, y, z);
}
inline Eigen::Quaterniond QuaternionFromWxyz(double w, double x, double y, double z) {
  return Eigen::Quaterniond(w, x, y, z);
}
inline Eigen::Vector4d QuaternionToXyzw(const Eigen::Quaterniond& q) {
  return Eigen::Vector4d(q.x(), q.y(), q.z(), q.w());
}
inline Eigen::Vector4d QuaternionToWxyz(const Eigen::Quaterniond& q) {
  return Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
}

// Rotation by angle_rad about the +Z axis.
inline Eigen::Matrix3d RotationZ(double angle_rad) {
  return Eigen::AngleAxisd(angle_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

}  // namespace nbv::geometry
