// SPDX-License-Identifier: Apache-2.0
#include "dataset/labeled_sample.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "aria/entities.h"
#include "aria/scene.h"
#include "geometry/ply_io.h"
#include "store/store_reader.h"
#include "store/store_verify.h"
#include "store/store_writer.h"
#include "tests/support/synthetic_scene.h"
#include "tests/support/temp_dir.h"
#include "util/errors.h"

namespace nbv::dataset {
namespace {

TEST_CASE("ReadLabeledSample: a stored sample reads back into the same sample, byte for byte",
          "[dataset]") {
  const aria::AriaScene scene = aria::LoadAriaScene(testing::SmallSyntheticScene());
  const geometry::TriangleMesh mesh = geometry::ReadPly(*scene.mesh_path);
  const oracle::OracleLabeler labeler(mesh, scene.RgbCamera(), oracle::OracleOptions{});
  // With a point filter on, so the scene's filter report travels through the store too.
  aria::SnippetOptions snippet_options;
  snippet_options.filter.max_dist_std = 0.05;
  const aria::Snippetizer snippetizer(scene, snippet_options);
  REQUIRE(snippetizer.point_filter_report().removed_dist_std > 0);
  const std::vector<std::string> blocks = {"vin_features"};
  testing::TempDir dir;
  store::StoreOptions options;
  options.blocks = blocks;
  store::StoreWriter writer(dir.File("store"), options);
  std::vector<store::Sample> written;
  std::vector<oracle::SnippetLabels> labeled;
  for (const int index : {1, 3}) {
    const aria::Snippet snippet = snippetizer.Make(index);
    labeled.push_back(labeler.Label(snippet));
    REQUIRE(labeled.back().valid);
    written.push_back(MakeSample(snippet, labeled.back(), labeler.camera(), blocks));
    REQUIRE(writer.Add(written.back()));
  }
  writer.Finalize();

  const store::StoreReader reader(dir.File("store"));
  CHECK(reader.manifest().at("scene_point_filter").at(scene.scene_id) ==
        aria::PointFilterReportJson(snippetizer.point_filter_report()));
  CHECK(store::VerifyStore(dir.File("store")).empty());
  for (size_t i = 0; i < written.size(); ++i) {
    const store::LoadedSample loaded = reader.Load(written[i].key);
    const LabeledSnippet back = ReadLabeledSample(loaded);
    CHECK(MakeSample(back.snippet, back.labels, back.camera, blocks).members == written[i].members);
    // What MakeSample does not read back is restored too: the whole shell, the uids.
    const oracle::CandidateSet& set = labeled[i].candidate_set;
    REQUIRE(back.labels.candidate_set.shell.size() == set.shell.size());
    for (size_t d = 0; d < set.shell.size(); ++d) {
      CHECK(back.labels.candidate_set.shell[d].rejection == set.shell[d].rejection);
      CHECK(back.labels.candidate_set.shell[d].T_world_cam.ToQt() ==
            set.shell[d].T_world_cam.ToQt());
    }
    CHECK(back.labels.candidate_set.kept == set.kept);
    CHECK(back.snippet.point_uids == snippetizer.Make(written[i].snippet_id).point_uids);
    CHECK(back.snippet.point_filter == snippetizer.point_filter_report());
  }

  store::LoadedSample corrupt = reader.Load(written[0].key);
  const size_t draws = labeled[0].candidate_set.shell.size();
  corrupt.members["shell_rejection.npy"] =
      NpyBytes<uint8_t>({static_cast<int64_t>(draws)}, std::vector<uint8_t>(draws, 9));
  CHECK_THROWS_WITH(ReadLabeledSample(corrupt),
                    Catch::Contains(written[0].key) && Catch::Contains("shell_rejection") &&
                        Catch::Contains("names no reason"));
  corrupt = reader.Load(written[0].key);
  corrupt.members["frames_T_world_rig_qt.npy"] = NpyBytes<double>({1, 7}, std::vector<double>(7));
  CHECK_THROWS_WITH(ReadLabeledSample(corrupt), Catch::Contains("frames_T_world_rig_qt"));
}

TEST_CASE("ReadLabeledSample: entity labels travel in the entities block, byte for byte",
          "[dataset][entities]") {
  const aria::AriaScene scene = aria::LoadAriaScene(testing::SmallSyntheticScene());
  const geometry::TriangleMesh mesh = geometry::ReadPly(*scene.mesh_path);
  oracle::OracleOptions options;
  options.entities.max_per_snippet = 3;
  options.entities.radius_m = 10;
  options.entities.scene_weight = 0.25;
  const oracle::OracleLabeler labeler(
      mesh,
      scene.RgbCamera(),
      options,
      aria::ReadEntities(testing::SmallSyntheticScene(), scene.world_bound_m));
  const aria::Snippetizer snippetizer(scene, aria::SnippetOptions{});
  const aria::Snippet snippet = snippetizer.Make(2);
  const oracle::SnippetLabels labels = labeler.Label(snippet);
  REQUIRE(labels.valid);
  REQUIRE(labels.entities.size() == 3);
  const std::vector<std::string> blocks = {"entities"};
  const store::Sample sample = MakeSample(snippet, labels, labeler.camera(), blocks);
  testing::TempDir dir;
  store::StoreOptions store_options;
  store_options.blocks = blocks;
  store::StoreWriter writer(dir.File("store"), store_options);
  REQUIRE(writer.Add(sample));
  writer.Finalize();
  CHECK(store::VerifyStore(dir.File("store")).empty());
  const store::StoreReader reader(dir.File("store"));
  const store::LoadedSample loaded = reader.Load(sample.key);
  const LabeledSnippet back = ReadLabeledSample(loaded);
  CHECK(MakeSample(back.snippet, back.labels, back.camera, blocks).members == sample.members);
  REQUIRE(back.labels.entities.size() == 3);
  // The matrix holds each candidate's RRI_e, in the labels' entity order.
  const std::vector<double> matrix = loaded.Values<double>("entity_rri");
  const size_t e = labels.entities.size();
  REQUIRE(matrix.size() == labels.candidates.size() * e);
  for (size_t k = 0; k < e; ++k) {
    CHECK(back.labels.entities[k].entity.uid == labels.entities[k].entity.uid);
    CHECK(back.labels.entities[k].entity.T_world_object.ToQt() ==
          labels.entities[k].entity.T_world_object.ToQt());
    if (labels.entities[k].status != oracle::EntityLabelStatus::kOk) continue;
    for (size_t c = 0; c < labels.candidates.size(); ++c)
      CHECK(matrix[c * e + k] == labels.entities[k].candidates[c].rri);
  }

  // Without the block, a sample carries no entity labels at all (meta.json included).
  const store::Sample plain = MakeSample(snippet, labels, labeler.camera(), {});
  const std::string meta = plain.members.at(plain.key + ".meta.json");
  CHECK(meta.find("\"entities\"") == std::string::npos);
  CHECK(meta.find("rri_total") == std::string::npos);
  // The block without entity labels is refused, naming the sample.
  const oracle::OracleLabeler scene_only(mesh, scene.RgbCamera(), oracle::OracleOptions{});
  CHECK_THROWS_WITH(MakeSample(snippet, scene_only.Label(snippet), labeler.camera(), blocks),
                    Catch::Contains("entities") && Catch::Contains(sample.key));
}

}  // namespace
}  // namespace nbv::dataset
