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

}  // namespace
}  // namespace nbv::oracle
