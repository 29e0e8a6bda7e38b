// SPDX-License-Identifier: Apache-2.0
#include "geometry/rigid3d.h"

#include <catch2/catch.hpp>
#include <random>

namespace nbv::geometry {
namespace {

Rigid3d RandomPose(std::mt19937* rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  const Eigen::Quaterniond q(normal(*rng), normal(*rng), normal(*rng), normal(*rng));
  return Rigid3d(q, Eigen::Vector3d(normal(*rng), normal(*rng), normal(*rng)));
}

TEST_CASE("Rigid3d: group axioms and point action", "[geometry]") {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 100; ++trial) {
    const Rigid3d T_a_b = RandomPose(&rng);
    const Rigid3d T_b_c = RandomPose(&rng);
    const Rigid3d T_c_d = RandomPose(&rng);
    const Eigen::Vector3d p_d(0.3, -1.2, 2.0);
    // Composition acts like applying the transforms in turn.
    CHECK(((T_a_b * T_b_c) * p_d - T_a_b * (T_b_c * p_d)).norm() < 1e-12);
    // Associativity.
    CHECK((((T_a_b * T_b_c) * T_c_d).ToMatrix() - (T_a_b * (T_b_c * T_c_d)).ToMatrix()).norm() <
          1e-12);
    // Inverse.
    CHECK(((T_a_b * T_a_b.Inverse()).ToMatrix() - Eigen::Matrix4d::Identity()).norm() < 1e-12);
    CHECK((T_a_b.Inverse() * (T_a_b * p_d) - p_d).norm() < 1e-12);
    // Matrix round trip.
    CHECK((Rigid3d::FromMatrix(T_a_b.ToMatrix()).ToMatrix() - T_a_b.ToMatrix()).norm() < 1e-12);
  }
}

TEST_CASE("Rigid3d: quaternion storage orders", "[geometry]") {
  const Eigen::Quaterniond q = QuaternionFromXyzw(0.1, 0.2, 0.3, 0.9).normalized();
  CHECK(q.w() == Approx(0.9 / std::sqrt(0.95)));
  const Eigen::Vector4d xyzw = QuaternionToXyzw(q);
  const Eigen::Vector4d wxyz = QuaternionToWxyz(q);
  CHECK(QuaternionFromXyzw(xyzw[0], xyzw[1], xyzw[2], xyzw[3]).isApprox(q));
  CHECK(QuaternionFromWxyz(wxyz[0], wxyz[1], wxyz[2], wxyz[3]).isApprox(q));
  CHECK(wxyz[0] == xyzw[3]);
  // A 90 deg turn about z given as x,y,z,w maps +x to +y.
  const Rigid3d rotation(QuaternionFromXyzw(0, 0, std::sqrt(0.5), std::sqrt(0.5)),
                         Eigen::Vector3d::Zero());
  CHECK((rotation * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm() < 1e-12);
}

}  // namespace
}  // namespace nbv::geometry
