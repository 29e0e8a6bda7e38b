// SPDX-License-Identifier: Apache-2.0
#include "vin/features/vin_features.h"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <random>

#include "geometry/rig_frames.h"
#include "tests/support/temp_dir.h"
#include "util/atomic_file.h"
#include "util/npy.h"

namespace nbv::vin {
namespace {

using Eigen::Vector3d;
using Eigen::Vector3f;

// A raw Aria device at the origin, upright, looking along world +Y: x down, y left, z forward.
geometry::Rigid3d Device() {
  Eigen::Matrix3d R;
  R.col(0) = -Vector3d::UnitZ();
  R.col(1) = -Vector3d::UnitX();
  R.col(2) = Vector3d::UnitY();
  return geometry::Rigid3d(R, Vector3d::Zero());
}

// 20 frames of Device(), no points.
aria::Snippet StillSnippet() {
  aria::Snippet snippet;
  snippet.scene_id = "s";
  for (int f = 0; f < 20; ++f) {
    snippet.T_world_rig.push_back(Device());
    snippet.timestamps_us.push_back(f * 100000);
  }
  return snippet;
}

aria::Snippet TwoPointSnippet() {
  aria::Snippet snippet = StillSnippet();
  snippet.points_world = {Vector3f(0, 2.04f, 0), Vector3f(0.5f, 3, -0.2f)};
  snippet.num_observations = {3, 1};
  snippet.inv_dist_std = {0.001f, 0.002f};
  snippet.dist_std = {0.01f, 0.01f};
  return snippet;
}

TEST_CASE("FeatureOptions::Check refuses a carving range that is not a positive distance",
          "[vin]") {
  std::string error;
  CHECK(FeatureOptions{}.Check(&error));
  for (const double range : {0.0, -1.0, std::nan(""), HUGE_VAL}) {
    FeatureOptions options;
    options.carve_range_m = range;
    CHECK_FALSE(options.Check(&error));
    CHECK(error.find("FeatureOptions::carve_range_m") == 0);
  }
}

TEST_CASE("VIN features: the voxel frame is left / forward / down at the last rig pose", "[vin]") {
  const Eigen::Matrix3d R = VoxelFrame(Device(), geometry::kWorldUp).RotationMatrix();
  CHECK((R.col(0) - (-Vector3d::UnitX())).norm() < 1e-9);  // left
  CHECK((R.col(1) - Vector3d::UnitY()).norm() < 1e-9);     // forward
  CHECK((R.col(2) - (-Vector3d::UnitZ())).norm() < 1e-9);  // down
}

TEST_CASE("VIN features: the scene field is anchored at the last RGB pose, not the rig's",
          "[vin]") {
  // An RGB camera turned 38 deg to the left of the rig about the device's down axis (raw x) and
  // 5 cm to its right.
  aria::Snippet snippet = StillSnippet();
  const double yaw = 38.0 * M_PI / 180.0;
  snippet.T_rig_rgb = geometry::Rigid3d(Eigen::Matrix3d(Eigen::AngleAxisd(-yaw, Vector3d::UnitX())),
                                        Vector3d(0, -0.05, 0));
  const SceneField field = ComputeSceneField(snippet, FeatureOptions{});
  const Eigen::Matrix3d R = field.T_world_voxel.RotationMatrix();
  // Forward (voxel +y) is the RGB axis, levelled: world +Y turned 38 deg towards world -X (left).
  CHECK((R.col(1) - Vector3d(-std::sin(yaw), std::cos(yaw), 0)).norm() < 1e-9);
  CHECK((R.col(2) - (-Vector3d::UnitZ())).norm() < 1e-9);
  CHECK((field.T_world_voxel.translation - snippet.last_T_world_rgb().translation).norm() < 1e-12);
  CHECK((field.T_world_voxel.translation - Vector3d(0.05, 0, 0)).norm() < 1e-12);
}

TEST_CASE("VIN features: scene-field channels on a known configuration", "[vin]") {
  FeatureOptions options;
  const SceneField field = ComputeSceneField(TwoPointSnippet(), options);
  REQUIRE(field.channels.size() == 6u * 48 * 48 * 48);
  int x0, y0, z0, x1, y1, z1;
  const geometry::Rigid3d T_voxel_world = field.T_world_voxel.Inverse();
  REQUIRE(field.VoxelOf(T_voxel_world * Vector3d(0, 2.04, 0), &x0, &y0, &z0));
  REQUIRE(field.VoxelOf(T_voxel_world * Vector3d(0.5, 3, -0.2), &x1, &y1, &z1));
  CHECK(field.at(kOccupiedByPoints, x0, y0, z0) == 1.0f);
  CHECK(field.at(kCountsNorm, x0, y0, z0) == 1.0f);  // seen by all 20 frames
  CHECK(field.at(kUnknown, x0, y0, z0) == 0.0f);
  // Behind the rig (y < 0 is outside the cube) and far to the side: not seen.
  int xs, ys, zs;
  REQUIRE(field.VoxelOf(T_voxel_world * Vector3d(1.9, 0.2, 0), &xs, &ys, &zs));
  CHECK(field.at(kCountsNorm, xs, ys, zs) == 0.0f);
  CHECK(field.at(kUnknown, xs, ys, zs) == 1.0f);
  CHECK(field.at(kOccupancyPrior, x0, y0, z0) == 1.0f);
  CHECK(field.at(kOccupancyPrior, x0 + 1, y0, z0) == 0.5f);  // dilated by one voxel
  CHECK(field.at(kNewSurfacePrior, x0 + 1, y0, z0) ==
        Approx(0.5f * field.at(kUnknown, x0 + 1, y0, z0)));
  // Free space: carved between the camera and the point, not at the point, not elsewhere.
  int xm, ym, zm;
  REQUIRE(field.VoxelOf(T_voxel_world * Vector3d(0, 1, 0), &xm, &ym, &zm));
  CHECK(field.at(kFree, xm, ym, zm) == 1.0f);
  CHECK(field.at(kFree, x0, y0, z0) == 0.0f);
  CHECK(field.at(kFree, x0, y0 + 5, z0) == 0.0f);  // beyond the point
  CHECK(field.at(kFree, 0, 0, 0) == 0.0f);
  CHECK(field.at(kOccupiedByPoints, 0, 0, 0) == 0.0f);
  // Trilinear sampling: full evidence at a voxel all frames see, none outside the cube.
  CHECK(field.Sample(kCountsNorm, field.T_world_voxel * field.VoxelCentre(x0, y0, z0)) ==
        Approx(1.0));
  CHECK(field.Sample(kCountsNorm, Vector3d(0, -3, 0)) == 0.0);
}

TEST_CASE("VIN features: projection statistics and grid on hand-made points", "[vin]") {
  const geometry::CameraModel camera = geometry::CameraModel::Pinhole(50, 50, 59.5, 59.5, 120, 120);
  std::vector<Vector3f> plane;  // fills the whole image at depth 2
  for (int v = 0; v < 120; v += 2) {
    for (int u = 0; u < 120; u += 2) {
      plane.emplace_back((u + 0.25f - 59.5f) / 50 * 2, (v + 0.25f - 59.5f) / 50 * 2, 2.0f);
    }
  }
  std::vector<float> grid;
  ProjectionStats stats = ProjectPoints(plane, {}, camera, geometry::Rigid3d(), 12, &grid);
  CHECK(stats.coverage == 1.0);
  CHECK(stats.empty_fraction == 0.0);
  CHECK(stats.visibility == 1.0);
  CHECK(stats.depth_mean == Approx(2.0));
  CHECK(stats.depth_std == Approx(0.0).margin(1e-6));
  REQUIRE(grid.size() == 3u * 144);
  CHECK(grid[0] == 1.0f);
  CHECK(grid[144 + 77] == Approx(2.0f));
  // Half the points behind the camera: visibility halves unless they weigh nothing.
  std::vector<Vector3f> mixed = plane;
  std::vector<float> weights(plane.size(), 1.0f);
  for (const Vector3f& p : plane) {
    mixed.emplace_back(p.x(), p.y(), -2.0f);
    weights.push_back(0.0f);
  }
  CHECK(ProjectPoints(mixed, {}, camera, geometry::Rigid3d(), 12, nullptr).visibility ==
        Approx(0.5));
  CHECK(ProjectPoints(mixed, weights, camera, geometry::Rigid3d(), 12, nullptr).visibility ==
        Approx(1.0));
  // Points in one corner: one bin of 144.
  const std::vector<Vector3f> corner = {Vector3f(-1.15f, -1.15f, 1.0f)};
  stats = ProjectPoints(corner, {}, camera, geometry::Rigid3d(), 12, nullptr);
  CHECK(stats.coverage == Approx(1.0 / 144));
  CHECK(ProjectPoints({Vector3f(NAN, 0, 1)}, {}, camera, geometry::Rigid3d(), 12, nullptr)
            .visibility == 0.0);
}

TEST_CASE("VIN features: reliability weights and per-candidate features", "[vin]") {
  const FeatureOptions options;
  CHECK(ReliabilityWeight(40, 0.0f, options) == Approx(1.0f));
  CHECK(ReliabilityWeight(40, 0.011f, options) == Approx(0.0f).margin(1e-6));
  CHECK(ReliabilityWeight(0, 0.0f, options) == 0.0f);
  CHECK(ReliabilityWeight(5, 0.004f, options) < ReliabilityWeight(5, 0.001f, options));
  const aria::Snippet snippet = TwoPointSnippet();
  const geometry::CameraModel camera = geometry::CameraModel::Pinhole(50, 50, 59.5, 59.5, 120, 120);
  // An RDF camera at the rig looking at the points, and one far outside the voxel cube.
  Eigen::Matrix3d R;
  R.col(0) = Vector3d::UnitX();
  R.col(1) = -Vector3d::UnitZ();
  R.col(2) = Vector3d::UnitY();
  const std::vector<geometry::Rigid3d> cameras = {geometry::Rigid3d(R, Vector3d(0, 2.0, 0)),
                                                  geometry::Rigid3d(R, Vector3d(20, 0, 0))};
  const SnippetFeatures features = ComputeSnippetFeatures(snippet, cameras, camera, options);
  REQUIRE(features.semidense_stats.size() == 2);
  CHECK(features.semidense_grids.size() == 2u * 3 * 144);
  CHECK(features.semidense_stats[0][2] == Approx(1.0));  // both points visible
  CHECK(features.voxel_evidence[0] == Approx(1.0f));     // in view of every frame
  CHECK(features.voxel_evidence[1] == 0.0f);             // outside the cube
  CHECK(features.voxel_stats[0][0] > 0.0f);              // pooled centres ahead are in view
}

TEST_CASE("VIN features: an external scene field in the .npy contract replaces the computed one",
          "[vin]") {
  const aria::Snippet snippet = TwoPointSnippet();
  FeatureOptions options;
  const SceneField computed = ComputeSceneField(snippet, options);
  testing::TempDir dir;
  std::filesystem::create_directories(dir.File("s"));
  const int64_t v = computed.size;
  std::vector<float> shifted = computed.channels;
  for (float& value : shifted) value = 1.0f - value;  // a field the geometry would not give
  WriteFileAtomically(dir.File("s/000000_field.npy"),
                      NpyBytes<float>({kNumSceneChannels, v, v, v}, shifted));
  const Eigen::Matrix4d m = computed.T_world_voxel.ToMatrix();
  std::ofstream(dir.File("s/000000_field.json"))
      << "{\"half_extent_m\": 2.0, \"T_world_voxel\": [" << m(0, 0) << "," << m(0, 1) << ","
      << m(0, 2) << "," << m(0, 3) << "," << m(1, 0) << "," << m(1, 1) << "," << m(1, 2) << ","
      << m(1, 3) << "," << m(2, 0) << "," << m(2, 1) << "," << m(2, 2) << "," << m(2, 3) << "]}";
  options.external_field_dir = dir.path();
  const geometry::CameraModel camera = geometry::CameraModel::Pinhole(50, 50, 59.5, 59.5, 120, 120);
  const SnippetFeatures features = ComputeSnippetFeatures(snippet, {Device()}, camera, options);
  CHECK(features.field.channels == shifted);
  CHECK((features.field.T_world_voxel.translation - computed.T_world_voxel.translation).norm() <
        1e-9);
  // v_q comes from the external counts channel: 1 - computed counts at the camera centre.
  CHECK(features.voxel_evidence[0] ==
        Approx(1.0 - computed.Sample(kCountsNorm, Device().translation)).margin(1e-5));

  // Contract violations name the file and the field.
  std::ofstream(dir.File("s/000000_field.json"))
      << R"({"half_extent_m": 3.0, "T_world_voxel": [1,0,0,0, 0,1,0,0, 0,0,1,0]})";
  CHECK_THROWS_WITH(ComputeSnippetFeatures(snippet, {Device()}, camera, options),
                    Catch::Contains("000000_field.json") && Catch::Contains("half_extent_m"));
  std::ofstream(dir.File("s/000000_field.json"))
      << R"({"half_extent_m": 2.0, "T_world_voxel": [2,0,0,0, 0,1,0,0, 0,0,1,0]})";
  CHECK_THROWS_WITH(ComputeSnippetFeatures(snippet, {Device()}, camera, options),
                    Catch::Contains("not a rotation"));
  WriteFileAtomically(dir.File("s/000000_field.npy"),
                      NpyBytes<float>({5, v, v, v}, std::vector<float>(5 * v * v * v, 0.0f)));
  CHECK_THROWS_WITH(ComputeSnippetFeatures(snippet, {Device()}, camera, options),
                    Catch::Contains("000000_field.npy") && Catch::Contains("shape"));
}

// 500 points ahead of the device and 9 candidates beside it.
aria::Snippet DenseSnippet() {
  aria::Snippet snippet = TwoPointSnippet();
  for (int i = 0; i < 500; ++i) {
    snippet.points_world.push_back(
        Vector3f(0.01f * (i % 50) - 0.25f, 1.5f + 0.002f * i, 0.1f * (i % 7) - 0.3f));
    snippet.num_observations.push_back(1 + i % 9);
    snippet.inv_dist_std.push_back(0.001f * (i % 11));
    snippet.dist_std.push_back(0.01f);
  }
  return snippet;
}

std::vector<geometry::Rigid3d> NineCandidates() {
  std::vector<geometry::Rigid3d> cams;
  for (int c = 0; c < 9; ++c)
    cams.push_back(
        geometry::Rigid3d(Device().RotationMatrix(), Vector3d(0.1 * c - 0.4, 0.2, -0.1)));
  return cams;
}

TEST_CASE("VIN features: identical for 1 and 2 threads", "[vin]") {
  const aria::Snippet snippet = DenseSnippet();
  const std::vector<geometry::Rigid3d> cams = NineCandidates();
  const geometry::CameraModel camera = geometry::CameraModel::Pinhole(50, 50, 59.5, 59.5, 120, 120);
  FeatureOptions one, two;
  one.num_threads = 1;
  two.num_threads = 2;
  const SnippetFeatures a = ComputeSnippetFeatures(snippet, cams, camera, one);
  const SnippetFeatures b = ComputeSnippetFeatures(snippet, cams, camera, two);
  CHECK(a.field.channels == b.field.channels);
  CHECK(a.semidense_stats == b.semidense_stats);
  CHECK(a.semidense_grids == b.semidense_grids);
  CHECK(a.voxel_evidence == b.voxel_evidence);
  CHECK(a.voxel_stats == b.voxel_stats);
  CHECK(a.semidense_stats[4][2] >
        0.0f);  // some points are visible, so the comparison is not vacuous
}

// StillSnippet with 500 random points ahead of it, off the voxel grid (DenseSnippet's lie on voxel
// faces, where the last bit of a levelled frame decides the voxel).
aria::Snippet RandomPointSnippet(uint32_t seed) {
  aria::Snippet snippet = StillSnippet();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (int i = 0; i < 500; ++i) {
    snippet.points_world.emplace_back(
        3 * unit(rng) - 1.5f, 0.5f + 3 * unit(rng), 2 * unit(rng) - 1);
    snippet.num_observations.push_back(1 + i % 9);
    snippet.inv_dist_std.push_back(0.001f * (i % 11));
    snippet.dist_std.push_back(0.01f);
  }
  return snippet;
}

// How far the field's view counts and free space differ from their definitions, computed by
// testing every voxel against every frame and every step of every ray.
struct ReferenceDifferences {
  size_t counts_differ = 0, free_differ = 0;
  size_t partly_seen = 0, free = 0;  // so that a comparison is not vacuous
};

ReferenceDifferences CompareWithReference(const aria::Snippet& snippet,
                                          const FeatureOptions& options) {
  const SceneField field = ComputeSceneField(snippet, options);
  const int n = field.size;
  const geometry::Rigid3d T_voxel_world = field.T_world_voxel.Inverse();
  const double min_cos = std::cos(options.view_half_angle_deg * M_PI / 180.0);
  std::vector<int> counts(static_cast<size_t>(n) * n * n, 0);
  std::vector<uint8_t> carved(counts.size(), 0);
  auto index = [n](int x, int y, int z) { return (static_cast<size_t>(z) * n + y) * n + x; };
  for (size_t f = 0; f < snippet.T_world_rig.size(); ++f) {
    const Vector3d origin = T_voxel_world * snippet.T_world_rig[f].translation;
    const Vector3d forward =
        T_voxel_world.rotation * snippet.T_world_rig[f].RotationMatrix().col(2);
    for (int z = 0; z < n; ++z) {
      for (int y = 0; y < n; ++y) {
        for (int x = 0; x < n; ++x) {
          const Vector3d ray = field.VoxelCentre(x, y, z) - origin;
          const double squared = ray.squaredNorm(), along = ray.dot(forward);
          if (squared <= options.carve_range_m * options.carve_range_m && along >= 0 &&
              along * along >= min_cos * min_cos * squared)
            ++counts[index(x, y, z)];
        }
      }
    }
    if (f % options.carve_frame_stride != 0) continue;
    const double step = 0.5 * 2.0 * options.half_extent_m / n;
    for (const Vector3f& point : snippet.points_world) {
      const Vector3d p = T_voxel_world * point.cast<double>(), ray = p - origin;
      const double length = ray.norm();
      if (length > options.carve_range_m || length < 1e-6 || ray.dot(forward) <= 0) continue;
      int px, py, pz, x, y, z;
      const bool point_inside = field.VoxelOf(p, &px, &py, &pz);
      for (int k = 0; k < static_cast<int>(length / step); ++k) {
        if (!field.VoxelOf(origin + ray * (k * step / length), &x, &y, &z)) continue;
        if (point_inside && x == px && y == py && z == pz) break;
        carved[index(x, y, z)] = 1;
      }
    }
  }
  const int max_count = *std::max_element(counts.begin(), counts.end());
  ReferenceDifferences differences;
  for (int z = 0; z < n; ++z) {
    for (int y = 0; y < n; ++y) {
      for (int x = 0; x < n; ++x) {
        const size_t i = index(x, y, z);
        const float counts_norm = static_cast<float>(std::log1p(counts[i]) / std::log1p(max_count));
        differences.counts_differ += field.at(kCountsNorm, x, y, z) != counts_norm;
        const bool is_free = carved[i] && field.at(kOccupiedByPoints, x, y, z) == 0;
        differences.free_differ += field.at(kFree, x, y, z) != (is_free ? 1.0f : 0.0f);
        differences.partly_seen += counts[i] > 0 && counts[i] < max_count;
        differences.free += is_free;
      }
    }
  }
  return differences;
}

// A walk that turns and leaves the cube, with points inside it and far outside: the field's
// shortcuts (view counts decided per block of voxels, carving clipped to the cube, its steps
// taken four at a time in float) must give what testing every voxel and every step gives.
TEST_CASE("VIN features: view counts and carving equal the voxel-by-voxel reference", "[vin]") {
  aria::Snippet snippet = RandomPointSnippet(7);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < 300; ++i)  // beyond the cube on every side
    snippet.points_world.emplace_back(12 * unit(rng) - 6, 10 * unit(rng) - 3, 8 * unit(rng) - 4);
  snippet.num_observations.resize(snippet.points_world.size(), 2);
  snippet.inv_dist_std.resize(snippet.points_world.size(), 0.001f);
  snippet.dist_std.resize(snippet.points_world.size(), 0.01f);
  for (size_t f = 0; f < snippet.T_world_rig.size(); ++f) {
    const double yaw = 0.4 * static_cast<double>(f), pitch = 0.3 * std::sin(f);
    const Eigen::Matrix3d turn =
        (Eigen::AngleAxisd(yaw, Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Vector3d::UnitX()))
            .toRotationMatrix();
    snippet.T_world_rig[f] = geometry::Rigid3d(turn * Device().RotationMatrix(),
                                               Vector3d(0.3 * f - 4.0, 0.2 * f - 1.0, 0.05 * f));
  }
  FeatureOptions options;
  options.carve_frame_stride = 3;
  const ReferenceDifferences differences = CompareWithReference(snippet, options);
  CHECK(differences.counts_differ == 0);
  CHECK(differences.free_differ == 0);
  // Not vacuous: partly seen voxels (cone boundaries inside the cube) and carved ones exist.
  CHECK(differences.partly_seen > 48 * 48 * 48 / 10);
  CHECK(differences.free > 1000);
}

// Frames and points on voxel corners: rays along the grid's axes and diagonals put steps on voxel
// faces (to rounding), where the float steps cannot tell the voxel and VoxelOf's arithmetic must.
TEST_CASE("VIN features: carving along voxel faces equals the step-by-step reference", "[vin]") {
  aria::Snippet snippet = StillSnippet();
  FeatureOptions options;
  options.carve_frame_stride = 1;
  const geometry::Rigid3d T_world_voxel = ComputeSceneField(snippet, options).T_world_voxel;
  const double voxel = 2.0 * options.half_extent_m / options.grid_size;
  auto corner = [&](int i, int j, int l) {
    return T_world_voxel * Vector3d(-options.half_extent_m + i * voxel,
                                    j * voxel,
                                    -options.half_extent_m + l * voxel);
  };
  for (int f = 0; f + 1 < 20; ++f)  // the last frame anchors the voxel frame: left as it is
    snippet.T_world_rig[f].translation = corner(24 + f % 3 - 1, -6 + f % 4, 24 + f % 5 - 2);
  for (const int i : {4, 12, 23, 24, 25, 36, 44}) {
    for (const int j : {6, 18, 30, 42}) {
      for (const int l : {4, 12, 24, 36, 44})
        snippet.points_world.push_back(corner(i, j, l).cast<float>());
    }
  }
  snippet.num_observations.assign(snippet.points_world.size(), 2);
  snippet.inv_dist_std.assign(snippet.points_world.size(), 0.001f);
  snippet.dist_std.assign(snippet.points_world.size(), 0.01f);
  const ReferenceDifferences differences = CompareWithReference(snippet, options);
  CHECK(differences.free_differ == 0);
  CHECK(differences.counts_differ == 0);
  CHECK(differences.free > 1000);
}

// A fine grid (0.125 mm voxels) seen from 5 m: the rays reach 40000 voxels, beyond the 1000 within
// which the float steps' error is bounded, so every step takes VoxelOf's arithmetic.
TEST_CASE("VIN features: carving from beyond float's reach equals the step-by-step reference",
          "[vin]") {
  aria::Snippet snippet = StillSnippet();
  FeatureOptions options;
  options.grid_size = 64;
  options.half_extent_m = 0.004;
  options.carve_frame_stride = 6;
  const geometry::Rigid3d T_world_voxel = ComputeSceneField(snippet, options).T_world_voxel;
  for (int f = 0; f + 1 < 20; ++f)
    snippet.T_world_rig[f].translation =
        T_world_voxel * Vector3d(0.7 + 1.3e-3 * f, -4.7 - 2.1e-3 * f, -0.4);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < 30; ++i) {  // few rays, so that a wrong step is not hidden by another ray
    snippet.points_world.push_back(
        (T_world_voxel *
         Vector3d(0.008 * unit(rng) - 0.004, 0.008 * unit(rng), 0.008 * unit(rng) - 0.004))
            .cast<float>());
  }
  snippet.num_observations.assign(snippet.points_world.size(), 2);
  snippet.inv_dist_std.assign(snippet.points_world.size(), 0.001f);
  snippet.dist_std.assign(snippet.points_world.size(), 0.01f);
  const ReferenceDifferences differences = CompareWithReference(snippet, options);
  CHECK(differences.free_differ == 0);
  CHECK(differences.free > 300);
}

