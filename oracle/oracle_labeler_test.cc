// SPDX-License-Identifier: Apache-2.0
#include "oracle/oracle_labeler.h"

#include <catch2/catch.hpp>

#include "aria/calibration.h"
#include "aria/scene.h"
#include "geometry/ply_io.h"
#include "oracle/labels_json.h"
#include "tests/support/synthetic_scene.h"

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
