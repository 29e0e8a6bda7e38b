// SPDX-License-Identifier: Apache-2.0
// The labeling pipeline as real processes exchanging DDS samples on loopback: the store they
// build must equal `nbv_label --store` on the same scenes, whatever the start order, crashes,
// restarts and sharding. Each test case runs on its own DDS domain and discovery tag.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "aria/entities.h"
#include "scene_gen/scene_generator.h"
#include "store/store_reader.h"
#include "store/store_verify.h"
#include "tests/support/child_process.h"
#include "tests/support/dds_processes.h"
#include "tests/support/pipeline_fixture.h"
#include "tests/support/synthetic_scene.h"
#include "tests/support/temp_dir.h"
#include "tests/support/vin_reference.h"
#include "util/atomic_file.h"
#include "util/file_lock.h"
#include "util/random.h"
#include "util/tar_io.h"

namespace nbv {
namespace {

namespace fs = std::filesystem;
using testing::CheckSameAsReference;
using testing::ChildProcess;
using testing::IsolateDds;
using testing::Pending;
using testing::PipelineFixture;
using testing::PipelineScenes;
using testing::SceneList;
using testing::TempDir;
using testing::WaitForPending;
using testing::WaitOrKill;

TEST_CASE("DDS pipeline: four processes build the same store as nbv_label --store", "[dds]") {
  const PipelineFixture& fixture = PipelineScenes();
  IsolateDds("pipeline");
  TempDir out;
  auto writer = testing::StartComponent("store_writer", {"store_dir=" + out.File("store")});
  auto oracle = testing::StartComponent("mesh_oracle");
  auto candidates = testing::StartComponent("candidate_generator");
  auto replay =
      testing::StartComponent("sensor_replay", {SceneList(fixture.scenes), "max_in_flight=4"});
  CHECK(WaitOrKill(writer.get(), std::chrono::seconds(240)) == 0);
  CHECK(WaitOrKill(replay.get(), std::chrono::seconds(60)) == 0);
  // The workers leave by themselves once the dataset is complete: no orphans.
  CHECK(WaitOrKill(oracle.get(), std::chrono::seconds(30)) == 0);
  CHECK(WaitOrKill(candidates.get(), std::chrono::seconds(30)) == 0);
  CheckSameAsReference(out.File("store"));
}

TEST_CASE(
    "ROS 2 on the wire: another participant sees every topic typed as rmw_cyclonedds names it",
    "[dds]") {
  const PipelineFixture& fixture = PipelineScenes();
  IsolateDds("ros2_names");
  TempDir out;
  auto writer = testing::StartComponent("store_writer", {"store_dir=" + out.File("store")});
  auto oracle = testing::StartComponent("mesh_oracle");
  auto candidates = testing::StartComponent("candidate_generator");
  auto replay = testing::StartComponent("sensor_replay", {SceneList(fixture.scenes)});
  // nbv_topic discover is a participant of its own that only reads DDS's discovery data, as
  // `ros2 topic list -t` does: it knows the names only from the wire.
  std::string listing;
  REQUIRE(testing::RunCommand(
              testing::BinDir() + "/nbv_topic discover --timeout 4", &listing, false) == 0);
  const std::map<std::string, std::string> expected = {
      {"rt/nbv/scene_calibration", "SceneCalibration"},
      {"rt/nbv/scene_mesh", "SceneMesh"},
      {"rt/nbv/dataset", "Dataset"},
      {"rt/nbv/snippets", "Snippet"},
      {"rt/nbv/candidates", "CandidateSet"},
      {"rt/nbv/oracle_labels", "OracleLabels"},
      {"rt/nbv/store_acks", "StoreAck"},
      {"rt/nbv/status", "ComponentStatus"}};
  std::map<std::string, std::string> seen;
  std::istringstream lines(listing);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream fields(line);
    std::string topic, type;
    fields >> topic >> type;
    seen[topic] = type;
  }
  INFO(listing);
  for (const auto& [topic, type] : expected)
    CHECK(seen[topic] == "nbv_msgs::msg::dds_::" + type + "_");
  CHECK(WaitOrKill(writer.get(), std::chrono::seconds(240)) == 0);
}

TEST_CASE("DDS pipeline: with point filters on, the store equals nbv_label's with the same filters",
          "[dds]") {
  const PipelineFixture& fixture = PipelineScenes();
  IsolateDds("point_filters");
  TempDir out;
  const std::vector<std::string> filters = {"snippets.filter.max_dist_std=0.05",
                                            "snippets.filter.statistical_k=10",
                                            "snippets.filter.voxel_m=0.05"};
  std::string command = testing::BinDir() + "/nbv_label --store " + out.File("reference");
  for (const std::string& scene : fixture.scenes) command += " --scene " + scene;
  for (const std::string& set : filters) command += " --set " + set;
  std::string output;
  REQUIRE(testing::RunCommand(command, &output) == 0);
  // Every component gets the filters: they are part of the labeler configuration's signature.
  std::vector<std::string> writer_sets = filters, replay_sets = filters;
  writer_sets.push_back("store_dir=" + out.File("store"));
  replay_sets.push_back(SceneList(fixture.scenes));
  auto writer = testing::StartComponent("store_writer", writer_sets);
  auto oracle = testing::StartComponent("mesh_oracle", filters);
  auto candidates = testing::StartComponent("candidate_generator", filters);
  auto replay = testing::StartComponent("sensor_replay", replay_sets);
  CHECK(WaitOrKill(writer.get(), std::chrono::seconds(240)) == 0);
  CHECK(WaitOrKill(replay.get(), std::chrono::seconds(60)) == 0);
  CheckSameAsReference(out.File("store"), out.File("reference"));
  CHECK(nlohmann::json::parse(ReadFile(out.File("store/manifest.json")))
            .at("scene_point_filter")
            .size() == 2);
}

TEST_CASE("DDS pipeline: sensor_replay replays ATEK shards into the store nbv_label builds",
          "[dds]") {
  const PipelineFixture& fixture = PipelineScenes();
  IsolateDds("atek");
  TempDir out;
  const std::string scene = fixture.scenes[0];
  const std::string atek = out.File("atek/" + fs::path(scene).filename().string());
  std::string output;
  REQUIRE(testing::RunCommand("/usr/bin/python3 " + std::string(NBV_SOURCE_DIR) +
                                  "/tests/support/write_atek_shards.py " + scene + " " + atek,
                              &output) == 0);
  const std::string mesh = scene + "/scene_ply_" + fs::path(scene).filename().string() + ".ply";
  REQUIRE(testing::RunCommand(testing::BinDir() + "/nbv_label --scene " + atek + " --mesh " + mesh +
                                  " --store " + out.File("reference"),
                              &output) == 0);
  auto writer = testing::StartComponent("store_writer", {"store_dir=" + out.File("store")});
  auto oracle = testing::StartComponent("mesh_oracle");
  auto candidates = testing::StartComponent("candidate_generator");
  auto replay =
      testing::StartComponent("sensor_replay", {"scene_dirs=" + atek, "mesh_paths=" + mesh});
  CHECK(WaitOrKill(writer.get(), std::chrono::seconds(240)) == 0);
  CHECK(WaitOrKill(replay.get(), std::chrono::seconds(60)) == 0);
  CheckSameAsReference(out.File("store"), out.File("reference"));
}

TEST_CASE("store_replay: a store replayed and recorded again is the same store", "[dds]") {
  const PipelineFixture& fixture = PipelineScenes();
  IsolateDds("store_replay");
  TempDir out;
  // The replay starts first: its samples wait for the late recorder (transient-local).
  auto replay = testing::StartComponent(
      "store_replay", {"store_dir=" + fixture.reference_store, "max_in_flight=3"});
  std::string published;  // the recorder starts once the replay's first samples are out
  REQUIRE(testing::RunCommand(
              testing::BinDir() + "/nbv_topic echo --json --timeout 60 --count 3 nbv/oracle_labels",
              &published,
              false) == 0);
  REQUIRE(std::count(published.begin(), published.end(), '\n') >= 3);  // not a timeout
  auto writer = testing::StartComponent("store_writer", {"store_dir=" + out.File("again")});
  CHECK(WaitOrKill(writer.get(), std::chrono::seconds(120)) == 0);
  CHECK(WaitOrKill(replay.get(), std::chrono::seconds(60)) == 0);
  CheckSameAsReference(out.File("again"));

  // A store that is not there, or a split that is not one, stops it with the reason named.
  std::string output;
  CHECK(testing::RunCommand(
            testing::BinDir() + "/store_replay --set store_dir=" + out.File("missing"), &output) !=
        0);
  CHECK(output.find(out.File("missing")) != std::string::npos);
  CHECK(testing::RunCommand(testing::BinDir() + "/store_replay --set store_dir=" +
                                fixture.reference_store + " --set split=dev",
                            &output) != 0);
  CHECK(output.find("split = 'dev'") != std::string::npos);
}

TEST_CASE("DDS pipeline: a store_writer started late still receives everything", "[dds]") {
  const PipelineFixture& fixture = PipelineScenes();
  IsolateDds("late_writer");
  TempDir out;
  auto oracle = testing::StartComponent("mesh_oracle");
  auto candidates = testing::StartComponent("candidate_generator");
  auto replay =
      testing::StartComponent("sensor_replay", {SceneList(fixture.scenes), "max_in_flight=3"});
  // The writer starts once the first snippets' labels are out (all max_in_flight of them).
  std::string labeled;
  REQUIRE(
      testing::RunCommand(
          testing::BinDir() + "/nbv_topic echo --json --timeout 120 --count 3 nbv/oracle_labels",
          &labeled,
          false) == 0);
  REQUIRE(std::count(labeled.begin(), labeled.end(), '\n') >= 3);  // not a timeout
  auto writer = testing::StartComponent("store_writer", {"store_dir=" + out.File("store")});
  CHECK(WaitOrKill(writer.get(), std::chrono::seconds(240)) == 0);
  CheckSameAsReference(out.File("store"));
}

TEST_CASE(
    "DDS pipeline: SIGKILL mesh_oracle, then store_writer, restart each: nothing lost or "
    "duplicated",
    "[dds]") {
  const PipelineFixture& fixture = PipelineScenes();
  IsolateDds("kill_restart");
  TempDir out;
  const std::string store = out.File("store");
  auto writer = testing::StartComponent("store_writer", {"store_dir=" + store});
  auto oracle = testing::StartComponent("mesh_oracle");
  auto candidates = testing::StartComponent("candidate_generator");
  auto replay =
      testing::StartComponent("sensor_replay", {SceneList(fixture.scenes), "max_in_flight=3"});
  REQUIRE(WaitForPending(store, 1));
  oracle->Kill(SIGKILL);
  oracle->Wait();
  oracle = testing::StartComponent("mesh_oracle");
  REQUIRE(WaitForPending(store, 4));
  writer->Kill(SIGKILL);
  writer->Wait();
  writer = testing::StartComponent("store_writer", {"store_dir=" + store});
  CHECK(WaitOrKill(writer.get(), std::chrono::seconds(240)) == 0);
  CheckSameAsReference(store);
}

// The finalise window: store_writer killed right after sensor_replay announced the dataset
// complete, under the launch of bringup/, which restarts it. The launch must end by itself, with
// the store finalised: the replay stays until the store reports that it is finalised, so the
// restarted writer still receives the completed dataset.
TEST_CASE(
    "DDS pipeline: store_writer SIGKILLed right after the dataset completes, restarted by the "
    "launch: the launch ends by itself with the same store",
    "[dds]") {
  const PipelineFixture& fixture = PipelineScenes();
  IsolateDds("finalise_window");
  TempDir out;
  const std::string store = out.File("store");
  setenv("NBV_ROOT", NBV_SOURCE_DIR, 1);
  setenv(
      "NBV_SCENES", SceneList(fixture.scenes).substr(std::string("scene_dirs=").size()).c_str(), 1);
  setenv("NBV_STORE", store.c_str(), 1);
  ChildProcess launch({"/usr/bin/timeout",
                       "240",
                       testing::BinDir() + "/nbv_launch",
                       std::string(NBV_SOURCE_DIR) + "/bringup/label_pipeline.launch.yaml"});
  pid_t writer = -1;
  bool killed = false;
  std::string output;
  for (std::string line; launch.ReadLine(&line);) {
    output += line + "\n";
    const std::string started = "[launch] started store_writer (pid ";
    if (const size_t at = line.find(started); at != std::string::npos)
      writer = std::stoi(line.substr(at + started.size()));
    if (!killed && line.find("[sensor_replay]") != std::string::npos &&
        line.find("dataset complete") != std::string::npos) {
      REQUIRE(writer > 0);
      kill(writer, SIGKILL);
      killed = true;
    }
  }
  INFO(output);
  CHECK(launch.Wait() == 0);  // 124: timeout's code for a launch that never ended
  REQUIRE(killed);
  CHECK(output.find("restarting store_writer") != std::string::npos);
  CheckSameAsReference(store);
}

TEST_CASE(
    "DDS pipeline: two mesh_oracle workers share the snippets, and when one is killed for good "
    "the other takes over its share",
    "[dds]") {
  const PipelineFixture& fixture = PipelineScenes();
  IsolateDds("workers");
  TempDir out;
  const std::string store = out.File("store");
  auto writer = testing::StartComponent("store_writer", {"store_dir=" + store});
  auto first = testing::StartComponent("mesh_oracle", {"lease_s=1"});
  auto second = testing::StartComponent("mesh_oracle", {"lease_s=1"});
  auto candidates = testing::StartComponent("candidate_generator");
  auto replay =
      testing::StartComponent("sensor_replay", {SceneList(fixture.scenes), "max_in_flight=4"});
  REQUIRE(WaitForPending(store, 6));
  // With a static split the dead worker's snippets would stay unlabeled, and the replay, waiting
  // for their acknowledgements, would stall: its lease lapses instead and the other labels them.
  second->Kill(SIGKILL);
  second->Wait();
  CHECK(WaitOrKill(writer.get(), std::chrono::seconds(240)) == 0);
  CHECK(WaitOrKill(first.get(), std::chrono::seconds(30)) == 0);
  CheckSameAsReference(store);
}

TEST_CASE(
    "DDS pipeline: a malformed scene and a duplicate scene id are reported and skipped, the others "
    "are labeled",
    "[dds]") {
  const PipelineFixture& fixture = PipelineScenes();
  IsolateDds("malformed");
  TempDir out;
  fs::create_directories(out.File("broken"));
  testing::WriteText(out.File("broken/trajectory.csv"),
                     "graph_uid,tracking_timestamp_us\nsimulated,zero\n");
  // The report: nbv/dataset (transient-local) names the skipped scene and why.
  ChildProcess datasets({testing::BinDir() + "/nbv_topic", "echo", "--json", "nbv/dataset"});
  auto writer = testing::StartComponent("store_writer", {"store_dir=" + out.File("store")});
  auto oracle = testing::StartComponent("mesh_oracle");
  auto candidates = testing::StartComponent("candidate_generator");
  // ... and a copy of the first scene under another parent: the same scene id, refused.
  const std::string twin = out.File("twin/" + fs::path(fixture.scenes[0]).filename().string());
  fs::create_directories(out.File("twin"));
  fs::copy(fixture.scenes[0], twin, fs::copy_options::recursive);
  auto replay = testing::StartComponent(
      "sensor_replay",
      {SceneList({fixture.scenes[0], out.File("broken"), fixture.scenes[1], twin})});
  CHECK(WaitOrKill(writer.get(), std::chrono::seconds(240)) == 0);
  CHECK(WaitOrKill(replay.get(), std::chrono::seconds(60)) == 0);
  CheckSameAsReference(out.File("store"));
  datasets.Kill(SIGINT);
  nlohmann::json last;
  for (std::string line; datasets.ReadLine(&line);) {
    if (line.find('{') != std::string::npos)
      last = nlohmann::json::parse(line.substr(line.find('{')));
  }
  INFO(last.dump());
  REQUIRE(last.contains("skipped"));
  REQUIRE(last.at("skipped").size() == 2);
  const std::string report = last.at("skipped")[0].get<std::string>();
  CHECK(report.find(out.File("broken")) == 0);
  CHECK(report.find("trajectory.csv") != std::string::npos);  // why: the file that is wrong
  const std::string duplicate = last.at("skipped")[1].get<std::string>();
  CHECK(duplicate.find(twin + ": its scene id") == 0);
  CHECK(duplicate.find("taken by " + fixture.scenes[0]) != std::string::npos);
  CHECK(last.at("complete") == true);
  CHECK(last.at("scenes").size() == 2);
}

// Two sensor_replays whose scenes share a directory name, hence a scene id, but not a mesh: no
// component may label or store one scene's snippet with the other's parts, and store_writer ends
// the run loudly (it exits non-zero with the reason, again when restarted) instead of finalising a
// store that mixes them.
TEST_CASE(
    "DDS pipeline: two replays of different scenes that share an id never mix; store_writer "
    "refuses them and exits non-zero",
    "[dds]") {
  const PipelineFixture& fixture = PipelineScenes();
  IsolateDds("shared_scene_id");
  TempDir out;
  const std::string name = fs::path(fixture.scenes[0]).filename().string();
  const std::string twin = out.File("twin/" + name);  // scene 2's files under scene 1's name
  fs::create_directories(out.File("twin"));
  fs::copy(fixture.scenes[1], twin, fs::copy_options::recursive);
  std::string output;
  REQUIRE(testing::RunCommand(testing::BinDir() + "/nbv_label --scene " + twin + " --store " +
                                  out.File("twin_reference"),
                              &output) == 0);
  const std::string store = out.File("store");
  auto writer =
      testing::StartComponent("store_writer", {"store_dir=" + store, "expected_datasets=2"});
  auto oracle = testing::StartComponent("mesh_oracle", {"expected_datasets=2"});
  auto candidates = testing::StartComponent("candidate_generator", {"expected_datasets=2"});
  auto first = testing::StartComponent(
      "sensor_replay", {SceneList({fixture.scenes[0]}), "node_name=replay_a", "max_in_flight=4"});
  auto second = testing::StartComponent(
      "sensor_replay", {SceneList({twin}), "node_name=replay_b", "max_in_flight=4"});
  CHECK(WaitOrKill(writer.get(), std::chrono::seconds(120)) == 1);
  CHECK_FALSE(fs::exists(store + "/manifest.json"));
  // Whatever was stored before the refusal is one scene's own sample, byte for byte.
  const store::StoreReader scene_a(fixture.reference_store), scene_b(out.File("twin_reference"));
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(store + "/pending", error)) {
    if (entry.path().extension() != ".tar") continue;
    const std::string key = entry.path().stem().string();
    INFO(key);
    std::map<std::string, std::string> members;
    for (const auto& [member, bytes] : ReadTar(entry.path().string())) members[member] = bytes;
    CHECK((members == scene_a.Load(key).members || members == scene_b.Load(key).members));
  }
}

