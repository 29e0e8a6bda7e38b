// SPDX-License-Identifier: Apache-2.0
// The closed loop as real processes on loopback DDS (sensor_replay -> candidate_generator ->
// vin_scorer -> view_executor -> ...): its steps must be the bytes nbv_rollout --policies vin
// writes for the same episodes, also when view_executor is killed mid-episode and restarted.
#include <signal.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "aria/entities.h"
#include "aria/scene.h"
#include "aria/snippetizer.h"
#include "tests/support/dds_processes.h"
#include "tests/support/synthetic_scene.h"
#include "tests/support/temp_dir.h"
#include "util/atomic_file.h"

namespace nbv {
namespace {

namespace fs = std::filesystem;
using testing::ChildProcess;
using testing::StartComponent;
using testing::TempDir;
using testing::WaitOrKill;

constexpr int kSteps = 4;
const char kStarts[] = "1:3";

struct Reference {
  TempDir dir;
  std::string episodes;  // nbv_rollout's episodes.jsonl
};

const Reference& Rollout() {
  static Reference r;
  static const bool ready = [] {
    setenv("NBV_CACHE_DIR", r.dir.File("cache").c_str(), 1);
    std::string output;
    const int code = testing::RunCommand(
        testing::BinDir() + "/nbv_rollout --scene " + testing::SmallSyntheticScene() +
            " --policies vin --starts " + kStarts + " --steps " + std::to_string(kSteps) +
            " --out " + r.dir.File("rollout"),
        &output);
    if (code != 0) throw std::runtime_error("nbv_rollout failed: " + output);
    r.episodes = ReadFile(r.dir.File("rollout/episodes.jsonl"));
    return true;
  }();
  (void)ready;
  return r;
}

size_t Lines(const std::string& path) {
  std::error_code error;
  if (!fs::exists(path, error)) return 0;
  const std::string text = ReadFile(path);
  return static_cast<size_t>(std::count(text.begin(), text.end(), '\n'));
}

std::string JournalIn(const std::string& dir) {
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(dir, error)) return entry.path().string();
  return "";
}

// The loop's other processes; view_executor is started by the test case.
struct Loop {
  std::unique_ptr<ChildProcess> candidates = StartComponent("candidate_generator");
  std::unique_ptr<ChildProcess> scorer = StartComponent("vin_scorer");
  std::unique_ptr<ChildProcess> replay =
      StartComponent("sensor_replay",
                     {"scene_dirs=" + testing::SmallSyntheticScene(),
                      std::string("snippet_range=") + kStarts,
                      "max_in_flight=1000"});
};

std::vector<std::string> ExecutorSets(const TempDir& out) {
  return {"planner.steps=" + std::to_string(kSteps),
          "state_dir=" + out.File("state"),
          "out_dir=" + out.File("loop")};
}

TEST_CASE("Closed loop: the DDS loop takes the steps nbv_rollout --policies vin takes",
          "[dds][closed_loop]") {
  const Reference& reference = Rollout();
  testing::IsolateDds("closed_loop_equal");
  TempDir out;
  auto echo =
      std::make_unique<ChildProcess>(std::vector<std::string>{testing::BinDir() + "/nbv_topic",
                                                              "echo",
                                                              "nbv/episode_steps",
                                                              "--json",
                                                              "--count",
                                                              std::to_string(2 * (kSteps + 1)),
                                                              "--timeout",
                                                              "120"});
  auto executor = StartComponent("view_executor", ExecutorSets(out));
  Loop loop;
  REQUIRE(WaitOrKill(executor.get(), std::chrono::seconds(180)) == 0);
  CHECK(ReadFile(out.File("loop/episodes.jsonl")) == reference.episodes);
  CHECK(Lines(JournalIn(out.File("state"))) == 2 * kSteps);
  // Every step, the start included, went out on nbv/episode_steps.
  std::vector<nlohmann::json> steps;
  for (std::string line; echo->ReadLine(&line);) steps.push_back(nlohmann::json::parse(line));
  REQUIRE(steps.size() == 2 * (kSteps + 1));
  int last = 0;
  for (const nlohmann::json& step : steps) {
    CHECK(step["policy"] == "vin");
    last += step["last"].get<bool>() ? 1 : 0;
  }
  CHECK(last == 2);
}

// With point pruning the replay must hold every snippet before the starts (the walk's map), so
// these episodes start at 0 and 1; candidate_generator keeps the map before each recorded snippet.
TEST_CASE(
    "Closed loop: with point pruning the DDS loop takes the steps nbv_rollout --pruning points "
    "takes",
    "[dds][closed_loop]") {
  TempDir reference;
  setenv("NBV_CACHE_DIR", reference.File("cache").c_str(), 1);
  std::string output;
  REQUIRE(testing::RunCommand(testing::BinDir() + "/nbv_rollout --scene " +
                                  testing::SmallSyntheticScene() +
                                  " --policies vin --pruning points --starts 0:2 --steps " +
                                  std::to_string(kSteps) + " --out " + reference.File("rollout"),
                              &output) == 0);
  INFO(output);
  const std::string episodes = ReadFile(reference.File("rollout/episodes.jsonl"));
  testing::IsolateDds("closed_loop_points");
  TempDir out;
  std::vector<std::string> sets = ExecutorSets(out);
  sets.push_back("candidates.pruning=points");
  auto executor = StartComponent("view_executor", sets);
  auto candidates = StartComponent("candidate_generator",
                                   {"candidates.pruning=points", "episode_walk_maps=true"});
  auto scorer = StartComponent("vin_scorer");
  auto replay = StartComponent(
      "sensor_replay",
      {"scene_dirs=" + testing::SmallSyntheticScene(), "snippet_range=0:2", "max_in_flight=1000"});
  REQUIRE(WaitOrKill(executor.get(), std::chrono::seconds(180)) == 0);
  CHECK(ReadFile(out.File("loop/episodes.jsonl")) == episodes);
}

TEST_CASE("Closed loop: view_executor killed mid-episode and restarted finishes the same episodes",
          "[dds][closed_loop]") {
  const Reference& reference = Rollout();
  testing::IsolateDds("closed_loop_restart");
  TempDir out;
  auto executor = StartComponent("view_executor", ExecutorSets(out));
  Loop loop;
  // Kill it once a step is journaled and the episodes are still running.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (Lines(JournalIn(out.File("state"))) < 2 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  executor->Kill(SIGKILL);
  executor->Wait();
  const size_t journaled = Lines(JournalIn(out.File("state")));
  INFO("journaled steps when killed: " << journaled);
  REQUIRE(journaled >= 2);
  CHECK(journaled < 2 * kSteps);
  CHECK_FALSE(fs::exists(out.File("loop/episodes.jsonl")));

  auto restarted = StartComponent("view_executor", ExecutorSets(out));
  REQUIRE(WaitOrKill(restarted.get(), std::chrono::seconds(180)) == 0);
  CHECK(ReadFile(out.File("loop/episodes.jsonl")) == reference.episodes);
  CHECK(Lines(JournalIn(out.File("state"))) == 2 * kSteps);  // no step taken twice
}

TEST_CASE(
    "Closed loop: with mesh_oracle and store_writer every episode state is labeled and stored",
    "[dds][closed_loop]") {
  const Reference& reference = Rollout();
  testing::IsolateDds("closed_loop_record");
  TempDir out;
  std::vector<std::string> sets = ExecutorSets(out);
  sets.push_back("record_to_store=true");
  auto executor = StartComponent("view_executor", sets);
  // The workers wait for both datasets: the replay's and view_executor's.
  auto writer = StartComponent(
      "store_writer",
      {"store_dir=" + out.File("store"), "expected_datasets=2", "store.blocks=vin_features"});
  auto oracle = StartComponent("mesh_oracle", {"expected_datasets=2"});
  auto candidates = StartComponent("candidate_generator", {"expected_datasets=2"});
  auto scorer = StartComponent("vin_scorer");
  auto replay = StartComponent("sensor_replay",
                               {"scene_dirs=" + testing::SmallSyntheticScene(),
                                std::string("snippet_range=") + kStarts,
                                "keep_stored=true"});
  REQUIRE(WaitOrKill(executor.get(), std::chrono::seconds(240)) == 0);
  REQUIRE(WaitOrKill(writer.get(), std::chrono::seconds(60)) == 0);
  CHECK(ReadFile(out.File("loop/episodes.jsonl")) == reference.episodes);
  std::string log;
  REQUIRE(testing::RunCommand(testing::BinDir() + "/nbv_store verify " + out.File("store"), &log) ==
          0);
  REQUIRE(testing::RunCommand(testing::BinDir() + "/nbv_store info " + out.File("store"), &log) ==
          0);
  // The two starts and the states after steps 1 .. K-1 of both episodes (the last state is not
  // published: no step follows it).
  const int recorded = 2 + 2 * (kSteps - 1);
  CHECK(nlohmann::json::parse(log)["samples"] == recorded);

  // The recorded states train beside a labeled store of the walk (every scene in train: nothing
  // held out that the states could leak into), and a store is not its own extra store.
  REQUIRE(testing::RunCommand(testing::BinDir() + "/nbv_label --scene " +
                                  testing::SmallSyntheticScene() + " --store " +
                                  out.File("walk_store") +
                                  " --store-blocks vin_features --set store.train_fraction=1 "
                                  "--set store.val_fraction=0",
                              &log) == 0);
  REQUIRE(testing::RunCommand(testing::BinDir() + "/nbv_store info " + out.File("walk_store"),
                              &log) == 0);
  const int walk = nlohmann::json::parse(log)["samples"].get<int>();
  REQUIRE(testing::RunCommand(testing::BinDir() + "/nbv_vin train --epochs 1 --store " +
                                  out.File("walk_store") + " --extra-train-store " +
                                  out.File("store") + " --out " + out.File("run"),
                              &log) == 0);
  const nlohmann::json config = nlohmann::json::parse(ReadFile(out.File("run/config.json")));
  CHECK(config["train_snippets"] == walk + recorded);
  CHECK(config["extra_train_stores"][0] == out.File("store"));
  CHECK(testing::RunCommand(testing::BinDir() + "/nbv_vin train --epochs 1 --store " +
                                out.File("store") + " --extra-train-store " + out.File("store") +
                                " --out " + out.File("twice"),
                            &log) != 0);
  CHECK(log.find(out.File("store") + ": given twice") != std::string::npos);
  CHECK_FALSE(fs::exists(out.File("twice")));
}

// The scene's object nearest the starts' last rig positions as a user's box spec,
// cx,cy,cz,sx,sy,sz,yaw_deg (its rotation is a yaw, as the generator's objects are).
std::string NearestObjectAsBox() {
  const aria::AriaScene scene = aria::LoadAriaScene(testing::SmallSyntheticScene());
  const aria::Snippetizer snippetizer(scene, aria::SnippetOptions{});
  const Eigen::Vector3d rig = 0.5 * (snippetizer.Make(1).T_world_rig.back().translation +
                                     snippetizer.Make(2).T_world_rig.back().translation);
  const std::vector<aria::Entity> entities =
      aria::ReadEntities(testing::SmallSyntheticScene(), 1e4);
  if (entities.empty()) throw std::runtime_error("the small scene has no object");
  const auto centre = [](const aria::Entity& e) {
    return Eigen::Vector3d(e.T_world_object * e.box_in_object.center());
  };
  const aria::Entity& e = *std::min_element(
      entities.begin(), entities.end(), [&](const aria::Entity& a, const aria::Entity& b) {
        return (centre(a) - rig).norm() < (centre(b) - rig).norm();
      });
  const Eigen::Matrix3d R = e.T_world_object.RotationMatrix();
  if (std::abs(R(2, 2) - 1) > 1e-9) throw std::runtime_error("the object is not upright");
  const Eigen::Vector3d size = e.box_in_object.sizes();
  char spec[256];
  std::snprintf(spec,
                sizeof(spec),
                "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g",
                centre(e).x(),
                centre(e).y(),
                centre(e).z(),
                size.x(),
                size.y(),
                size.z(),
                std::atan2(R(1, 0), R(0, 0)) * 180 / M_PI);
  return spec;
}

// With a focus set before the loop starts (nbv_topic focus), vin_scorer scores with the entity
// model and view_executor's episodes measure the focus: the steps are the bytes nbv_rollout
// --policies vin_entity --focus writes for the same entity.
TEST_CASE(
    "Closed loop: with a focus the DDS loop takes the steps nbv_rollout --policies vin_entity "
    "takes",
    "[dds][closed_loop][entities]") {
  const std::string box = NearestObjectAsBox();
  TempDir reference;
  setenv("NBV_CACHE_DIR", reference.File("cache").c_str(), 1);
  std::string output;
  const int code = testing::RunCommand(
      testing::BinDir() + "/nbv_rollout --scene " + testing::SmallSyntheticScene() +
          " --policies vin_entity --focus box:" + box + " --starts " + kStarts + " --steps " +
          std::to_string(kSteps) + " --out " + reference.File("rollout"),
      &output);
  INFO(output);
  REQUIRE(code == 0);
  const std::string expected = ReadFile(reference.File("rollout/episodes.jsonl"));
  REQUIRE(expected.find("\"focus\"") != std::string::npos);

  testing::IsolateDds("closed_loop_focus");
  TempDir out;
  ChildProcess focus({testing::BinDir() + "/nbv_topic",
                      "focus",
                      "--scene",
                      fs::path(testing::SmallSyntheticScene()).filename().string(),
                      "--box",
                      box});
  std::string line;
  REQUIRE(focus.ReadLine(&line));  // published
  auto executor = StartComponent("view_executor", ExecutorSets(out));
  auto candidates = StartComponent("candidate_generator");
  auto scorer = StartComponent("vin_scorer");
  // Both readers of the latched focus are up before the first snippet exists.
  std::this_thread::sleep_for(std::chrono::seconds(3));
  auto replay = StartComponent("sensor_replay",
                               {"scene_dirs=" + testing::SmallSyntheticScene(),
                                std::string("snippet_range=") + kStarts,
                                "max_in_flight=1000"});
  REQUIRE(WaitOrKill(executor.get(), std::chrono::seconds(180)) == 0);
  CHECK(ReadFile(out.File("loop/episodes.jsonl")) == expected);
}

}  // namespace
}  // namespace nbv
