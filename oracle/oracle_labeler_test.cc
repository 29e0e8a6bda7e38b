// SPDX-License-Identifier: Apache-2.0
#include "oracle/oracle_labeler.h"

#include <catch2/catch.hpp>

#include "aria/calibration.h"
#include "aria/scene.h"
#include "geometry/ply_io.h"
#include "oracle/labels_json.h"
#include "oracle/mesh_crop.h"
#include "oracle/mesh_preparation.h"
#include "oracle/rri_scorer.h"
#include "tests/support/synthetic_scene.h"
#include "tests/support/temp_dir.h"

namespace nbv::oracle {
namespace {

TEST_CASE("OracleLabeler: labels a synthetic snippet, identically for 1 and 2 threads",
          "[oracle]") {
  const aria::AriaScene scene = aria::LoadAriaScene(testing::SmallSyntheticScene());
  const aria::Snippetizer snippetizer(scene, aria::SnippetOptions{});
  REQUIRE(snippetizer.num_snippets() >= 3);
  const geometry::TriangleMesh mesh = geometry::ReadPly(*scene.mesh_path);
  const aria::Snippet snippet = snippetizer.Make(2);
  OracleOptions options;
  options.num_threads = 1;
  const OracleLabeler single(mesh, scene.cameras[0], options);
  options.num_threads = 2;
  const OracleLabeler dual(mesh, scene.cameras[0], options);
  const SnippetLabels a = single.Label(snippet);
  const SnippetLabels b = dual.Label(snippet);
  REQUIRE(a.valid);
  CHECK(a.reason == LabelStatus::kOk);
  CHECK(SnippetLabelsJsonLine(a, snippet, single.camera()) ==
        SnippetLabelsJsonLine(b, snippet, dual.camera()));
  CHECK(a.candidate_set.shell.size() == 120);
  CHECK(a.candidates.size() == a.candidate_set.kept.size());
  CHECK(a.candidates.size() <= 60);
  CHECK(a.before.chamfer() > 0);
  CHECK(a.crop_faces > 0);
  int improving = 0;
  for (const CandidateLabel& label : a.candidates) {
    CHECK(std::isfinite(label.rri));
    CHECK(label.rri <= 1.0);
    improving += label.rri > 0 ? 1 : 0;
    CHECK(label.hit_ratio >= 0.0);
  }
  CHECK(improving > 0);
}

// End to end against brute force: the labeler's Chamfer terms before, and after each of a few
// candidates' rendered points, equal BruteForceChamfer (every point against every face of the same
// crop), and its RRI is (CD_before - CD_after) / CD_before of those numbers.
TEST_CASE("OracleLabeler: CD terms and RRI equal brute force on a small scene", "[oracle]") {
  const aria::AriaScene scene = aria::LoadAriaScene(testing::SmallSyntheticScene());
  const aria::Snippetizer snippetizer(scene, aria::SnippetOptions{});
  // The mesh nbv_label labels on (decimated), and every 16th point of P_t, so that brute force
  // (O(|P| |F|)) takes seconds, not minutes.
  const testing::TempDir cache;
  MeshOptions mesh_options;
  mesh_options.cache_dir = cache.path();
  const geometry::TriangleMesh mesh = PrepareMesh(*scene.mesh_path, mesh_options).mesh;
  const aria::Snippet full = snippetizer.Make(1);
  aria::Snippet snippet = full;
  snippet.point_uids.clear();
  snippet.points_world.clear();
  snippet.inv_dist_std.clear();
  snippet.dist_std.clear();
  snippet.num_observations.clear();
  snippet.occupancy_bounds.setEmpty();
  for (size_t i = 0; i < full.num_points(); i += 16) {
    snippet.point_uids.push_back(full.point_uids[i]);
    snippet.points_world.push_back(full.points_world[i]);
    snippet.inv_dist_std.push_back(full.inv_dist_std[i]);
    snippet.dist_std.push_back(full.dist_std[i]);
    snippet.num_observations.push_back(full.num_observations[i]);
    snippet.occupancy_bounds.extend(full.points_world[i].cast<double>());
  }
  const OracleLabeler labeler(mesh, scene.cameras[0], OracleOptions{});
  const SnippetLabels labels = labeler.Label(snippet);
  REQUIRE(labels.valid);
  const CroppedMesh crop = CropMesh(mesh, labels.scoring_box);
  const ChamferTerms before = BruteForceChamfer(snippet.points_world, crop.mesh);
  CHECK(labels.before.accuracy == Approx(before.accuracy).epsilon(1e-9));
  CHECK(labels.before.completeness == Approx(before.completeness).epsilon(1e-9));
  int checked = 0;
  for (size_t c = 0; c < labels.candidates.size() && checked < 2; c += 7) {
    const CandidateLabel& label = labels.candidates[c];
    if (!label.valid) continue;
    INFO("kept candidate " << c);
    std::vector<Eigen::Vector3f> fused = snippet.points_world;
    fused.insert(
        fused.end(), labels.renders[c].points_world.begin(), labels.renders[c].points_world.end());
    const ChamferTerms after = BruteForceChamfer(fused, crop.mesh);
    CHECK(label.after.accuracy == Approx(after.accuracy).epsilon(1e-9));
    CHECK(label.after.completeness == Approx(after.completeness).epsilon(1e-9));
    CHECK(label.rri ==
          Approx((before.chamfer() - after.chamfer()) / before.chamfer()).epsilon(1e-9));
    ++checked;
  }
  CHECK(checked >= 2);
}

TEST_CASE("OracleLabeler: bad snippets are reported, not thrown", "[oracle]") {
  const aria::AriaScene scene = aria::LoadAriaScene(testing::SmallSyntheticScene());
  const geometry::TriangleMesh mesh = geometry::ReadPly(*scene.mesh_path);
  const OracleLabeler labeler(mesh, scene.cameras[0], OracleOptions{});
  aria::Snippet snippet = aria::Snippetizer(scene, aria::SnippetOptions{}).Make(0);
  aria::Snippet empty = snippet;
  empty.points_world.clear();
  CHECK(labeler.Label(empty).reason == LabelStatus::kNoSemidensePoints);
  aria::Snippet broken = snippet;
  broken.points_world[0].x() = NAN;
  CHECK(labeler.Label(broken).reason == LabelStatus::kNonFiniteInput);
  aria::Snippet outside = snippet;
  outside.occupancy_bounds =
      Eigen::AlignedBox3d(Eigen::Vector3d::Constant(500), Eigen::Vector3d::Constant(501));
  CHECK(labeler.Label(outside).reason == LabelStatus::kNoValidCandidates);
  CHECK_FALSE(labeler.Label(outside).valid);
}

TEST_CASE("OracleLabeler: a Y-up world labels as the same world Z-up", "[oracle]") {
  // The scene turned so that its up is +Y (z -> y, y -> -z: exact in floating point), gravity
  // included. Candidates are levelled against the snippet's gravity, so they turn with the world
  // and every label stays the same.
  Eigen::Matrix3d z_to_y;
  z_to_y << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  const aria::AriaScene scene = aria::LoadAriaScene(testing::SmallSyntheticScene());
  const geometry::TriangleMesh mesh = geometry::ReadPly(*scene.mesh_path);
  aria::AriaScene turned = scene;
  for (aria::TrajectoryPose& pose : turned.trajectory.poses) {
    pose.T_world_device = geometry::Rigid3d(z_to_y * pose.T_world_device.RotationMatrix(),
                                            z_to_y * pose.T_world_device.translation);
    pose.gravity_world = z_to_y * pose.gravity_world.value_or(Eigen::Vector3d(0, 0, -9.81));
  }
  for (aria::SemidensePoint& point : turned.points) point.p_world = z_to_y * point.p_world;
  geometry::TriangleMesh turned_mesh = mesh;
  for (Eigen::Vector3f& v : turned_mesh.vertices) v = z_to_y.cast<float>() * v;

  const OracleLabeler labeler(mesh, scene.cameras[0], OracleOptions{});
  const OracleLabeler turned_labeler(turned_mesh, scene.cameras[0], OracleOptions{});
  const aria::Snippet snippet = aria::Snippetizer(scene, aria::SnippetOptions{}).Make(1);
  const aria::Snippet turned_snippet = aria::Snippetizer(turned, aria::SnippetOptions{}).Make(1);
  REQUIRE((turned_snippet.gravity_world - Eigen::Vector3d(0, -9.81, 0)).norm() < 1e-12);
  const SnippetLabels a = labeler.Label(snippet);
  const SnippetLabels b = turned_labeler.Label(turned_snippet);
  REQUIRE(a.valid);
  REQUIRE(b.valid);
  CHECK(a.candidate_set.kept == b.candidate_set.kept);
  REQUIRE(a.candidates.size() == b.candidates.size());
  for (size_t i = 0; i < a.candidate_set.shell.size(); ++i) {
    const geometry::Rigid3d& pose = a.candidate_set.shell[i].T_world_cam;
    const geometry::Rigid3d& turned_pose = b.candidate_set.shell[i].T_world_cam;
    CHECK((z_to_y * pose.RotationMatrix() - turned_pose.RotationMatrix()).norm() < 1e-9);
    CHECK((z_to_y * pose.translation - turned_pose.translation).norm() < 1e-9);
    CHECK(a.candidate_set.shell[i].rejection == b.candidate_set.shell[i].rejection);
  }
  CHECK(b.before.chamfer() == Approx(a.before.chamfer()).epsilon(1e-6));
  for (size_t i = 0; i < a.candidates.size(); ++i) {
    CHECK(b.candidates[i].rri == Approx(a.candidates[i].rri).epsilon(1e-5).margin(1e-7));
  }
}

}  // namespace
}  // namespace nbv::oracle