TEST_CASE("store_writer on a store another writer holds exits 1 with the holder, at once",
          "[dds]") {
  IsolateDds("locked_store");
  TempDir out;
  const std::string store = out.File("store");
  const FileLock holder(store + ".lock", "store " + store);  // this process is the other writer
  auto writer = testing::StartComponent("store_writer", {"store_dir=" + store});
  CHECK(WaitOrKill(writer.get(), std::chrono::seconds(20)) == 1);
  CHECK_FALSE(fs::exists(store));
}

TEST_CASE("DDS pipeline: one nbv_container process builds the same store as separate processes",
          "[dds]") {
  const PipelineFixture& fixture = PipelineScenes();
  IsolateDds("container");
  TempDir out;
  // Through a launch file's container entry, as bringup/ uses it.
  testing::WriteText(out.File("container.launch.yaml"),
                     "processes:\n"
                     "  - name: pipeline\n"
                     "    required: true\n"
                     "    container:\n"
                     "      - {node: store_writer, required: true, args: [--set, store_dir=" +
                         out.File("store") +
                         "]}\n"
                         "      - {node: mesh_oracle}\n"
                         "      - {node: candidate_generator}\n"
                         "      - {node: sensor_replay, args: [--set, \"" +
                         SceneList(fixture.scenes) + "\", --set, max_in_flight=4]}\n");
  std::string output;
  CHECK(testing::RunCommand(
            "timeout 240 " + testing::BinDir() + "/nbv_launch " + out.File("container.launch.yaml"),
            &output) == 0);
  INFO(output);
  CHECK(output.find("started pipeline") != std::string::npos);
  CHECK(output.find("started mesh_oracle") == std::string::npos);  // one process, not four
  CheckSameAsReference(out.File("store"));
}

