// SPDX-License-Identifier: Apache-2.0
#include "vin/features/view_heuristics.h"

#include <catch2/catch.hpp>
#include <cmath>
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

// Brute force: a random 6^3 field in a rotated, shifted voxel frame, cameras in and around it.
// The reference walks each ray in world coordinates as the header describes it (tangent-plane
// grid over the 50 deg cone, 20 samples to 4 m) and finds each sample's voxel by testing it
// against every voxel's box, the world point taken into the voxel frame by the inverse 4 x 4
// matrix; the rays, their pooled features and their map must equal MarchViewRays' and its users'.
TEST_CASE("ViewRayFeatures: equal a brute-force march over every voxel's box", "[vin]") {
  constexpr int kSize = 6, kSide = 5, kSteps = kViewRaySteps;
  constexpr double kHalf = 1.5, kVoxel = 2 * kHalf / kSize;
  const size_t voxels = static_cast<size_t>(kSize) * kSize * kSize;
  Rng rng(31);
  std::vector<float> channels(kNumSceneChannels * voxels);
  for (float& value : channels) value = static_cast<float>(rng.Uniform());
  for (size_t v = 0; v < voxels; ++v)  // sparse surfaces, so that rays go on through the field
    channels[kOccupiedByPoints * voxels + v] = rng.Bernoulli(0.08) ? 1.0f : 0.0f;
  const geometry::Rigid3d T_world_voxel(
      Eigen::Matrix3d(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, -0.4, 1).normalized())),
      Eigen::Vector3d(0.3, -1.1, 0.8));
  const Eigen::Matrix4d T_voxel_world = T_world_voxel.ToMatrix().inverse();
  auto brute_voxel = [&](const Eigen::Vector3d& p_world) -> long {
    const Eigen::Vector3d p = (T_voxel_world * p_world.homogeneous()).head<3>();
    long found = -1;
    for (int z = 0; z < kSize; ++z)
      for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
          const Eigen::Vector3d low(-kHalf + x * kVoxel, y * kVoxel, -kHalf + z * kVoxel);
          if ((p.array() >= low.array()).all() && (p.array() < (low.array() + kVoxel)).all())
            found = (static_cast<long>(z) * kSize + y) * kSize + x;
        }
    return found;
  };
  const double tan_half = std::tan(50.0 * M_PI / 180.0);
  double volume_weight = 0;
  for (int k = 1; k <= kSteps; ++k) volume_weight += std::pow(static_cast<double>(k) / kSteps, 2);

  int hits = 0, left = 0;
  std::vector<geometry::Rigid3d> cams;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d in_cube(
        rng.Uniform(-kHalf, kHalf), rng.Uniform(0, 2 * kHalf), rng.Uniform(-kHalf, kHalf));
    const Eigen::Vector3d axis(rng.Normal(), rng.Normal(), rng.Normal());
    cams.emplace_back(
        Eigen::Matrix3d(Eigen::AngleAxisd(rng.Uniform(0, M_PI), axis.normalized())),
        T_world_voxel *
            (c % 4 == 3 ? Eigen::Vector3d(in_cube + Eigen::Vector3d(0, 3, 0)) : in_cube));
  }
  const auto features =
      ViewRayFeaturesOf(channels.data(), kSize, kHalf, T_world_voxel, cams, kSide);
  const auto map_of = ViewRayMapOf(channels.data(), kSize, kHalf, T_world_voxel, cams, kSide);
  REQUIRE(features.size() == cams.size());
  REQUIRE(map_of.size() == cams.size() * ViewRayMap::kCount * kSide * kSide);
  for (size_t c = 0; c < cams.size(); ++c) {
    const auto rays = MarchViewRays(channels.data(), kSize, kHalf, T_world_voxel, cams[c], kSide);
    REQUIRE(rays.size() == kSide * kSide);
    double unknown_sum = 0, free_sum = 0, depth_sum = 0, depth2_sum = 0, hit_rays = 0,
           left_rays = 0, frontier_rays = 0, volume_sum = 0;
    for (int j = 0; j < kSide; ++j) {
      for (int i = 0; i < kSide; ++i) {
        const double u = -1 + 2.0 * i / (kSide - 1), v = -1 + 2.0 * j / (kSide - 1);
        const Eigen::Vector3d direction =
            cams[c].RotationMatrix() * Eigen::Vector3d(tan_half * u, tan_half * v, 1).normalized();
        double unknown = 0, free = 0, volume = 0;
        int hit = 0;
        bool outside = false;
        for (int k = 1; k <= kSteps && hit == 0; ++k) {
          const double d = static_cast<double>(k) / kSteps;
          const long voxel = brute_voxel(cams[c].translation + direction * 4.0 * d);
          if (voxel < 0) {
            unknown += 1, volume += d * d, outside = true;
            continue;
          }
          unknown += channels[kUnknown * voxels + voxel];
          volume += channels[kUnknown * voxels + voxel] * d * d;
          free += channels[kFree * voxels + voxel];
          if (channels[kOccupiedByPoints * voxels + voxel] == 1.0f) hit = k;
        }
        const ViewRay& ray = rays[static_cast<size_t>(j) * kSide + i];
        CHECK(ray.hit_step == hit);
        CHECK(ray.left_field == outside);
        CHECK(ray.unknown == Approx(unknown));
        CHECK(ray.free == Approx(free).margin(1e-12));
        CHECK(ray.unknown_volume == Approx(volume));
        hits += hit > 0, left += outside;
        const double depth = hit > 0 ? static_cast<double>(hit) / kSteps : 1.0;
        const double left_first = outside && hit == 0 ? 1.0 : 0.0;
        const float* cell = map_of.data() + c * ViewRayMap::kCount * kSide * kSide + j * kSide + i;
        CHECK(cell[ViewRayMap::kUnobservedLength * kSide * kSide] == Approx(unknown / kSteps));
        CHECK(cell[ViewRayMap::kFreeLength * kSide * kSide] == Approx(free / kSteps).margin(1e-6));
        CHECK(cell[ViewRayMap::kHitDepth * kSide * kSide] == Approx(depth));
        CHECK(cell[ViewRayMap::kLeftField * kSide * kSide] == left_first);
        CHECK(cell[ViewRayMap::kUnobservedVolume * kSide * kSide] ==
              Approx(volume / volume_weight));
        unknown_sum += unknown / kSteps, free_sum += free / kSteps,
            volume_sum += volume / volume_weight;
        depth_sum += depth, depth2_sum += depth * depth, hit_rays += hit > 0;
        left_rays += left_first, frontier_rays += hit > 0 && unknown >= 1.0;
      }
    }
    constexpr double n = kSide * kSide;
    const auto& f = features[c];
    CHECK(f[ViewRayFeatures::kUnobservedLength] == Approx(unknown_sum / n));
    CHECK(f[ViewRayFeatures::kFreeLength] == Approx(free_sum / n).margin(1e-6));
    CHECK(f[ViewRayFeatures::kHitDepthMean] == Approx(depth_sum / n));
    CHECK(
        f[ViewRayFeatures::kHitDepthStd] ==
        Approx(std::sqrt(std::max(0.0, depth2_sum / n - std::pow(depth_sum / n, 2)))).margin(1e-5));
    CHECK(f[ViewRayFeatures::kHitFraction] == Approx(hit_rays / n));
    CHECK(f[ViewRayFeatures::kLeftFieldFraction] == Approx(left_rays / n));
    CHECK(f[ViewRayFeatures::kFrontierHitFraction] == Approx(frontier_rays / n));
    CHECK(f[ViewRayFeatures::kUnobservedVolume] == Approx(volume_sum / n));
  }
  // The draw exercises every branch: rays that stop at a surface, rays that leave the cube.
  CHECK(hits > 10);
  CHECK(left > 10);
}

}  // namespace
}  // namespace nbv::vin
