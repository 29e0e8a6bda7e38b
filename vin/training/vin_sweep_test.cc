// SPDX-License-Identifier: Apache-2.0
#include "vin/training/vin_sweep.h"

#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "tests/support/fake_sample.h"
#include "tests/support/figure_check.h"
#include "tests/support/temp_dir.h"
#include "util/atomic_file.h"
#include "util/errors.h"

namespace nbv::vin {
namespace {

SweepSpace Space(const std::string& text) {
  static int count = 0;
  static testing::TempDir dir;
  const std::string path = dir.File("space" + std::to_string(count++) + ".yaml");
  testing::WriteText(path, text);
  return ReadSweepSpace(path);
}

TEST_CASE("Sweep space: a grid in file order, a seeded sample of it, errors with file and line",
          "[vin]") {
  const SweepSpace grid = Space(
      "method: grid\nparameters:\n  learning_rate: [0.001, 0.002]\n  model.head_dropout: [0, "
      "0.1, 0.2]\n");
  const std::vector<std::vector<std::string>> trials = SweepTrials(grid);
  REQUIRE(trials.size() == 6);
  CHECK(trials[0] == std::vector<std::string>{"learning_rate=0.001", "model.head_dropout=0"});
  CHECK(trials[1] == std::vector<std::string>{"learning_rate=0.001", "model.head_dropout=0.1"});
  CHECK(trials[5] == std::vector<std::string>{"learning_rate=0.002", "model.head_dropout=0.2"});

  const std::string random_text =
      "method: random\ntrials: 4\nseed: 3\nparameters:\n  learning_rate: [0.001, 0.002]\n  "
      "model.head_dropout: [0, 0.1, 0.2]\n";
  const std::vector<std::vector<std::string>> sample = SweepTrials(Space(random_text));
  REQUIRE(sample.size() == 4);
  CHECK(std::set<std::vector<std::string>>(sample.begin(), sample.end()).size() == 4);
  for (const auto& trial : sample) CHECK(std::count(trials.begin(), trials.end(), trial) == 1);
  CHECK(SweepTrials(Space(random_text)) == sample);  // seeded
  CHECK(SweepTrials(Space("method: random\ntrials: 10\nparameters: {seed: [1, 2]}\n")).size() ==
        2);  // at most every combination

  CHECK_THROWS_WITH(Space("method: grid\nparameters:\n  learning_rate: []\n"),
                    Catch::Contains(":3") && Catch::Contains("parameters.learning_rate"));
  CHECK_THROWS_WITH(Space("method: annealing\nparameters: {seed: [1]}\n"),
                    Catch::Contains(":1") && Catch::Contains("annealing"));
  CHECK_THROWS_WITH(Space("methd: grid\nparameters: {seed: [1]}\n"),
                    Catch::Contains("methd") && Catch::Contains("unknown field"));
  CHECK_THROWS_WITH(Space("method: random\nparameters: {seed: [1]}\n"),
                    Catch::Contains("needs trials"));
  CHECK_THROWS_WITH(Space("method: grid\n"), Catch::Contains("no parameters"));
}

TEST_CASE("Sweep: one run per trial, ranked by validation Spearman, resumable after a kill",
          "[vin]") {
  testing::TempDir dir;
  testing::WriteFakeTrainStore(dir.File("store"), 4, 2);
  const store::StoreReader reader(dir.File("store"));
  TrainOptions base;
  base.epochs = 2;
  base.num_classes = 5;
  const SweepSpace space =
      Space("method: grid\nparameters:\n  learning_rate: [0.001, 0.01]\n  seed: [1, 2]\n");
  int trained = 0;
  SweepCallbacks callbacks;
  callbacks.on_trial = [&](int, int trials, const std::vector<std::string>&, bool done) {
    CHECK(trials == 4);
    trained += done ? 0 : 1;
  };
  const std::vector<TrialResult> results =
      RunSweep(reader, base, space, dir.File("sweep"), callbacks);
  CHECK(trained == 4);
  REQUIRE(results.size() == 4);
  for (size_t r = 1; r < results.size(); ++r)
    CHECK(results[r - 1].val_spearman >= results[r].val_spearman);
  std::set<int> seen;
  for (const TrialResult& r : results) {
    seen.insert(r.trial);
    CHECK(r.epochs == 2);
    CHECK(r.best_epoch >= 1);
    CHECK(std::filesystem::exists(
        dir.File("sweep/trial-00" + std::to_string(r.trial) + "/run/model.pt")));
    // The run is the one nbv_vin train --set would make: its config records the trial's values.
    const nlohmann::json config = nlohmann::json::parse(
        ReadFile(dir.File("sweep/trial-00" + std::to_string(r.trial) + "/run/config.json")));
    for (const std::string& a : r.assignment) {
      const std::string key = a.substr(0, a.find('='));
      CHECK(std::stod(config["train"][key].get<std::string>()) ==
            std::stod(a.substr(a.find('=') + 1)));
    }
  }
  CHECK(seen.size() == 4);
  const std::string table = ReadFile(dir.File("sweep/results.md"));
  CHECK(table.find("| 1 | trial-00" + std::to_string(results[0].trial)) != std::string::npos);
  testing::CheckFigure(dir.File("sweep/figures/val_spearman.png"));

  // Killed during trial 2: its result never written, its run half there. The resumed sweep keeps
  // the other three and trains that one again, to the same figures (seeded).
  std::filesystem::remove(dir.File("sweep/trial-002/result.json"));
  std::filesystem::remove(dir.File("sweep/trial-002/run/model.pt"));
  trained = 0;
  const std::vector<TrialResult> resumed =
      RunSweep(reader, base, space, dir.File("sweep"), callbacks);
  CHECK(trained == 1);
  REQUIRE(resumed.size() == 4);
  for (size_t r = 0; r < 4; ++r) {
    CHECK(resumed[r].trial == results[r].trial);
    CHECK(resumed[r].val_spearman == results[r].val_spearman);
  }

  // Another space or base in the same directory is refused; a bad value before anything trains.
  TrainOptions other = base;
  other.epochs = 3;
  CHECK_THROWS_WITH(RunSweep(reader, other, space, dir.File("sweep")),
                    Catch::Contains("sweep.json") && Catch::Contains("another space"));
  CHECK_THROWS_WITH(RunSweep(reader,
                             base,
                             Space("method: grid\nparameters: {learning_rate: [0.001, -1]}\n"),
                             dir.File("bad")),
                    Catch::Contains("trial 1") && Catch::Contains("learning_rate"));
  CHECK_FALSE(std::filesystem::exists(dir.File("bad/trial-000")));
  CHECK_THROWS_WITH(
      RunSweep(
          reader, base, Space("method: grid\nparameters: {no_such_key: [1]}\n"), dir.File("bad")),
      Catch::Contains("no_such_key"));
}

}  // namespace
}  // namespace nbv::vin
