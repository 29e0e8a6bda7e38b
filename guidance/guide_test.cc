// SPDX-License-Identifier: Apache-2.0
#include "guidance/guide.h"

#include <catch2/catch.hpp>
#include <filesystem>

#include "geometry/ply_io.h"
#include "oracle/oracle_labeler.h"
#include "tests/support/synthetic_scene.h"
#include "tests/support/temp_dir.h"

namespace nbv::guidance {
namespace {

TEST_CASE("Guide: mesh-free, a recommendation per snippet whose shell index names nbv_label's pose",
          "[guidance]") {
  const std::string scene_dir = testing::SmallSyntheticScene();
  Guide guide(scene_dir, "", GuideOptions{});
  REQUIRE(guide.pruning() == oracle::CandidatePruning::kPoints);
  Guide again(scene_dir, "", GuideOptions{});
  // The mesh labeler of the same scene and candidate options draws the same shells.
  const aria::AriaScene& scene = guide.scene();
  const geometry::TriangleMesh mesh = geometry::ReadPly(*scene.mesh_path);
  const oracle::OracleLabeler labeler(mesh, scene.RgbCamera(), oracle::OracleOptions{});
  int valid = 0;
  for (int i = 0; i < guide.num_snippets(); ++i) {
    const aria::Snippet snippet = guide.MakeSnippet(i);
    const Recommendation r = guide.Update(snippet);
    CHECK(RecommendationJson(r, false) == RecommendationJson(again.Update(snippet), false));
    CHECK(r.snippet_id == i);
    if (!r.valid) {
      CHECK_FALSE(r.reason.empty());
      continue;
    }
    ++valid;
    const oracle::SnippetLabels labels = labeler.Label(snippet);
    const geometry::Rigid3d& labeled =
        labels.candidate_set.shell.at(r.best.shell_index).T_world_cam;
    CHECK(labeled.translation == r.best.T_world_cam.translation);
    CHECK(labeled.rotation.coeffs() == r.best.T_world_cam.rotation.coeffs());
  }
  CHECK(valid == guide.num_snippets());
  CHECK(guide.map().num_leaves() > 0);
}

TEST_CASE("Guide: unusable recordings are refused naming the file; nbv_guide exits 1 with it",
          "[guidance]") {
  testing::TempDir dir;
  std::string output;
  REQUIRE(testing::RunCommand(testing::BinDir() + "/nbv_scene export-mps " +
                                  testing::SmallSyntheticScene() + " --out " + dir.File("rec"),
                              &output) == 0);
  std::filesystem::remove(dir.File("rec/slam/online_calibration.jsonl"));
  CHECK_THROWS_WITH(Guide(dir.File("rec"), "", GuideOptions{}),
                    Catch::Contains("no online_calibration.jsonl"));
  CHECK(testing::RunCommand(testing::BinDir() + "/nbv_guide --scene " + dir.File("rec"), &output) ==
        1);
  CHECK_THAT(output, Catch::Contains("nbv_guide: error:") && Catch::Contains("rec"));
  CHECK(testing::RunCommand(testing::BinDir() + "/nbv_guide --scene " + dir.File("none"),
                            &output) == 1);
  CHECK_THAT(output, Catch::Contains("not a directory"));
  GuideOptions mesh_pruned;
  mesh_pruned.labeler.oracle.candidates.pruning = oracle::CandidatePruning::kMesh;
  CHECK_THROWS_WITH(Guide(testing::SmallSyntheticScene(), "", mesh_pruned),
                    Catch::Contains("has no GT mesh"));
}

}  // namespace
}  // namespace nbv::guidance