// Candidates look every way from inside a cloud of points: the cells of points dismissed by the
// cone test must not change any statistic or grid (each compared with a plain projection).
TEST_CASE("VIN features: skipping points outside the view changes no projection", "[vin]") {
  aria::Snippet snippet = StillSnippet();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < 3000; ++i) {
    snippet.points_world.emplace_back(8 * unit(rng) - 4, 8 * unit(rng) - 4, 3 * unit(rng) - 1);
    snippet.num_observations.push_back(1 + i % 7);
    snippet.inv_dist_std.push_back(0.0005f * (i % 13));
    snippet.dist_std.push_back(0.01f);
  }
  std::vector<geometry::Rigid3d> cams;
  for (int c = 0; c < 24; ++c) {
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.7 * c, Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(0.4 * std::sin(c), Vector3d::UnitX()))
                                  .toRotationMatrix();
    cams.emplace_back(R * Device().RotationMatrix(), Vector3d(0.1 * (c % 5), -0.2, 0.3));
  }
  const FeatureOptions options;
  for (const geometry::CameraModel& camera :
       {geometry::CameraModel::Pinhole(50, 50, 59.5, 59.5, 120, 120),
        geometry::CameraModel::Pinhole(150, 150, 59.5, 59.5, 120, 120)}) {
    const SnippetFeatures features = ComputeSnippetFeatures(snippet, cams, camera, options);
    std::vector<float> weights;
    for (size_t i = 0; i < snippet.num_points(); ++i)
      weights.push_back(
          ReliabilityWeight(snippet.num_observations[i], snippet.inv_dist_std[i], options));
    const size_t grid_values = 3 * options.semidense_grid * options.semidense_grid;
    int seen_by_some = 0;
    for (size_t c = 0; c < cams.size(); ++c) {
      std::vector<float> grid;
      const ProjectionStats plain = ProjectPoints(
          snippet.points_world, weights, camera, cams[c], options.semidense_grid, &grid);
      CHECK(features.semidense_stats[c] == plain.ToArray());
      CHECK(std::equal(
          grid.begin(),
          grid.end(),
          features.semidense_grids.begin() + static_cast<std::ptrdiff_t>(c * grid_values)));
      seen_by_some += plain.visibility > 0.01;
    }
    CHECK(seen_by_some >= 20);  // not vacuous: most candidates see some points
  }
}