TEST_CASE("DDS pipeline: store.blocks=vin_features gives the store nbv_label --store-blocks gives",
          "[dds][vin]") {
  const PipelineFixture& fixture = PipelineScenes();
  IsolateDds("blocks");
  TempDir out;
  std::string output;
  REQUIRE(testing::RunCommand(testing::BinDir() + "/nbv_label --scene " + fixture.scenes[0] +
                                  " --store " + out.File("reference") +
                                  " --store-blocks vin_features",
                              &output) == 0);
  auto writer = testing::StartComponent(
      "store_writer", {"store_dir=" + out.File("store"), "store.blocks=vin_features"});
  auto oracle = testing::StartComponent("mesh_oracle");
  auto candidates = testing::StartComponent("candidate_generator");
  auto replay =
      testing::StartComponent("sensor_replay", {SceneList({fixture.scenes[0]}), "max_in_flight=4"});
  CHECK(WaitOrKill(writer.get(), std::chrono::seconds(240)) == 0);
  CheckSameAsReference(out.File("store"), out.File("reference"));
  CHECK(ReadFile(out.File("store/manifest.json")).find("vin_scene_field") != std::string::npos);
}

// The scenes' object boxes travel on nbv/scene_calibration, entity labels on nbv/oracle_labels.
TEST_CASE("DDS pipeline: entity labels give the store nbv_label --store-blocks entities gives",
          "[dds][entities]") {
  const PipelineFixture& fixture = PipelineScenes();
  IsolateDds("entities");
  TempDir out;
  const std::vector<std::string> entities = {"entities.max_per_snippet=2", "entities.radius_m=10"};
  std::string output;
  REQUIRE(testing::RunCommand(testing::BinDir() + "/nbv_label --scene " + fixture.scenes[0] +
                                  " --store " + out.File("reference") +
                                  " --store-blocks entities --set " + entities[0] + " --set " +
                                  entities[1],
                              &output) == 0);
  std::vector<std::string> writer_parameters = entities;
  writer_parameters.insert(writer_parameters.end(),
                           {"store_dir=" + out.File("store"), "store.blocks=entities"});
  auto writer = testing::StartComponent("store_writer", writer_parameters);
  auto oracle = testing::StartComponent("mesh_oracle", entities);
  auto candidates = testing::StartComponent("candidate_generator", entities);
  auto replay =
      testing::StartComponent("sensor_replay", {SceneList({fixture.scenes[0]}), "max_in_flight=4"});
  CHECK(WaitOrKill(writer.get(), std::chrono::seconds(240)) == 0);
  CheckSameAsReference(out.File("store"), out.File("reference"));
  CHECK(ReadFile(out.File("store/manifest.json")).find("entity_rri") != std::string::npos);
}

