// SPDX-License-Identifier: Apache-2.0
#include "oracle/candidate_generator.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "geometry/rig_frames.h"
#include "util/errors.h"
#include "util/random.h"

namespace nbv::oracle {
namespace {

using Eigen::Vector3d;
using geometry::Rigid3d;

constexpr double kRadToDeg = 180.0 / M_PI;

// A raw Aria device pose at (0, 0, 1.5) looking along +Y, tilted down 10 deg.
Rigid3d Device() {
  Eigen::Matrix3d luf;
  const Vector3d forward = Vector3d(0, std::cos(0.17), -std::sin(0.17));
  luf.col(2) = forward;
  luf.col(0) = geometry::kWorldUp.cross(forward).normalized();
  luf.col(1) = forward.cross(luf.col(0));
  return geometry::UndoRotateYawCw90(Rigid3d(luf, Vector3d(0, 0, 1.5)));
}

geometry::TriangleMesh FarAwayTriangle() {
  geometry::TriangleMesh mesh;
  mesh.vertices = {{100, 100, 100}, {101, 100, 100}, {100, 101, 100}};
  mesh.faces = {{0, 1, 2}};
  return mesh;
}

// A wall x = 0.8 covering y in [-5, 5], z in [-5, 5].
geometry::TriangleMesh Wall() {
  geometry::TriangleMesh mesh;
  mesh.vertices = {{0.8f, -5, -5}, {0.8f, 5, -5}, {0.8f, 5, 5}, {0.8f, -5, 5}};
  mesh.faces = {{0, 1, 2}, {0, 2, 3}};
  return mesh;
}

const Eigen::AlignedBox3d kHuge(Vector3d::Constant(-50), Vector3d::Constant(50));

TEST_CASE("Candidates: centres respect radius, azimuth and elevation caps", "[oracle]") {
  const geometry::TriangleMesh mesh = FarAwayTriangle();
  const geometry::MeshRaycaster raycaster(mesh);
  CandidateOptions options;
  options.num_candidates = 2000;
  const CandidateSet set = GenerateCandidates(
      Device(), geometry::kWorldUp, "scene", 0, MeshRules(kHuge, raycaster, options), options);
  REQUIRE(set.shell.size() == 4000);
  CHECK(set.kept.size() == 2000);
  CHECK(set.count(RejectionReason::kOverCap) == 2000);
  // The sampling frame is gravity aligned (+Y up) and keeps the reference heading.
  CHECK((set.T_world_sampling.RotationMatrix().col(1) - geometry::kWorldUp).norm() < 1e-9);
  CHECK(set.T_world_sampling.RotationMatrix().col(2).y() > 0.99);
  int left = 0;
  for (const Candidate& candidate : set.shell) {
    const Vector3d local = set.T_world_sampling.Inverse() * candidate.T_world_cam.translation;
    const double radius = local.norm();
    CHECK(radius >= 0.5);
    CHECK(radius <= 1.8);
    const double azimuth = std::atan2(local.x(), local.z()) * kRadToDeg;
    const double elevation = std::asin(local.y() / radius) * kRadToDeg;
    CHECK(std::abs(azimuth) <= 85.0 + 1e-9);
    CHECK(elevation >= -20.0 - 1e-9);
    CHECK(elevation <= 25.0 + 1e-9);
    left += azimuth > 0 ? 1 : 0;
  }
  // Uniform directions squeezed without rejection: both halves equally likely.
  CHECK(std::abs(left / 4000.0 - 0.5) < 0.04);
}

TEST_CASE("Candidates: look-away orientation with box-uniform jitter, roll-free", "[oracle]") {
  const geometry::TriangleMesh mesh = FarAwayTriangle();
  const geometry::MeshRaycaster raycaster(mesh);
  CandidateOptions options;
  options.num_candidates = 500;
  options.oversample_factor = 1.0;
  const CandidateSet set = GenerateCandidates(
      Device(), geometry::kWorldUp, "scene", 3, MeshRules(kHuge, raycaster, options), options);
  double max_yaw = 0, max_pitch = 0;
  for (const Candidate& candidate : set.shell) {
    const Eigen::Matrix3d R = candidate.T_world_cam.RotationMatrix();
    // The base (look-away) frame: z radial from the reference, y towards up.
    const Vector3d radial =
        (candidate.T_world_cam.translation - set.T_world_reference.translation).normalized();
    Eigen::Matrix3d base;
    base.col(2) = radial;
    base.col(1) = (geometry::kWorldUp - geometry::kWorldUp.dot(radial) * radial).normalized();
    base.col(0) = base.col(1).cross(radial);
    // In the base LUF frame, the optical axis has yaw about +Y and pitch about +X within the caps.
    const Vector3d axis = base.transpose() * R.col(2);
    // No roll: the jitter Ry(yaw) Rx(pitch) keeps the LUF x axis in the base x-z plane.
    const Eigen::Matrix3d delta = base.transpose() * (R * geometry::RotationZ(M_PI));
    CHECK(std::abs(delta(1, 0)) < 1e-9);
    const double pitch = std::asin(std::clamp(-axis.y(), -1.0, 1.0)) * kRadToDeg;
    const double yaw = std::atan2(axis.x(), axis.z()) * kRadToDeg;
    CHECK(std::abs(yaw) <= 60.0 + 1e-6);
    CHECK(std::abs(pitch) <= 30.0 + 1e-6);
    max_yaw = std::max(max_yaw, std::abs(yaw));
    max_pitch = std::max(max_pitch, std::abs(pitch));
  }
  CHECK(max_yaw > 55.0);  // the full range is used (the original's reading)
  CHECK(max_pitch > 27.0);
  options.yaw_jitter_deg = options.pitch_jitter_deg = 0;
  const CandidateSet straight = GenerateCandidates(
      Device(), geometry::kWorldUp, "scene", 3, MeshRules(kHuge, raycaster, options), options);
  for (const Candidate& candidate : straight.shell) {
    const Vector3d radial =
        (candidate.T_world_cam.translation - straight.T_world_reference.translation).normalized();
    CHECK((candidate.T_world_cam.RotationMatrix().col(2) - radial).norm() < 1e-9);
  }
}

TEST_CASE("Candidates: pruning rules record why a candidate was rejected", "[oracle]") {
  const geometry::TriangleMesh mesh = Wall();
  const geometry::MeshRaycaster raycaster(mesh);
  // Reference at the origin looking along +X toward the wall 0.8 m away (LUF after the correction).
  Eigen::Matrix3d luf;
  luf.col(2) = Vector3d::UnitX();
  luf.col(1) = Vector3d::UnitZ();
  luf.col(0) = luf.col(1).cross(luf.col(2));
  const Rigid3d device = geometry::UndoRotateYawCw90(Rigid3d(luf, Vector3d::Zero()));
  CandidateOptions options;
  options.num_candidates = 400;
  const Eigen::AlignedBox3d bounds(Vector3d(-3, -3, -0.5), Vector3d(3, 3, 0.5));
  const CandidateSet set = GenerateCandidates(
      device, geometry::kWorldUp, "scene", 1, MeshRules(bounds, raycaster, options), options);
  CHECK(set.count(RejectionReason::kOutsideOccupancy) > 0);
  CHECK(set.count(RejectionReason::kTooCloseToMesh) > 0);
  CHECK(set.count(RejectionReason::kPathCollision) > 0);
  CHECK(set.count(RejectionReason::kNone) + set.count(RejectionReason::kOverCap) > 0);
  for (const Candidate& candidate : set.shell) {
    const Vector3d c = candidate.T_world_cam.translation;
    switch (candidate.rejection) {
      case RejectionReason::kOutsideOccupancy:
        CHECK_FALSE(bounds.contains(c));
        break;
      case RejectionReason::kTooCloseToMesh:
        CHECK(bounds.contains(c));
        CHECK(std::abs(c.x() - 0.8) <= 0.2);
        break;
      case RejectionReason::kPathCollision:
        CHECK(std::abs(c.x() - 0.8) > 0.2);
        CHECK(c.x() > 0.8);  // behind the wall: the path crosses it
        break;
      default:
        CHECK(bounds.contains(c));
        CHECK(c.x() < 0.6);
        break;
    }
  }
}

// State 1 of the episode from snippet 0: its rig has walked to within 5 cm of the wall x = 0.8,
// where every path starts inside the path clearance, after poses 2.8 m and 1.8 m from it.
aria::Snippet WedgedState() {
  aria::Snippet state;
  state.scene_id = "scene";
  state.episode_step = 1;
  state.index = aria::EpisodeSnippetIndex(0, 1);
  for (const double x : {-2.0, -1.0, 0.75}) {
    state.T_world_rig.push_back(Rigid3d(Device().rotation, Vector3d(x, 0, 1.5)));
    state.timestamps_us.push_back(static_cast<int64_t>(state.timestamps_us.size()) * 100000);
  }
  state.occupancy_bounds = kHuge;
  return state;
}

TEST_CASE("Candidates: an episode state in a dead end backs out along its history", "[oracle]") {
  const geometry::TriangleMesh mesh = Wall();
  const geometry::MeshRaycaster raycaster(mesh);
  const CandidateOptions options;
  const aria::Snippet state = WedgedState();
  // The draws of step 2 (the state's next) around one pose of its history.
  CandidateOptions step_options = options;
  step_options.seed = DeriveSeed(options.seed, 2);
  const auto draw_around = [&](const Rigid3d& T_world_rig) {
    return GenerateCandidates(T_world_rig,
                              geometry::kWorldUp,
                              "scene",
                              0,
                              MeshRules(kHuge, raycaster, options),
                              step_options);
  };
  // Around the last pose every draw fails: the path's first sample is the rig, 5 cm from the wall.
  const CandidateSet wedged = draw_around(state.T_world_rig[2]);
  REQUIRE(wedged.kept.empty());
  CHECK(wedged.count(RejectionReason::kTooCloseToMesh) +
            wedged.count(RejectionReason::kPathCollision) ==
        static_cast<int>(wedged.shell.size()));

  // The state's candidates are the same draws around the pose before (1.8 m from the wall).
  const CandidateSet backed_out = GenerateSnippetCandidates(state, raycaster, options);
  const CandidateSet reference = draw_around(state.T_world_rig[1]);
  REQUIRE_FALSE(backed_out.kept.empty());
  CHECK(backed_out.kept == reference.kept);
  CHECK(backed_out.T_world_reference.ToQt() == reference.T_world_reference.ToQt());
  CHECK(RetracedPoses(state, backed_out) == 1);
  CHECK(RetracedPoses(state, wedged) == 0);
  CHECK(RetracedPoses(state,
                      GenerateCandidates(Device(),
                                         geometry::kWorldUp,
                                         "scene",
                                         0,
                                         MeshRules(kHuge, raycaster, options),
                                         options)) == -1);

  // A recorded snippet in the same place keeps its own (empty) shell: labels never back out.
  aria::Snippet recorded = state;
  recorded.episode_step = 0;
  recorded.index = 0;
  const CandidateSet own = GenerateSnippetCandidates(recorded, raycaster, options);
  CHECK(own.kept.empty());
  CHECK(RetracedPoses(recorded, own) == 0);

  // With every pose of the history walled in, the state keeps the last pose's shell and its
  // rejections.
  aria::Snippet walled = state;
  for (Rigid3d& pose : walled.T_world_rig) pose.translation.x() = 0.75;
  walled.T_world_rig[0].translation.y() = 0.5;
  walled.T_world_rig[1].translation.y() = -0.5;
  const CandidateSet none = GenerateSnippetCandidates(walled, raycaster, options);
  CHECK(none.kept.empty());
  CHECK(RetracedPoses(walled, none) == 0);
  CHECK(none.count(RejectionReason::kPathCollision) > 0);
}

TEST_CASE("Candidates: seeding per snippet or one shared shell, deterministic", "[oracle]") {
  const geometry::TriangleMesh mesh = FarAwayTriangle();
  const geometry::MeshRaycaster raycaster(mesh);
  CandidateOptions options;
  const auto local_centres = [&](const CandidateSet& set) {
    std::vector<Vector3d> centres;
    for (const Candidate& c : set.shell)
      centres.push_back(set.T_world_sampling.Inverse() * c.T_world_cam.translation);
    return centres;
  };
  const auto a = local_centres(GenerateCandidates(
      Device(), geometry::kWorldUp, "scene", 0, MeshRules(kHuge, raycaster, options), options));
  const auto a_again = local_centres(GenerateCandidates(
      Device(), geometry::kWorldUp, "scene", 0, MeshRules(kHuge, raycaster, options), options));
  const auto b = local_centres(GenerateCandidates(
      Device(), geometry::kWorldUp, "scene", 1, MeshRules(kHuge, raycaster, options), options));
  CHECK(a == a_again);
  CHECK((a[0] - b[0]).norm() > 1e-6);
  options.seed_mode = SeedMode::kSharedShell;
  const auto shared0 = local_centres(GenerateCandidates(
      Device(), geometry::kWorldUp, "scene", 0, MeshRules(kHuge, raycaster, options), options));
  const auto shared1 = local_centres(GenerateCandidates(
      Device(), geometry::kWorldUp, "other", 7, MeshRules(kHuge, raycaster, options), options));
  for (size_t i = 0; i < shared0.size(); ++i) CHECK((shared0[i] - shared1[i]).norm() < 1e-12);
}

TEST_CASE("CandidateOptions::Check and enum names", "[oracle]") {
  CandidateOptions options;
  std::string error;
  CHECK(options.Check(&error));
  options.max_radius_m = 0.1;
  CHECK_FALSE(options.Check(&error));
  CHECK(error.find("CandidateOptions::max_radius_m = 0.1") != std::string::npos);
  options = CandidateOptions{};
  options.path_samples = 1;
  CHECK_FALSE(options.Check(&error));
  CHECK(ViewDirectionModeFromString("radial_towards") == ViewDirectionMode::kRadialTowards);
  CHECK(SamplingStrategyFromString("forward_powerspherical") ==
        SamplingStrategy::kForwardPowerSpherical);
  CHECK_THROWS_WITH(SeedModeFromString("random"), Catch::Contains("per_snippet, shared_shell"));
}

TEST_CASE("Candidates: forward Power Spherical concentrates around the heading", "[oracle]") {
  const geometry::TriangleMesh mesh = FarAwayTriangle();
  const geometry::MeshRaycaster raycaster(mesh);
  CandidateOptions options;
  options.num_candidates = 1000;
  options.oversample_factor = 1.0;
  auto mean_abs_azimuth = [&](SamplingStrategy strategy) {
    options.sampling = strategy;
    const CandidateSet set = GenerateCandidates(
        Device(), geometry::kWorldUp, "scene", 0, MeshRules(kHuge, raycaster, options), options);
    double sum = 0;
    for (const Candidate& c : set.shell) {
      const Vector3d local = set.T_world_sampling.Inverse() * c.T_world_cam.translation;
      sum += std::abs(std::atan2(local.x(), local.z()));
    }
    return sum / set.shell.size();
  };
  CHECK(mean_abs_azimuth(SamplingStrategy::kForwardPowerSpherical) <
        0.6 * mean_abs_azimuth(SamplingStrategy::kUniformSphere));
}

}  // namespace
}  // namespace nbv::oracle