TEST_CASE("VIN features: a Y-up world gives the features of the same world Z-up", "[vin]") {
  Eigen::Matrix3d z_to_y;  // z -> y, y -> -z: exact in floating point
  z_to_y << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  auto turn = [&](const geometry::Rigid3d& T) {
    return geometry::Rigid3d(z_to_y * T.RotationMatrix(), z_to_y * T.translation);
  };
  const aria::Snippet snippet = RandomPointSnippet(7);
  aria::Snippet turned = snippet;
  turned.gravity_world = Vector3d(0, -9.81, 0);
  for (geometry::Rigid3d& T : turned.T_world_rig) T = turn(T);
  for (Vector3f& p : turned.points_world) p = z_to_y.cast<float>() * p;
  std::vector<geometry::Rigid3d> cams = NineCandidates(), turned_cams;
  for (const geometry::Rigid3d& T : cams) turned_cams.push_back(turn(T));
  const geometry::CameraModel camera = geometry::CameraModel::Pinhole(50, 50, 59.5, 59.5, 120, 120);
  const SnippetFeatures a = ComputeSnippetFeatures(snippet, cams, camera, FeatureOptions{});
  const SnippetFeatures b = ComputeSnippetFeatures(turned, turned_cams, camera, FeatureOptions{});
  CHECK((z_to_y * a.field.T_world_voxel.RotationMatrix() - b.field.T_world_voxel.RotationMatrix())
            .norm() < 1e-12);
  CHECK(a.field.channels == b.field.channels);
  CHECK(a.semidense_stats == b.semidense_stats);
  CHECK(a.voxel_stats == b.voxel_stats);
  // Levelled against +Z instead, the turned world's features differ: the check above is not
  // vacuous.
  turned.gravity_world = Vector3d(0, 0, -9.81);
  CHECK(ComputeSceneField(turned, FeatureOptions{}).channels != a.field.channels);
}