TEST_CASE("DDS pipeline: workers refuse candidate sets of another labeler configuration", "[dds]") {
  const PipelineFixture& fixture = PipelineScenes();
  IsolateDds("config_mismatch");
  TempDir out;
  // The candidate generator samples with other settings than the oracle and the store.
  auto writer = testing::StartComponent("store_writer", {"store_dir=" + out.File("store")});
  auto oracle = testing::StartComponent("mesh_oracle");
  auto candidates =
      testing::StartComponent("candidate_generator", {"candidates.num_candidates=31"});
  auto replay =
      testing::StartComponent("sensor_replay", {SceneList({fixture.scenes[0]}), "max_in_flight=2"});
  ChildProcess status(
      {testing::BinDir() + "/nbv_topic", "echo", "--json", "--timeout", "10", "nbv/status"});
  int oracle_errors = 0, writer_errors = 0;
  std::string refusal, seen;
  for (std::string line; status.ReadLine(&line);) {
    seen += line + "\n";
    if (line.find('{') == std::string::npos) continue;
    const nlohmann::json sample = nlohmann::json::parse(line.substr(line.find('{')));
    const std::string name = sample.at("name").get<std::string>();
    const bool oracle = name.rfind("mesh_oracle@", 0) == 0;  // mesh_oracle@<host>:<pid>
    if (oracle) oracle_errors = sample.at("errors").get<int>();
    if (name == "store_writer") writer_errors = sample.at("errors").get<int>();
    if (oracle && oracle_errors > 0) refusal = sample.at("last_error");
  }
  INFO(seen);
  CHECK(oracle_errors > 0);
  CHECK(writer_errors > 0);
  CHECK(refusal.find("refused") != std::string::npos);
  CHECK(Pending(out.File("store")) == 0);  // nothing stored
  CHECK_FALSE(fs::exists(out.File("store/manifest.json")));
}

