// SPDX-License-Identifier: Apache-2.0
#include "vin/features/view_heuristics.h"

#include <catch2/catch.hpp>
#include <vector>

#include "vin/features/vin_features.h"

namespace nbv::vin {
namespace {

// A 24^3 field over the 4 m cube, identity voxel frame (x left, y forward, z down), every voxel
// observed (unknown 0) unless `unknown_everywhere`.
std::vector<float> Field(int size, bool unknown_everywhere) {
  std::vector<float> channels(static_cast<size_t>(kNumSceneChannels) * size * size * size, 0.0f);
  if (unknown_everywhere) {
    std::fill(channels.begin() + static_cast<size_t>(kUnknown) * size * size * size,
              channels.begin() + static_cast<size_t>(kUnknown + 1) * size * size * size,
              1.0f);
  }
  return channels;
}

// A camera at `position` (voxel frame) looking along `forward`, image y along +z (down).
geometry::Rigid3d Looking(const Eigen::Vector3d& position, const Eigen::Vector3d& forward) {
  Eigen::Matrix3d R;
  R.col(2) = forward.normalized();
  R.col(1) =
      (Eigen::Vector3d::UnitZ() - R.col(2).dot(Eigen::Vector3d::UnitZ()) * R.col(2)).normalized();
  R.col(0) = R.col(1).cross(R.col(2));
  geometry::Rigid3d pose;
  pose.rotation = Eigen::Quaterniond(R);
  pose.translation = position;
  return pose;
}

TEST_CASE("CoverageHeuristic: unobserved space in view, outside the field included, up to surfaces",
          "[vin]") {
  constexpr int kSize = 24;
  constexpr double kHalf = 2.0;
  const geometry::Rigid3d identity;
  const Eigen::Vector3d near_entry(0, 0.1, 0);
  std::vector<float> observed = Field(kSize, false);
  const std::vector<float> unobserved = Field(kSize, true);
  const geometry::Rigid3d into_field = Looking(near_entry, Eigen::Vector3d::UnitY());
  const geometry::Rigid3d out_of_field = Looking(near_entry, -Eigen::Vector3d::UnitY());
  // Nothing observed: everything in view is new.
  CHECK(CoverageHeuristic(unobserved.data(), kSize, kHalf, identity, into_field) == Approx(1.0));
  // All observed: looking into the field sees little new (what lies beyond its 4 m), looking out
  // of it sees only space the field does not cover, which the snippet has not observed.
  const double into = CoverageHeuristic(observed.data(), kSize, kHalf, identity, into_field);
  CHECK(into < 0.3);
  CHECK(CoverageHeuristic(observed.data(), kSize, kHalf, identity, out_of_field) == Approx(1.0));
  // A surface 1 m ahead (a slab of occupied voxels across the field) hides what lies behind it.
  const size_t voxels = static_cast<size_t>(kSize) * kSize * kSize;
  for (int z = 0; z < kSize; ++z) {
    for (int x = 0; x < kSize; ++x) {
      observed[kOccupiedByPoints * voxels + (static_cast<size_t>(z) * kSize + 7) * kSize + x] = 1;
    }
  }
  CHECK(CoverageHeuristic(observed.data(), kSize, kHalf, identity, into_field) < 0.5 * into);
}

}  // namespace
}  // namespace nbv::vin