TEST_CASE("VIN features: a yawed and shifted copy of the whole snippet gives the same features",
          "[vin]") {
  // The augmentation the paper's training could use (a global yaw and translation of snippet,
  // candidates and field) changes no input of this model: every feature is relative to the
  // snippet's own gravity-aligned frames. A quarter turn about world up is exact in floating
  // point; the shift moves points by whole metres.
  Eigen::Matrix3d yaw;
  yaw << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  const Vector3d shift(2, -1, 0);
  auto move = [&](const geometry::Rigid3d& T) {
    return geometry::Rigid3d(yaw * T.RotationMatrix(), yaw * T.translation + shift);
  };
  const aria::Snippet snippet = RandomPointSnippet(11);
  aria::Snippet moved = snippet;
  for (geometry::Rigid3d& T : moved.T_world_rig) T = move(T);
  for (Vector3f& p : moved.points_world) p = (yaw * p.cast<double>() + shift).cast<float>();
  std::vector<geometry::Rigid3d> cams = NineCandidates(), moved_cams;
  for (const geometry::Rigid3d& T : cams) moved_cams.push_back(move(T));
  const geometry::CameraModel camera = geometry::CameraModel::Pinhole(50, 50, 59.5, 59.5, 120, 120);
  const SnippetFeatures a = ComputeSnippetFeatures(snippet, cams, camera, FeatureOptions{});
  const SnippetFeatures b = ComputeSnippetFeatures(moved, moved_cams, camera, FeatureOptions{});
  CHECK((b.field.T_world_voxel.translation - a.field.T_world_voxel.translation - shift).norm() <
        1e-12);  // the grid moved with the snippet
  CHECK(a.field.channels == b.field.channels);
  REQUIRE(a.semidense_stats.size() == b.semidense_stats.size());
  for (size_t c = 0; c < a.semidense_stats.size(); ++c) {
    for (int k = 0; k < 5; ++k) {
      CHECK(a.semidense_stats[c][k] == Approx(b.semidense_stats[c][k]).margin(1e-5));
      CHECK(a.voxel_stats[c][k] == Approx(b.voxel_stats[c][k]).margin(1e-5));
    }
  }
  REQUIRE(a.semidense_grids.size() == b.semidense_grids.size());
  size_t differing = 0;
  for (size_t i = 0; i < a.semidense_grids.size(); ++i)
    differing += std::abs(a.semidense_grids[i] - b.semidense_grids[i]) > 1e-4f ? 1 : 0;
  CHECK(differing == 0);
}

}  // namespace
}  // namespace nbv::vin