TEST_CASE("DDS pipeline: vin_scorer publishes one score set per snippet from a trained run",
          "[dds][vin]") {
  const PipelineFixture& fixture = PipelineScenes();
  IsolateDds("vin_scorer");
  TempDir out;
  std::string output;
  const std::string& scene = fixture.scenes[0];
  REQUIRE(testing::RunCommand(testing::BinDir() + "/nbv_label --scene " + scene + " --store " +
                                  out.File("store") + " --store-blocks vin_features",
                              &output,
                              false) == 0);
  int num_snippets = 0;  // from the per-scene summary line
  std::istringstream summary(output);
  for (std::string line; std::getline(summary, line);) {
    const nlohmann::json entry = nlohmann::json::parse(line);
    if (entry.contains("snippets") && entry.contains("scene_id"))
      num_snippets = entry.at("snippets").get<int>();
  }
  REQUIRE(testing::RunCommand(testing::BinDir() + "/nbv_vin train --epochs 1 --store " +
                                  out.File("store") + " --out " + out.File("run"),
                              &output) == 0);
  std::set<int> expected;  // every snippet of the scene gets scores, valid candidates or not
  for (int i = 0; i < num_snippets; ++i) expected.insert(i);
  REQUIRE_FALSE(expected.empty());

  auto scorer = testing::StartComponent("vin_scorer", {"model_dir=" + out.File("run")});
  auto candidates = testing::StartComponent("candidate_generator");
  auto replay = testing::StartComponent("sensor_replay", {SceneList({scene})});
  // Scores are transient-local: a subscriber that starts now still gets every snippet's scores.
  std::string echoed;
  REQUIRE(testing::RunCommand(testing::BinDir() + "/nbv_topic echo --json --timeout 120 --count " +
                                  std::to_string(expected.size()) + " nbv/vin_scores",
                              &echoed,
                              false) == 0);
  std::set<int> scored;
  std::map<int, nlohmann::json> received;
  std::istringstream lines(echoed);
  for (std::string line; std::getline(lines, line);) {
    const nlohmann::json sample = nlohmann::json::parse(line.substr(line.find('{')));
    CHECK(sample.at("scene_id") == fs::path(scene).filename().string());
    CHECK(sample.at("model_id").get<std::string>().rfind("run@", 0) == 0);
    scored.insert(sample.at("snippet_id").get<int>());
    received[sample.at("snippet_id").get<int>()] = sample;
  }
  CHECK(scored == expected);
  // The scores that crossed the wire are those VinScorer::Score gives in this process for the
  // same snippet, candidates and camera, exactly.
  for (const int index : {0, num_snippets - 1}) {
    INFO("snippet " << index);
    const testing::ReferenceScores mine = testing::ScoreInProcess(scene, out.File("run"), index);
    const nlohmann::json& wire = received.at(index);
    REQUIRE(wire.at("expected_score").size() == mine.expected_score.size());
    for (size_t c = 0; c < mine.expected_score.size(); ++c) {
      CHECK(wire.at("expected_score")[c].get<float>() == mine.expected_score[c]);
      CHECK(wire.at("expected_rri")[c].get<float>() == mine.expected_rri[c]);
    }
    CHECK(wire.at("best_index").get<int>() == mine.best_index);
  }

  // The documented example subscriber prints one next view per snippet, joined with its candidates.
  std::string views;
  REQUIRE(
      testing::RunCommand("timeout 60 " + testing::BinDir() +
                              "/next_view_listener --set count=" + std::to_string(expected.size()),
                          &views,
                          false) == 0);
  std::set<int> listed;
  std::istringstream view_lines(views);
  for (std::string line; std::getline(view_lines, line);) {
    INFO(line);
    const size_t slash = line.find('/'), colon = line.find(':');
    REQUIRE(slash != std::string::npos);
    REQUIRE(colon != std::string::npos);
    listed.insert(std::stoi(line.substr(slash + 1, colon - slash - 1)));
    const bool picked = line.find("next view = candidate") != std::string::npos;
    CHECK((picked || line.find("no valid candidate") != std::string::npos));
    if (picked)
      CHECK(line.find(" m") != std::string::npos);  // the pick's position from nbv/candidates
  }
  CHECK(listed == expected);
}

