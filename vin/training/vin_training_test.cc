// SPDX-License-Identifier: Apache-2.0
#include "vin/training/vin_training.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <set>

#include "aria/entities.h"
#include "aria/scene.h"
#include "aria/snippetizer.h"
#include "dataset/labeled_sample.h"
#include "dataset/train_bins.h"
#include "geometry/ply_io.h"
#include "oracle/oracle_labeler.h"
#include "store/store_writer.h"
#include "tests/support/fake_sample.h"
#include "tests/support/figure_check.h"
#include "tests/support/synthetic_scene.h"
#include "tests/support/temp_dir.h"
#include "util/atomic_file.h"
#include "util/sha256.h"
#include "vin/features/view_heuristics.h"
#include "vin/net/vin_run.h"
#include "vin/net/vin_scorer.h"
#include "vin/training/vin_evaluation.h"

namespace nbv::vin {
namespace {

// `scorer` on the fake snippet's kept candidates (at least one).
struct FakeSnippetScores {
  size_t candidates = 0;
  CandidateScores scores;
};
FakeSnippetScores ScoreFakeSnippet(VinScorer* scorer) {
  const testing::FakeLabeledSnippet fake = testing::MakeFakeLabeledSnippet("scene0", 0);
  const std::vector<geometry::Rigid3d> poses = fake.labels.candidate_set.KeptPoses();
  REQUIRE_FALSE(poses.empty());
  return {
      poses.size(),
      scorer->Score(fake.snippet, fake.labels.candidate_set.T_world_reference, poses, fake.camera)};
}

TEST_CASE("VIN training: a short run on a tiny store lowers the loss and writes the run", "[vin]") {
  testing::TempDir dir;
  store::StoreOptions store_options;
  store_options.blocks = {"depths", "vin_features"};
  store_options.train_fraction = 1.0;
  store_options.val_fraction = 0.0;
  {
    store::StoreWriter writer(dir.File("store"), store_options);
    for (int i = 0; i < 6; ++i)
      writer.Add(testing::FakeSample("scene" + std::to_string(i % 2), i, true));
    writer.Finalize();
  }
  const store::StoreReader reader(dir.File("store"));
  TrainOptions options;
  options.epochs = 12;
  options.learning_rate = 5e-3;
  options.snippets_per_step = 2;
  options.num_classes = 5;
  options.model.head_dropout = 0.0;
  const std::vector<EpochMetrics> history = Train(reader, options, dir.File("run"));
  REQUIRE(history.size() == 12);
  CHECK(history.back().train_loss < 0.8 * history.front().train_loss);
  for (const char* name :
       {"model.pt", "bin_values.pt", "bins.json", "metrics.jsonl", "config.json"}) {
    CHECK(std::filesystem::exists(dir.File(std::string("run/") + name)));
  }
  for (const char* name : {"learning_curves.png",
                           "confusion_matrix.png",
                           "label_histogram.png",
                           "rri_distribution.png"})
    testing::CheckFigure(dir.File(std::string("run/figures/") + name));
  // The coverage curriculum anneals to 0 over its epochs; the plateau schedule only ever lowers the
  // rate.
  CHECK(history[0].coverage_strength == Approx(0.6));
  CHECK(history[6].coverage_strength == 0.0);
  for (size_t e = 1; e < history.size(); ++e)
    CHECK(history[e].learning_rate <= history[e - 1].learning_rate);
  CHECK(history.back().val_candidate_valid_fraction > 0.0);
  // The evaluation table compares the saved model with the baselines and the oracle.
  const std::vector<MethodResult> results = Evaluate(reader, "train", dir.File("run"));
  REQUIRE(results.size() == 5);
  CHECK(results[0].method == "model");
  CHECK(results[0].top3.has_value());
  CHECK(results.back().method == "oracle");
  CHECK(results.back().spearman == Approx(1.0));
  CHECK(results.back().best_pick_fraction == Approx(1.0));
  CHECK(EvaluationJson(results, "train").find("\"semidense_emptiness\"") != std::string::npos);
  // By stage: scene0 holds snippets 0, 2, 4 of a walk of 5, scene1 1, 3, 5 of 6, so each third
  // of the walks holds two snippets (index * 3 / length: 0 1 2 and 0 1 2), all their candidates.
  for (const MethodResult& r : results) {
    REQUIRE(r.by_stage.size() == 3);
    size_t in_stages = 0;
    for (const StageResult& stage : r.by_stage) in_stages += stage.candidates;
    CHECK(in_stages == r.candidates);
  }
  for (const StageResult& stage : results.back().by_stage) {
    CHECK(stage.candidates > 0);
    CHECK(stage.spearman == Approx(1.0));
  }
  CHECK(EvaluationJson(results, "train").find("\"middle third\"") != std::string::npos);

  // The online scorer loads the same run and scores a snippet's kept candidates.
  VinScorer scorer(dir.File("run"));
  const auto [candidates, scores] = ScoreFakeSnippet(&scorer);
  REQUIRE(scores.expected_score.size() == candidates);
  REQUIRE(scores.probabilities.size() == candidates * 5);
  for (size_t c = 0; c < candidates; ++c) {
    CHECK(scores.expected_score[c] >= 0.0f);
    CHECK(scores.expected_score[c] <= 1.0f);
    const auto first = scores.probabilities.begin() + static_cast<long>(c * 5);
    CHECK(std::accumulate(first, first + 5, 0.0) == Approx(1.0).margin(1e-4));
  }
  CHECK(scores.best_index < static_cast<int>(candidates));
  CHECK(scorer.model_id().rfind("run@", 0) == 0);

  // Focal loss with the auxiliary Huber term trains too and learns the bin values.
  TrainOptions focal = options;
  focal.epochs = 3;
  focal.loss = ThresholdLoss::kFocal;
  focal.aux_weight = 10;
  const std::vector<EpochMetrics> focal_history = Train(reader, focal, dir.File("focal_run"));
  REQUIRE(focal_history.size() == 3);
  CHECK(focal_history[1].aux_weight == Approx(9.0));
  CHECK(focal_history[0].val_aux_huber > 0.0);
  CHECK(std::isfinite(focal_history.back().val_loss));
  TrainOptions bad = options;
  bad.epochs = 0;
  CHECK_THROWS_WITH(Train(reader, bad, dir.File("bad_run")), Catch::Contains("epochs"));
  ParameterSet parameters;  // a loss name outside the one table is refused by the loader
  RegisterTrainOptions(&bad, &parameters);
  CHECK_THROWS_WITH(parameters.Set("loss=hinge"), Catch::Contains("coral, balanced_bce, focal"));

  // A run whose config disagrees with its bins is refused with the file and field named: the
  // run's own config with only the shape's class count changed.
  nlohmann::json config = nlohmann::json::parse(ReadFile(dir.File("run/config.json")));
  REQUIRE(config.at("shape").at("num_classes") == options.num_classes);
  config["shape"]["num_classes"] = options.num_classes + 2;
  std::ofstream(dir.File("run/config.json")) << config.dump();
  CHECK_THROWS_WITH(VinScorer(dir.File("run")),
                    Catch::Contains("config.json") && Catch::Contains("shape.num_classes") &&
                        Catch::Contains("does not match the " +
                                        std::to_string(options.num_classes) + " classes of"));
  // And without a shape, as a run of an older version: refused for that.
  std::ofstream(dir.File("run/config.json")) << R"({"num_classes": 7})";
  CHECK_THROWS_WITH(VinScorer(dir.File("run")),
                    Catch::Contains("config.json") && Catch::Contains("shape"));
}

TEST_CASE("TrainOptions::Check names each field it refuses", "[vin]") {
  std::string error;
  CHECK(TrainOptions{}.Check(&error));
  const std::vector<std::pair<std::function<void(TrainOptions*)>, std::string>> cases = {
      {[](TrainOptions* o) { o->grad_clip = 0; }, "grad_clip"},
      {[](TrainOptions* o) { o->grad_clip = std::nan(""); }, "grad_clip"},
      {[](TrainOptions* o) { o->weight_decay = -0.1; }, "weight_decay"},
      {[](TrainOptions* o) { o->focal_gamma = -1; }, "focal_gamma"},
      {[](TrainOptions* o) { o->min_lr = 1.0; }, "min_lr, learning_rate"},
      {[](TrainOptions* o) { o->lr_threshold = std::nan(""); }, "lr_threshold"},
      {[](TrainOptions* o) { o->coverage_power = 0; }, "coverage_power"},
      {[](TrainOptions* o) { o->early_stopping_patience = 0; }, "early_stopping_patience"}};
  for (const auto& [change, field] : cases) {
    INFO(field);
    TrainOptions options;
    change(&options);
    CHECK_FALSE(options.Check(&error));
    CHECK(error.find("TrainOptions::" + field + " = ") == 0);
  }
}

TEST_CASE("PerturbedPoints drops and moves points by seed, keeping at least one", "[vin]") {
  aria::Snippet snippet;
  for (int i = 0; i < 4000; ++i) {
    snippet.point_uids.push_back(static_cast<uint64_t>(i + 1));
    snippet.points_world.push_back(Eigen::Vector3f(0.001f * i, 1.0f, 2.0f));
    snippet.inv_dist_std.push_back(0.001f * (i % 7));
    snippet.dist_std.push_back(0.01f);
    snippet.num_observations.push_back(3 + i % 5);
  }
  const aria::Snippet dropped = PerturbedPoints(snippet, 0.25, 0.0, 7);
  CHECK(dropped.num_points() == Approx(3000).margin(150));
  // Kept points keep their attributes and positions; uids stay ordered.
  for (size_t i = 0; i < dropped.num_points(); ++i) {
    const size_t source = dropped.point_uids[i] - 1;
    CHECK(dropped.points_world[i] == snippet.points_world[source]);
    CHECK(dropped.num_observations[i] == snippet.num_observations[source]);
    CHECK(dropped.inv_dist_std[i] == snippet.inv_dist_std[source]);
    if (i > 0) CHECK(dropped.point_uids[i] > dropped.point_uids[i - 1]);
  }
  CHECK(PerturbedPoints(snippet, 0.25, 0.0, 7).point_uids == dropped.point_uids);
  CHECK(PerturbedPoints(snippet, 0.25, 0.0, 8).point_uids != dropped.point_uids);
  // Noise of 2 cm: every point moves, with that standard deviation per axis.
  const aria::Snippet moved = PerturbedPoints(snippet, 0.0, 0.02, 7);
  REQUIRE(moved.num_points() == snippet.num_points());
  double sum2 = 0;
  for (size_t i = 0; i < moved.num_points(); ++i)
    sum2 += (moved.points_world[i] - snippet.points_world[i]).squaredNorm();
  CHECK(std::sqrt(sum2 / (3.0 * moved.num_points())) == Approx(0.02).epsilon(0.05));
  aria::Snippet one = snippet;
  one.point_uids.resize(1);
  one.points_world.resize(1);
  one.inv_dist_std.resize(1);
  one.dist_std.resize(1);
  one.num_observations.resize(1);
  CHECK(PerturbedPoints(one, 0.99, 0.0, 3).num_points() == 1);
}

TEST_CASE("TrainPositions: the first N train scenes by their subset hash, nested, all for 0",
          "[vin]") {
  testing::TempDir dir;
  store::StoreOptions store_options;
  store_options.train_fraction = 1.0;
  store_options.val_fraction = 0.0;
  {
    store::StoreWriter writer(dir.File("store"), store_options);
    for (int i = 0; i < 10; ++i) writer.Add(testing::FakeSample("s" + std::to_string(i % 5), i));
    writer.Finalize();
  }
  const store::StoreReader reader(dir.File("store"));
  CHECK(TrainPositions(reader, 0) == reader.Split("train"));
  // By hand: the scenes ranked by sha256("subset|" + id).
  std::vector<std::pair<std::string, std::string>> ranked;
  for (int s = 0; s < 5; ++s) {
    const std::string id = "s" + std::to_string(s);
    ranked.emplace_back(Sha256Hex("subset|" + id), id);
  }
  std::sort(ranked.begin(), ranked.end());
  std::set<std::string> previous;
  for (int n = 1; n <= 5; ++n) {
    std::set<std::string> scenes;
    for (const size_t p : TrainPositions(reader, n)) scenes.insert(reader.records()[p].scene_id);
    std::set<std::string> expected;
    for (int i = 0; i < n; ++i) expected.insert(ranked[static_cast<size_t>(i)].second);
    CHECK(scenes == expected);
    CHECK(std::includes(scenes.begin(), scenes.end(), previous.begin(), previous.end()));
    CHECK(TrainPositions(reader, n).size() == 2u * n);  // both snippets of each scene
    previous = scenes;
  }
  CHECK_THROWS_WITH(TrainPositions(reader, 6),
                    Catch::Contains("train_scenes = 6") && Catch::Contains("has 5 scenes"));
}

TEST_CASE("VIN view-ray branch: an option of the run's shape, trained and scored like v3",
          "[vin]") {
  TrainOptions plain;
  TrainOptions with_rays = plain;
  with_rays.view_rays = true;
  const VinModelOptions model = TrainedModelOptions(with_rays);
  CHECK(model.view_ray_features == ViewRayFeatures::kCount);
  // The head's first layer takes the 8 features more: 8 x head_hidden weights.
  CHECK(VinModel(model)->NumParameters() - VinModel(TrainedModelOptions(plain))->NumParameters() ==
        ViewRayFeatures::kCount * model.head_hidden);

  testing::TempDir dir;
  testing::WriteFakeTrainStore(dir.File("store"), 3, 1);
  const store::StoreReader reader(dir.File("store"));
  with_rays.epochs = 2;
  with_rays.num_classes = 5;
  with_rays.model.view_ray_grid = 6;
  REQUIRE(Train(reader, with_rays, dir.File("run")).size() == 2);
  const RunShape shape = LoadTrainedRun(dir.File("run")).shape;
  CHECK(shape.view_ray_features == ViewRayFeatures::kCount);
  CHECK(shape.view_ray_grid == 6);
  CHECK(LoadTrainedRun(DefaultModelDir()).shape.view_ray_features == 0);  // v3 stays v3
  VinScorer scorer(dir.File("run"));
  const auto [candidates, scores] = ScoreFakeSnippet(&scorer);
  CHECK(scores.expected_score.size() == candidates);
  const std::vector<MethodResult> results = Evaluate(reader, "train", dir.File("run"));
  CHECK(results.front().method == "model");
  CHECK(std::isfinite(results.front().spearman));
}

TEST_CASE("VIN view-ray map: a CNN over the rays' image, recorded in the run's shape", "[vin]") {
  TrainOptions plain;
  TrainOptions with_map = plain;
  with_map.view_ray_map = true;
  const VinModelOptions model = TrainedModelOptions(with_map);
  CHECK(model.view_ray_map_channels == ViewRayMap::kCount);
  // By hand: conv 5 -> 8 (3 x 3, 368), conv 8 -> 8 (3 x 3, 584), linear 4 * 8 -> 16 (528), and
  // the head's first layer takes 16 inputs more (16 x 192).
  CHECK(VinModel(model)->NumParameters() - VinModel(TrainedModelOptions(plain))->NumParameters() ==
        368 + 584 + 528 + 16 * 192);

  testing::TempDir dir;
  testing::WriteFakeTrainStore(dir.File("store"), 3, 1);
  const store::StoreReader reader(dir.File("store"));
  with_map.epochs = 2;
  with_map.num_classes = 5;
  with_map.model.view_ray_grid = 6;
  REQUIRE(Train(reader, with_map, dir.File("run")).size() == 2);
  const TrainedRun run = LoadTrainedRun(dir.File("run"));
  CHECK(run.shape.view_ray_map_channels == ViewRayMap::kCount);
  CHECK(run.shape.view_ray_features == 0);
  CHECK(run.shape.view_ray_grid == 6);
  CHECK(LoadTrainedRun(DefaultModelDir()).shape.view_ray_map_channels == 0);  // v3 stays v3
  VinScorer scorer(dir.File("run"));
  const auto [candidates, scores] = ScoreFakeSnippet(&scorer);
  REQUIRE(scores.expected_score.size() == candidates);
  for (const double score : scores.expected_score) CHECK(std::isfinite(score));
}

TEST_CASE("VIN width x2: the widths recorded in the run's shape rebuild the same network",
          "[vin]") {
  TrainOptions wide;
  wide.model_width = 2;
  const VinModelOptions model = TrainedModelOptions(wide);
  CHECK(model.field_dim == 48);
  CHECK(model.head_hidden == 384);
  // The head's second layer alone is 384 x 384 + 384 weights: more than 2x the paper's 74,104.
  CHECK(VinModel(model)->NumParameters() > 2 * 74104);

  testing::TempDir dir;
  testing::WriteFakeTrainStore(dir.File("store"), 3, 1);
  const store::StoreReader reader(dir.File("store"));
  wide.epochs = 1;
  wide.num_classes = 5;
  REQUIRE(Train(reader, wide, dir.File("run")).size() == 1);
  const TrainedRun run = LoadTrainedRun(dir.File("run"));
  CHECK(run.shape.field_dim == 48);
  CHECK(run.shape.pose_dim == 64);
  CHECK(run.model->NumParameters() == VinModel(TrainedModelOptions(wide))->NumParameters());
  // The committed v3 model's config.json records no widths: the paper's.
  CHECK(LoadTrainedRun(DefaultModelDir()).model->NumParameters() == 74104);

  // A recorded width the network cannot take (GroupNorm(6) of 25 channels) names the field.
  nlohmann::json config = nlohmann::json::parse(ReadFile(dir.File("run/config.json")));
  config["shape"]["field_dim"] = 25;
  CHECK_THROWS_WITH(RunShape::FromConfig(config.dump(), "config.json"),
                    Catch::Contains("config.json") && Catch::Contains("field_dim"));
}

TEST_CASE("Point augmentation recomputes the stored features from the points and perturbs them",
          "[vin]") {
  testing::TempDir dir;
  testing::WriteFakeTrainStore(dir.File("store"), 4, 1);
  const store::StoreReader reader(dir.File("store"));
  const oracle::RriBinner binner = dataset::FitBinsOnTrain(reader, 5);
  RunShape shape;
  shape.grid_size = static_cast<int>(reader.Load(0).Array("vin_scene_field").shape.at(1));
  const store::LoadedSample sample = reader.Load(1);
  const VinExample stored = LoadExample(reader, sample, binner, shape);
  // Nothing perturbed: the features the store holds, recomputed from its points and poses.
  const PointAugmentation none{0.0, 0.0, 5};
  const VinExample recomputed = LoadExample(reader, sample, binner, shape, &none);
  CHECK(torch::equal(recomputed.inputs.scene_field, stored.inputs.scene_field));
  CHECK(torch::equal(recomputed.inputs.semidense_stats, stored.inputs.semidense_stats));
  CHECK(torch::equal(recomputed.inputs.semidense_grid, stored.inputs.semidense_grid));
  // Half the points dropped: other features, the same labels; the same seed, the same features.
  const PointAugmentation half{0.5, 0.01, 5};
  const VinExample augmented = LoadExample(reader, sample, binner, shape, &half);
  CHECK_FALSE(torch::equal(augmented.inputs.scene_field, stored.inputs.scene_field));
  const auto occupied = [](const VinExample& e) {
    return e.inputs.scene_field.select(1, kOccupiedByPoints).sum().item<double>();
  };
  CHECK(occupied(augmented) < occupied(stored));
  CHECK(torch::equal(augmented.labels, stored.labels));
  CHECK(torch::equal(augmented.rri, stored.rri));
  CHECK(torch::equal(LoadExample(reader, sample, binner, shape, &half).inputs.scene_field,
                     augmented.inputs.scene_field));

  // Training with it runs, records it, and is refused out of range.
  TrainOptions options;
  options.epochs = 2;
  options.num_classes = 5;
  options.point_dropout = 0.3;
  options.point_noise_m = 0.005;
  const std::vector<EpochMetrics> history = Train(reader, options, dir.File("run"));
  REQUIRE(history.size() == 2);
  CHECK(std::isfinite(history.back().train_loss));
  const nlohmann::json config = nlohmann::json::parse(ReadFile(dir.File("run/config.json")));
  CHECK(config["train"]["point_dropout"] == "0.3");
  options.point_dropout = 1.0;
  CHECK_THROWS_WITH(Train(reader, options, dir.File("bad")), Catch::Contains("point_dropout"));
}

// The first `count` scene ids "<prefix><n>" that `options` puts into `split`.
std::vector<std::string> ScenesOfSplit(const store::StoreOptions& options,
                                       const std::string& prefix,
                                       const std::string& split,
                                       int count) {
  std::vector<std::string> scenes;
  for (int n = 0; static_cast<int>(scenes.size()) < count; ++n) {
    REQUIRE(n < 1000);
    const std::string scene = prefix + std::to_string(n);
    if (store::SplitOf(options, scene, store::SampleKey(scene, 0)) == split)
      scenes.push_back(scene);
  }
  return scenes;
}

TEST_CASE("Extra training stores train as if their samples were in the main store's train split",
          "[vin]") {
  testing::TempDir dir;
  store::StoreOptions options;
  options.blocks = {"vin_features"};
  options.train_fraction = 0.5;
  options.val_fraction = 0.5;
  // Main: two train and two val scenes ("a..."); extra: two scenes ("b...", after "a..." in key
  // order) that the main store's policy would put into train; together: one store of all six.
  const std::vector<std::string> train_scenes = ScenesOfSplit(options, "a", "train", 2);
  const std::vector<std::string> val_scenes = ScenesOfSplit(options, "a", "val", 2);
  const std::vector<std::string> extra_scenes = ScenesOfSplit(options, "b", "train", 2);
  const auto write = [&](const std::string& path, const std::vector<std::string>& scenes) {
    store::StoreWriter writer(path, options);
    for (const std::string& scene : scenes) {
      for (int snippet = 0; snippet < 2; ++snippet)
        writer.Add(testing::FakeSample(scene, snippet, true));
    }
    writer.Finalize();
  };
  std::vector<std::string> main_scenes = train_scenes;
  main_scenes.insert(main_scenes.end(), val_scenes.begin(), val_scenes.end());
  std::vector<std::string> all_scenes = main_scenes;
  all_scenes.insert(all_scenes.end(), extra_scenes.begin(), extra_scenes.end());
  write(dir.File("main"), main_scenes);
  write(dir.File("extra"), extra_scenes);
  write(dir.File("together"), all_scenes);
  const store::StoreReader main(dir.File("main")), extra(dir.File("extra")),
      together(dir.File("together"));
  REQUIRE(main.Split("train").size() == 4);
  REQUIRE(together.Split("train").size() == 8);
  // The examples' order of both runs: the main store's train samples, then the extra store's.
  std::vector<std::string> keys, together_keys;
  for (const size_t p : main.Split("train")) keys.push_back(main.records()[p].key);
  for (const store::IndexRecord& record : extra.records()) keys.push_back(record.key);
  for (const size_t p : together.Split("train")) together_keys.push_back(together.records()[p].key);
  REQUIRE(keys == together_keys);

  TrainOptions train;
  train.epochs = 3;
  train.num_classes = 5;
  train.snippets_per_step = 2;
  train.model.head_dropout = 0.0;
  const std::vector<EpochMetrics> with_extra =
      Train(main, train, dir.File("run_extra"), {}, {&extra});
  const std::vector<EpochMetrics> reference = Train(together, train, dir.File("run_together"));
  REQUIRE(with_extra.size() == reference.size());
  for (size_t e = 0; e < reference.size(); ++e) {
    CHECK(with_extra[e].train_loss == reference[e].train_loss);
    CHECK(with_extra[e].val_loss == reference[e].val_loss);
    CHECK(with_extra[e].val_spearman == reference[e].val_spearman);
  }
  const auto json = [&](const std::string& file) {
    return nlohmann::json::parse(ReadFile(dir.File(file)));
  };
  CHECK(json("run_extra/bins.json")["edges"] == json("run_together/bins.json")["edges"]);
  CHECK(json("run_extra/bins.json")["bin_means"] == json("run_together/bins.json")["bin_means"]);
  CHECK(json("run_extra/bins.json")["fitted_on"]["extra_store_manifest_sha256s"].size() == 1);
  CHECK(json("run_extra/config.json")["train_snippets"] == 8);
  CHECK(json("run_extra/config.json")["extra_train_stores"][0] == dir.File("extra"));
  CHECK(json("run_together/config.json").count("extra_train_stores") == 0);
  // Without the extra store the run learns from half the samples: other losses.
  CHECK(Train(main, train, dir.File("run_main"))[0].train_loss != with_extra[0].train_loss);

  // Refused: the main store again, one extra store twice, and an extra store holding a scene the
  // main store validates on.
  CHECK_THROWS_WITH(Train(main, train, dir.File("bad"), {}, {&main}),
                    Catch::Contains("given twice"));
  CHECK_THROWS_WITH(Train(main, train, dir.File("bad"), {}, {&extra, &extra}),
                    Catch::Contains("given twice"));
  CHECK_THROWS_WITH(
      Train(main, train, dir.File("bad"), {}, {&together}),
      Catch::Contains(dir.File("together")) && Catch::Contains("holds out for validation or test"));
  CHECK_FALSE(std::filesystem::exists(dir.File("bad")));
}

TEST_CASE("The committed default model loads with its parameter count and monotone bin values",
          "[vin]") {
  const TrainedRun run = LoadTrainedRun(DefaultModelDir());
  CHECK(run.model->NumParameters() == 74104);
  CHECK(run.bins.num_classes == 15);
  const torch::Tensor u = run.bin_values->values();
  CHECK((u.slice(0, 1) >= u.slice(0, 0, 14)).all().item<bool>());
}

// Every valid snippet of `scene` labeled into a store at `path`, all in the test split.
void WriteTestStore(const aria::AriaScene& scene,
                    const oracle::OracleLabeler& labeler,
                    const std::vector<std::string>& blocks,
                    const std::string& path,
                    double train_fraction = 0.0) {  // 0: every sample in the test split
  const aria::Snippetizer snippetizer(scene, aria::SnippetOptions{});
  store::StoreOptions options;
  options.blocks = blocks;
  options.train_fraction = train_fraction;
  options.val_fraction = 0.0;
  store::StoreWriter writer(path, options);
  for (int i = 0; i < snippetizer.num_snippets(); ++i) {
    const aria::Snippet snippet = snippetizer.Make(i);
    const oracle::SnippetLabels labels = labeler.Label(snippet);
    if (labels.valid) writer.Add(dataset::MakeSample(snippet, labels, labeler.camera(), blocks));
  }
  writer.Finalize();
}

// A regression guard, not a correctness check: the evaluation of the committed model on a fixed
// store built here (the small synthetic scene's snippets, labeled and featured by the product's
// own code), against the numbers recorded from this code beside the model
// (vin/models/default/fixture_eval.json) for its model.pt's SHA-256: any change to features,
// labels, inference or evaluation that moves them fails, and so does a new model whose numbers
// were not recorded. The metrics themselves are checked against hand-computed values in
// ranking_metrics_test.cc.
TEST_CASE(
    "Regression guard: the committed default model evaluates on a fixed fixture store to its "
    "recorded numbers",
    "[vin]") {
  const aria::AriaScene scene = aria::LoadAriaScene(testing::SmallSyntheticScene());
  const geometry::TriangleMesh mesh = geometry::ReadPly(*scene.mesh_path);
  const oracle::OracleLabeler labeler(mesh, scene.RgbCamera(), oracle::OracleOptions{});
  testing::TempDir dir;
  WriteTestStore(scene, labeler, {"vin_features"}, dir.File("store"));
  const store::StoreReader reader(dir.File("store"));
  nlohmann::json measured = {{"model_sha256", Sha256OfFile(DefaultModelDir() + "/model.pt")},
                             {"snippets", reader.records().size()},
                             {"methods", nlohmann::json::object()}};
  for (const MethodResult& r : Evaluate(reader, "test", DefaultModelDir())) {
    measured["methods"][r.method] = {{"spearman", r.spearman},
                                     {"best_pick_fraction", r.best_pick_fraction}};
  }
  INFO("measured (record it in vin/models/default/fixture_eval.json with a new model):\n"
       << measured.dump(2));
  const nlohmann::json recorded =
      nlohmann::json::parse(ReadFile(DefaultModelDir() + "/fixture_eval.json"));
  REQUIRE(recorded.at("model_sha256") == measured.at("model_sha256"));
  CHECK(recorded.at("snippets") == measured.at("snippets"));
  for (const auto& [method, values] : recorded.at("methods").items()) {
    INFO(method);
    for (const char* metric : {"spearman", "best_pick_fraction"}) {
      CHECK(measured.at("methods").at(method).at(metric).get<double>() ==
            Approx(values.at(metric).get<double>()).margin(1e-4));
    }
  }
  // And the model ranks better than every heuristic on it.
  for (const char* heuristic : {"random", "coverage", "semidense_emptiness"}) {
    CHECK(measured.at("methods").at("model").at("spearman").get<double>() >
          measured.at("methods").at(heuristic).at("spearman").get<double>());
  }
}

oracle::OracleLabeler EntityLabeler(const aria::AriaScene& scene,
                                    const geometry::TriangleMesh& mesh) {
  oracle::OracleOptions oracle_options;
  oracle_options.entities.max_per_snippet = 3;
  oracle_options.entities.radius_m = 10;
  return oracle::OracleLabeler(
      mesh,
      scene.RgbCamera(),
      oracle_options,
      aria::ReadEntities(testing::SmallSyntheticScene(), scene.world_bound_m));
}

// The entity evaluation on the small scene's own objects: the oracle ranks its own RRI_e
// perfectly; every method scores the same (entity, candidate) pairs, and the entity heuristic
// (which knows where the entity is) ranks them better than the scene-level model and random; a
// store without the entities block is refused naming it.
TEST_CASE("EvaluateEntities: rankings of RRI_e by the scene model and the heuristics",
          "[vin][entities]") {
  const aria::AriaScene scene = aria::LoadAriaScene(testing::SmallSyntheticScene());
  const geometry::TriangleMesh mesh = geometry::ReadPly(*scene.mesh_path);
  testing::TempDir dir;
  WriteTestStore(
      scene, EntityLabeler(scene, mesh), {"vin_features", "entities"}, dir.File("store"));
  const store::StoreReader reader(dir.File("store"));
  std::map<std::string, MethodResult> by_method;
  for (const MethodResult& r : EvaluateEntities(reader, "test", DefaultModelDir()))
    by_method[r.method] = r;
  REQUIRE(by_method.size() == 5);
  CHECK(by_method["oracle"].spearman == Approx(1.0));
  CHECK(by_method["oracle"].best_pick_fraction == Approx(1.0));
  for (const auto& [method, r] : by_method) CHECK(r.candidates == by_method["oracle"].candidates);
  CHECK(by_method["entity_coverage"].spearman > by_method["vin"].spearman);
  CHECK(by_method["entity_coverage"].spearman > by_method["random"].spearman);
  CHECK(by_method["entity_coverage"].spearman_seen.has_value());

  testing::TempDir plain;
  const oracle::OracleLabeler scene_only(mesh, scene.RgbCamera(), oracle::OracleOptions{});
  WriteTestStore(scene, scene_only, {"vin_features"}, plain.File("store"));
  CHECK_THROWS_WITH(EvaluateEntities(store::StoreReader(plain.File("store")), "test", ""),
                    Catch::Contains("no entities block"));
}

// An entity model trained on the small scene's RRI_e: one example per (snippet, entity labeled
// ok); bins fitted on the RRI_e of the candidates that see their entity, as RriBinner::Fit of the
// labeler's own values; the run's shape says it is an entity model, and it scores only for an
// entity, the scene model for none.
TEST_CASE("Entity VIN: trained on RRI_e, its own run, scores for an entity", "[vin][entities]") {
  const aria::AriaScene scene = aria::LoadAriaScene(testing::SmallSyntheticScene());
  const geometry::TriangleMesh mesh = geometry::ReadPly(*scene.mesh_path);
  const oracle::OracleLabeler labeler = EntityLabeler(scene, mesh);
  testing::TempDir dir;
  WriteTestStore(scene, labeler, {"vin_features", "entities"}, dir.File("store"), 1.0);
  const store::StoreReader reader(dir.File("store"));

  // The reference: the labeler's entity labels of the same snippets.
  size_t ok_entities = 0;
  std::vector<double> seen;
  const aria::Snippetizer snippetizer(scene, aria::SnippetOptions{});
  for (int i = 0; i < snippetizer.num_snippets(); ++i) {
    const oracle::SnippetLabels labels = labeler.Label(snippetizer.Make(i));
    if (!labels.valid) continue;
    for (const oracle::EntityLabel& entity : labels.entities) {
      if (entity.status != oracle::EntityLabelStatus::kOk) continue;
      ++ok_entities;
      for (size_t c = 0; c < entity.candidates.size(); ++c) {
        if (labels.candidates[c].valid && entity.candidates[c].rri != 0)
          seen.push_back(entity.candidates[c].rri);
      }
    }
  }
  REQUIRE(ok_entities > reader.records().size());  // several entities per snippet
  CHECK(ExampleRefs(reader, reader.Split("train"), TrainTarget::kEntity).size() == ok_entities);
  CHECK(ExampleRefs(reader, reader.Split("train"), TrainTarget::kScene).size() ==
        reader.records().size());
  std::vector<double> seen_in_pass;
  ExampleRefs(reader, reader.Split("train"), TrainTarget::kEntity, &seen_in_pass);
  CHECK(oracle::RriBinner::Fit(seen_in_pass, 5).edges == oracle::RriBinner::Fit(seen, 5).edges);

  TrainOptions options;
  options.target = TrainTarget::kEntity;
  options.epochs = 4;
  options.learning_rate = 5e-3;
  options.num_classes = 5;
  options.model.head_dropout = 0.0;
  const std::vector<EpochMetrics> history = Train(reader, options, dir.File("run"));
  REQUIRE(history.size() == 4);
  CHECK(history.back().train_loss < history.front().train_loss);
  const TrainedRun run = LoadTrainedRun(dir.File("run"));
  CHECK(run.shape.entity_features == EntityFeatures::kCount);
  CHECK(run.bins.edges == oracle::RriBinner::Fit(seen, 5).edges);
  CHECK(run.model->options().scene_channels == kNumSceneChannels + 1);
  options.point_dropout = 0.2;  // augmentation recomputes scene features only
  CHECK_THROWS_WITH(Train(reader, options, dir.File("bad")), Catch::Contains("point_dropout"));

  // Evaluated next to the scene model and the heuristics on the same pairs.
  std::map<std::string, MethodResult> by_method;
  for (const MethodResult& r :
       EvaluateEntities(reader, "train", DefaultModelDir(), dir.File("run")))
    by_method[r.method] = r;
  REQUIRE(by_method.count("vin_entity") == 1);
  CHECK(by_method["vin_entity"].candidates == by_method["oracle"].candidates);
  CHECK(by_method["vin_entity"].top3.has_value());
  CHECK_THROWS_WITH(EvaluateEntities(reader, "train", dir.File("run")),
                    Catch::Contains("is an entity model"));
  CHECK_THROWS_WITH(EvaluateEntities(reader, "train", "", DefaultModelDir()),
                    Catch::Contains("not an entity model"));

  // The online scorer: an entity model needs the entity, the scene model refuses one.
  const aria::Snippet snippet = snippetizer.Make(0);
  const oracle::SnippetLabels labels = labeler.Label(snippet);
  REQUIRE(labels.valid);
  REQUIRE_FALSE(labels.entities.empty());
  const std::vector<geometry::Rigid3d> poses = labels.candidate_set.KeptPoses();
  VinScorer entity_scorer(dir.File("run"));
  CHECK(entity_scorer.entity_model());
  const CandidateScores scores = entity_scorer.Score(snippet,
                                                     labels.candidate_set.T_world_reference,
                                                     poses,
                                                     labeler.camera(),
                                                     &labels.entities[0].entity);
  CHECK(scores.expected_score.size() == poses.size());
  CHECK_THROWS_WITH(
      entity_scorer.Score(snippet, labels.candidate_set.T_world_reference, poses, labeler.camera()),
      Catch::Contains("needs an entity"));
  VinScorer scene_scorer(DefaultModelDir());
  CHECK_THROWS_WITH(scene_scorer.Score(snippet,
                                       labels.candidate_set.T_world_reference,
                                       poses,
                                       labeler.camera(),
                                       &labels.entities[0].entity),
                    Catch::Contains("scores no entity"));
}

// The committed model's scores of the small synthetic scene's first snippet's kept candidates,
// against those recorded beside the model (vin/models/default/fixture_scores.json). A regression
// guard: the recorded scores come from this code, so a faster feature or network path must give
// the same scores to 1e-5.
TEST_CASE(
    "Regression guard: the committed default model scores the fixture snippet's candidates as "
    "recorded, to 1e-5",
    "[vin]") {
  const aria::AriaScene scene = aria::LoadAriaScene(testing::SmallSyntheticScene());
  const geometry::TriangleMesh mesh = geometry::ReadPly(*scene.mesh_path);
  const oracle::OracleLabeler labeler(mesh, scene.RgbCamera(), oracle::OracleOptions{});
  const aria::Snippet snippet = aria::Snippetizer(scene, aria::SnippetOptions{}).Make(0);
  const oracle::SnippetLabels labels = labeler.Label(snippet);
  REQUIRE(labels.valid);
  const std::vector<geometry::Rigid3d> poses = labels.candidate_set.KeptPoses();
  VinScorer scorer(DefaultModelDir());
  const CandidateScores scores =
      scorer.Score(snippet, labels.candidate_set.T_world_reference, poses, labeler.camera());
  const nlohmann::json measured = {{"model_sha256", Sha256OfFile(DefaultModelDir() + "/model.pt")},
                                   {"expected_score", scores.expected_score}};
  INFO("measured (record it in vin/models/default/fixture_scores.json with a new model):\n"
       << measured.dump());
  const nlohmann::json recorded =
      nlohmann::json::parse(ReadFile(DefaultModelDir() + "/fixture_scores.json"));
  REQUIRE(recorded.at("model_sha256") == measured.at("model_sha256"));
  const std::vector<float> expected = recorded.at("expected_score").get<std::vector<float>>();
  REQUIRE(scores.expected_score.size() == expected.size());
  for (size_t c = 0; c < expected.size(); ++c)
    CHECK(scores.expected_score[c] == Approx(expected[c]).margin(1e-5));
}

// The committed entity model (vin/models/entity, bringup/train_vin_entity.sh): its run's shape is
// an entity model's (checked as the scene model's is), and its scores of the fixture snippet's
// kept candidates for the snippet's nearest labeled entity are those recorded beside it
// (fixture_scores.json). A regression guard, as the scene model's: the recorded scores come from
// this code.
TEST_CASE(
    "Regression guard: the committed entity model is an entity run and scores the fixture snippet "
    "as recorded, to 1e-5",
    "[vin][entities]") {
  const TrainedRun run = LoadTrainedRun(DefaultEntityModelDir());
  CHECK(run.shape.entity_features == EntityFeatures::kCount);
  CHECK(run.model->NumParameters() == 74104 + 24 + 7 * 192);
  const aria::AriaScene scene = aria::LoadAriaScene(testing::SmallSyntheticScene());
  const geometry::TriangleMesh mesh = geometry::ReadPly(*scene.mesh_path);
  const oracle::OracleLabeler labeler = EntityLabeler(scene, mesh);
  const aria::Snippet snippet = aria::Snippetizer(scene, aria::SnippetOptions{}).Make(0);
  const oracle::SnippetLabels labels = labeler.Label(snippet);
  REQUIRE(labels.valid);
  const auto nearest = std::min_element(
      labels.entities.begin(), labels.entities.end(), [](const auto& a, const auto& b) {
        return a.distance_m < b.distance_m;
      });
  REQUIRE(nearest != labels.entities.end());
  VinScorer scorer(DefaultEntityModelDir());
  const CandidateScores scores = scorer.Score(snippet,
                                              labels.candidate_set.T_world_reference,
                                              labels.candidate_set.KeptPoses(),
                                              labeler.camera(),
                                              &nearest->entity);
  const nlohmann::json measured = {
      {"model_sha256", Sha256OfFile(DefaultEntityModelDir() + "/model.pt")},
      {"entity_uid", nearest->entity.uid},
      {"expected_score", scores.expected_score}};
  INFO("measured (record it in vin/models/entity/fixture_scores.json with a new model):\n"
       << measured.dump());
  const nlohmann::json recorded =
      nlohmann::json::parse(ReadFile(DefaultEntityModelDir() + "/fixture_scores.json"));
  REQUIRE(recorded.at("model_sha256") == measured.at("model_sha256"));
  CHECK(recorded.at("entity_uid") == measured.at("entity_uid"));
  const std::vector<float> expected = recorded.at("expected_score").get<std::vector<float>>();
  REQUIRE(scores.expected_score.size() == expected.size());
  for (size_t c = 0; c < expected.size(); ++c)
    CHECK(scores.expected_score[c] == Approx(expected[c]).margin(1e-5));
}

}  // namespace
}  // namespace nbv::vin
