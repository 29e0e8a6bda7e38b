// SPDX-License-Identifier: Apache-2.0
#include "vin/vin_training.h"

#include "vin/vin_evaluation.h"

#include <catch2/catch.hpp>

#include <filesystem>

#include "store/store_writer.h"
#include "tests/support/fake_sample.h"
#include "tests/support/temp_dir.h"

namespace nbv::vin {
namespace {

TEST_CASE("VIN training: a short run on a tiny store lowers the loss and writes the run", "[vin]") {
  testing::TempDir dir;
  store::StoreOptions store_options;
  store_options.blocks = {"depths", "vin_features"};
  store_options.train_fraction = 1.0;
  store_options.val_fraction = 0.0;
  {
    store::StoreWriter writer(dir.File("store"), store_options);
    for (int i = 0; i < 6; ++i) writer.Add(testing::FakeSample("scene" + std::to_string(i % 2), i, true));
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
  for (const char* name : {"model.pt", "bins.json", "metrics.jsonl", "config.json"}) {
    CHECK(std::filesystem::exists(dir.File(std::string("run/") + name)));
  }
  // The evaluation table compares the saved model with the baselines and the oracle.
  const std::vector<MethodResult> results = Evaluate(reader, "train", dir.File("run"));
  REQUIRE(results.size() == 5);
  CHECK(results[0].method == "model");
  CHECK(results[0].top3.has_value());
  CHECK(results.back().method == "oracle");
  CHECK(results.back().spearman == Approx(1.0));
  CHECK(results.back().best_pick_fraction == Approx(1.0));
  CHECK(EvaluationJson(results, "train").find("\"semidense_emptiness\"") != std::string::npos);
}

}  // namespace
}  // namespace nbv::vin