// nbv/focus while the pipeline runs: snippets come at a realtime pace, a focus set after the first
// scores turns vin_scorer to the entity model for that entity (the scores say which model and
// entity), and stopping `nbv_topic focus` clears it, so later snippets are scored by the scene
// model again.
TEST_CASE("DDS pipeline: a focus set mid-run turns vin_scorer's scores to the entity model's",
          "[dds][vin][entities]") {
  const PipelineFixture& fixture = PipelineScenes();
  IsolateDds("vin_scorer_focus");
  TempDir out;
  std::string output;
  const std::string& scene = fixture.scenes[0];
  const std::string scene_id = fs::path(scene).filename().string();
  REQUIRE(testing::RunCommand(testing::BinDir() + "/nbv_label --scene " + scene + " --store " +
                                  out.File("store") +
                                  " --store-blocks vin_features entities --set "
                                  "entities.max_per_snippet=3 --set entities.radius_m=10 --set "
                                  "store.train_fraction=1 --set store.val_fraction=0",
                              &output,
                              false) == 0);
  REQUIRE(testing::RunCommand(testing::BinDir() + "/nbv_vin train --epochs 1 --store " +
                                  out.File("store") + " --out " + out.File("entity_run") +
                                  " --set target=entity",
                              &output) == 0);
  const std::vector<aria::Entity> entities = aria::ReadEntities(scene, 1e4);
  REQUIRE_FALSE(entities.empty());
  const int64_t uid = entities.front().uid;

  // 21 snippets (stride 2 frames), one every 1.6 s of wall time.
  auto scorer =
      testing::StartComponent("vin_scorer", {"entity_model_dir=" + out.File("entity_run")});
  auto candidates = testing::StartComponent("candidate_generator");
  auto replay = testing::StartComponent(
      "sensor_replay",
      {SceneList({scene}), "pace=realtime", "speed=0.125", "snippets.stride_frames=2"});
  // Every score set as it arrives (live replay disposes the snippets, and so their scores, when it
  // ends).
  testing::ChildProcess echo(
      {testing::BinDir() + "/nbv_topic", "echo", "--json", "--timeout", "240", "nbv/vin_scores"});
  std::map<int, nlohmann::json> scores;
  int focused_seen = 0;
  std::unique_ptr<testing::ChildProcess> focus;
  for (std::string line; scores.size() < 21 && echo.ReadLine(&line);) {
    const nlohmann::json sample = nlohmann::json::parse(line.substr(line.find('{')));
    scores[sample.at("snippet_id").get<int>()] = sample;
    if (sample.at("focused").get<bool>()) ++focused_seen;
    if (scores.size() == 1 && !focus) {  // bad focuses are refused naming what is wrong
      std::string refused;
      CHECK(testing::RunCommand(
                testing::BinDir() + "/nbv_topic focus --scene " + scene_id + " --entity 999999",
                &refused) != 0);
      CHECK(refused.find("has no object 999999") != std::string::npos);
      CHECK(testing::RunCommand(
                testing::BinDir() + "/nbv_topic focus --scene nowhere --entity 1 --wait 1",
                &refused) != 0);
      CHECK(refused.find("no calibration of scene nowhere") != std::string::npos);
    }
    if (scores.size() == 2 && !focus) {
      focus = std::make_unique<testing::ChildProcess>(
          std::vector<std::string>{testing::BinDir() + "/nbv_topic",
                                   "focus",
                                   "--scene",
                                   scene_id,
                                   "--entity",
                                   std::to_string(uid)});
    }
    if (focused_seen == 2 && sample.at("focused").get<bool>()) {  // the second focused one
      focus->Kill(SIGTERM);
      CHECK(focus->Wait() == 0);
    }
  }
  REQUIRE(scores.size() == 21);
  CHECK(WaitOrKill(replay.get(), std::chrono::seconds(120)) == 0);

  // In snippet order: the scene model, then the entity model while the focus held, then the scene
  // model again.
  std::string phases;
  for (const auto& [snippet, sample] : scores) {
    INFO("snippet " << snippet << ": " << sample.dump());
    const bool focused = sample.at("focused").get<bool>();
    const std::string model = sample.at("model_id").get<std::string>();
    if (focused) {
      CHECK(model.rfind("entity_run@", 0) == 0);
      CHECK(sample.at("focus_entity_uid").get<int64_t>() == uid);
    } else {
      CHECK(model.rfind("default@", 0) == 0);
      CHECK(sample.at("focus_entity_uid").get<int64_t>() == 0);
    }
    if (phases.empty() || phases.back() != (focused ? 'F' : 'S')) phases += focused ? 'F' : 'S';
  }
  CHECK(phases == "SFS");
}

}  // namespace
}  // namespace nbv
