// SPDX-License-Identifier: Apache-2.0
#include "vin/net/entity_features.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "oracle/entity_labels.h"

namespace nbv::vin {
namespace {

using Eigen::Vector3d;

// A 4^3 field of 1 m voxels whose voxel (2, 1, 2), centred at (0.5, 1.5, 0.5) in the voxel frame,
// is centred on the world point (0, 0, 3); the box 1.2 x 0.6 x 0.6 m there, and a camera at the
// origin looking at it (+z) and one looking away.
TEST_CASE("ComputeEntityFeatures: the box channel and the per-candidate features by hand",
          "[vin][entities]") {
  SceneField field;
  field.size = 4;
  field.half_extent_m = 2.0;
  field.T_world_voxel =
      geometry::Rigid3d(Eigen::Quaterniond::Identity(), Vector3d(-0.5, -1.5, 2.5));
  aria::Entity entity;
  entity.uid = 7;
  entity.T_world_object = geometry::Rigid3d(Eigen::Quaterniond::Identity(), Vector3d(0, 0, 3));
  entity.box_in_object = Eigen::AlignedBox3d(Vector3d(-0.6, -0.3, -0.3), Vector3d(0.6, 0.3, 0.3));
  const geometry::CameraModel camera =
      geometry::CameraModel::Pinhole(100, 100, 49.5, 49.5, 100, 100);
  const geometry::Rigid3d facing,
      away(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Vector3d::UnitY())), Vector3d::Zero());
  const EntityFeatures features =
      ComputeEntityFeatures(entity, field, {}, {facing, away}, camera, 2);

  // The box grown by half a voxel (0.5 m) holds the centres of voxels x = 1..3 at y = 1, z = 2.
  REQUIRE(features.box_mask.size() == 64);
  for (int z = 0; z < 4; ++z) {
    for (int y = 0; y < 4; ++y) {
      for (int x = 0; x < 4; ++x) {
        INFO(x << " " << y << " " << z);
        CHECK(features.box_mask[(z * 4 + y) * 4 + x] == (y == 1 && z == 2 && x >= 1 ? 1.0f : 0.0f));
      }
    }
  }
  REQUIRE(features.candidates.size() == 2);
  const auto& f = features.candidates[0];
  CHECK(f[EntityFeatures::kInView] == Approx(1.0));  // at most 12.5 deg off axis; 26.6 deg half FOV
  CHECK(f[EntityFeatures::kUnobservedInView] == Approx(1.0));
  CHECK(f[EntityFeatures::kObservedShare] == Approx(0.0));
  CHECK(f[EntityFeatures::kCentreDistance] == Approx(3.0 / 4));
  CHECK(f[EntityFeatures::kBoxDistance] == Approx(2.7 / 4));
  CHECK(f[EntityFeatures::kFacing] == Approx(1.0));
  CHECK(f[EntityFeatures::kBoxDiagonal] == Approx(std::sqrt(1.44 + 0.36 + 0.36) / 4));
  const auto& g = features.candidates[1];
  CHECK(g[EntityFeatures::kInView] == 0.0f);
  CHECK(g[EntityFeatures::kFacing] == Approx(-1.0));
  CHECK(g[EntityFeatures::kCentreDistance] == Approx(3.0 / 4));

  // Points on every surface sample observe the whole box: in view, but nothing unobserved.
  std::vector<Eigen::Vector3f> points;
  for (const Vector3d& s : oracle::BoxSurfaceSamples(entity, 0.05))
    points.push_back(s.cast<float>());
  const EntityFeatures observed = ComputeEntityFeatures(entity, field, points, {facing}, camera, 1);
  CHECK(observed.candidates[0][EntityFeatures::kInView] == Approx(1.0));
  CHECK(observed.candidates[0][EntityFeatures::kUnobservedInView] == 0.0f);
  CHECK(observed.candidates[0][EntityFeatures::kObservedShare] == Approx(1.0));
}

}  // namespace
}  // namespace nbv::vin
