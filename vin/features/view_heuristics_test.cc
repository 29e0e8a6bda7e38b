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

// By hand: an 8^3 field (0.5 m voxels) observed free everywhere but a wall of points at y in
// [2.5, 3.0) m; a camera at y = 0.25 m. Its central ray forward samples y = 0.25 + 0.2 k: free
// up to k = 11, the wall at k = 12 (y = 2.65). Backward, the first sample (y = 0.05) is inside,
// the other 19 leave the cube: unknown.
TEST_CASE("ViewRayFeatures: first surface, free and unobserved lengths, by hand", "[vin]") {
  constexpr int kSize = 8;
  std::vector<float> channels = Field(kSize, false);
  const size_t voxels = static_cast<size_t>(kSize) * kSize * kSize;
  for (int z = 0; z < kSize; ++z) {
    for (int y = 0; y < kSize; ++y) {
      for (int x = 0; x < kSize; ++x) {
        const size_t v = (static_cast<size_t>(z) * kSize + y) * kSize + x;
        if (y == 5) {
          channels[kOccupiedByPoints * voxels + v] = 1.0f;
        } else {
          channels[kFree * voxels + v] = 1.0f;
        }
      }
    }
  }
  const geometry::Rigid3d identity;
  const Eigen::Vector3d centre(0.1, 0.25, 0.1);  // off the voxel faces
  const auto forward = MarchViewRays(
      channels.data(), kSize, 2.0, identity, Looking(centre, Eigen::Vector3d::UnitY()), 1);
  REQUIRE(forward.size() == 1);
  CHECK(forward[0].hit_step == 12);
  CHECK(forward[0].free == 11.0);
  CHECK(forward[0].unknown == 0.0);
  CHECK_FALSE(forward[0].left_field);
  const auto backward = MarchViewRays(
      channels.data(), kSize, 2.0, identity, Looking(centre, -Eigen::Vector3d::UnitY()), 1);
  CHECK(backward[0].hit_step == 0);
  CHECK(backward[0].free == 1.0);
  CHECK(backward[0].unknown == 19.0);
  CHECK(backward[0].left_field);
  double all = 0, first = 1.0 / 400;  // sum of (k / 20)^2 for k = 1..20, and k = 1's
  for (int k = 1; k <= 20; ++k) all += k * k / 400.0;
  CHECK(backward[0].unknown_volume == Approx(all - first));

  const std::vector<geometry::Rigid3d> forward_and_backward = {
      Looking(centre, Eigen::Vector3d::UnitY()), Looking(centre, -Eigen::Vector3d::UnitY())};
  const auto features =
      ViewRayFeaturesOf(channels.data(), kSize, 2.0, identity, forward_and_backward, 1);
  REQUIRE(features.size() == 2);
  CHECK(features[0][ViewRayFeatures::kHitDepthMean] == Approx(0.6));
  CHECK(features[0][ViewRayFeatures::kFreeLength] == Approx(0.55));
  CHECK(features[0][ViewRayFeatures::kHitFraction] == 1.0f);
  CHECK(features[0][ViewRayFeatures::kUnobservedLength] == 0.0f);
  CHECK(features[0][ViewRayFeatures::kFrontierHitFraction] == 0.0f);
  CHECK(features[1][ViewRayFeatures::kHitDepthMean] == 1.0f);
  CHECK(features[1][ViewRayFeatures::kUnobservedLength] == Approx(0.95));
  CHECK(features[1][ViewRayFeatures::kLeftFieldFraction] == 1.0f);
  CHECK(features[1][ViewRayFeatures::kUnobservedVolume] == Approx((all - first) / all));

  // The map keeps each ray in its own cell: the hand-counted rays above, forward then backward.
  const auto map = ViewRayMapOf(channels.data(), kSize, 2.0, identity, forward_and_backward, 1);
  REQUIRE(map.size() == 2 * ViewRayMap::kCount);
  CHECK(map[ViewRayMap::kUnobservedLength] == 0.0f);
  CHECK(map[ViewRayMap::kFreeLength] == Approx(0.55));
  CHECK(map[ViewRayMap::kHitDepth] == Approx(0.6));
  CHECK(map[ViewRayMap::kLeftField] == 0.0f);
  CHECK(map[ViewRayMap::kUnobservedVolume] == 0.0f);
  const float* back = map.data() + ViewRayMap::kCount;
  CHECK(back[ViewRayMap::kUnobservedLength] == Approx(0.95));
  CHECK(back[ViewRayMap::kFreeLength] == Approx(0.05));
  CHECK(back[ViewRayMap::kHitDepth] == 1.0f);
  CHECK(back[ViewRayMap::kLeftField] == 1.0f);
  CHECK(back[ViewRayMap::kUnobservedVolume] == Approx((all - first) / all));

  // Many rays: each feature is its rays' statistic, brute force over MarchViewRays' rays; and the
  // coverage heuristic is the 9 x 9 march's mean unknown per sample.
  const geometry::Rigid3d side = Looking(centre, Eigen::Vector3d(1, 1, 0.3));
  const auto rays = MarchViewRays(channels.data(), kSize, 2.0, identity, side, 16);
  REQUIRE(rays.size() == 256);
  double hits = 0, depth = 0;
  for (const ViewRay& ray : rays) {
    hits += ray.hit_step > 0;
    depth += ray.hit_step > 0 ? ray.hit_step / 20.0 : 1.0;
  }
  const auto many = ViewRayFeaturesOf(channels.data(), kSize, 2.0, identity, {side}, 16);
  CHECK(many[0][ViewRayFeatures::kHitFraction] == Approx(hits / 256));
  CHECK(many[0][ViewRayFeatures::kHitDepthMean] == Approx(depth / 256));
  CHECK(hits > 0);
  CHECK(hits < 256);
  // The map's channel planes are the rays in row order; pooled, its hit depth is the feature's.
  const auto side_map = ViewRayMapOf(channels.data(), kSize, 2.0, identity, {side}, 16);
  REQUIRE(side_map.size() == ViewRayMap::kCount * 256);
  double map_depth = 0;
  for (size_t r = 0; r < 256; ++r) {
    const ViewRay& ray = rays[r];
    CHECK(side_map[ViewRayMap::kUnobservedLength * 256 + r] == Approx(ray.unknown / 20));
    CHECK(side_map[ViewRayMap::kLeftField * 256 + r] ==
          (ray.left_field && ray.hit_step == 0 ? 1.0f : 0.0f));
    map_depth += side_map[ViewRayMap::kHitDepth * 256 + r];
  }
  CHECK(map_depth / 256 == Approx(many[0][ViewRayFeatures::kHitDepthMean]));
  double unknown = 0;
  for (const ViewRay& ray : MarchViewRays(channels.data(), kSize, 2.0, identity, side, 9))
    unknown += ray.unknown;
  CHECK(CoverageHeuristic(channels.data(), kSize, 2.0, identity, side) ==
        Approx(unknown / (81 * 20)));
}

}  // namespace
}  // namespace nbv::vin
