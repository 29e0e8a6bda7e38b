// SPDX-License-Identifier: Apache-2.0
// End-to-end runs of nbv_label on scenes written to disk.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/support/aria_fixtures.h"
#include "tests/support/figure_check.h"
#include "tests/support/synthetic_scene.h"
#include "tests/support/temp_dir.h"
#include "util/atomic_file.h"

namespace nbv {
namespace {

using testing::RunCommand;
using testing::TempDir;

std::vector<nlohmann::json> ReadLines(const std::string& path) {
  std::vector<nlohmann::json> lines;
  std::ifstream stream(path);
  for (std::string line; std::getline(stream, line);) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

std::string Label(const std::string& arguments, int* code) {
  std::string output;
  *code = RunCommand(testing::BinDir() + "/nbv_label " + arguments, &output);
  return output;
}

TEST_CASE("nbv_label: labels a synthetic scene, same bytes for 1 and 2 threads", "[cli]") {
  TempDir out;
  int code = 0;
  const std::string common = "--scene " + testing::SmallSyntheticScene() +
                             " --snippets 1:3 --set mesh.cache_dir=" + out.File("cache");
  std::string log = Label(common + " --threads 1 --out " + out.File("a/labels.jsonl"), &code);
  INFO(log);
  REQUIRE(code == 0);
  log = Label(common + " --threads 2 --out " + out.File("b/labels.jsonl") + " --figures " +
                  out.File("fig") + " --dump " + out.File("dump") + " --dump-depths",
              &code);
  REQUIRE(code == 0);
  CHECK(ReadFile(out.File("a/labels.jsonl")) == ReadFile(out.File("b/labels.jsonl")));
  const std::vector<nlohmann::json> lines = ReadLines(out.File("a/labels.jsonl"));
  REQUIRE(lines.size() == 2);
  CHECK(lines[0]["snippet_id"] == 1);
  CHECK(lines[0]["valid"] == true);
  CHECK(lines[0]["camera"]["width"] == 120);
  CHECK(lines[0]["candidates"].size() > 0);
  CHECK(lines[0]["candidates"][0]["T_world_cam"].size() == 16);
  CHECK(lines[0]["shell"]["draws"] == 120);
  // The mesh the labels were computed on, the same for every snippet of the scene.
  CHECK(lines[0]["mesh_sha256"].get<std::string>().size() == 64);
  CHECK(lines[1]["mesh_sha256"] == lines[0]["mesh_sha256"]);
  CHECK(ReadLines(out.File("a/labels.timings.jsonl")).size() == 2);
  CHECK(std::filesystem::exists(out.File("a/labels.config.yaml")));
  for (const char* name : {"fig/topview_000001.png",
                           "fig/depth_grid_000001.png",
                           "fig/depth_hist_000001.png",
                           "fig/rri_000001.png"})
    testing::CheckFigure(out.File(name));
  for (const char* name : {"fig/view_000001.html",
                           "fig/view_000001.data.js",
                           "fig/nbv_viewer/viewer.js",
                           "dump/points_000001.ply",
                           "dump/mesh_000001.ply",
                           "dump/candidates_000001.json",
                           "dump/depth_000002.npy"}) {
    CHECK(std::filesystem::exists(out.File(name)));
  }
  // The effective configuration reads back and reproduces the labels.
  log = Label(common + " --config " + out.File("a/labels.config.yaml") + " --out " +
                  out.File("c/labels.jsonl"),
              &code);
  REQUIRE(code == 0);
  CHECK(ReadFile(out.File("c/labels.jsonl")) == ReadFile(out.File("a/labels.jsonl")));
}

TEST_CASE("nbv_label --store: a verified store, byte-identical for 1 and 2 threads, resumable",
          "[cli]") {
  TempDir out;
  int code = 0;
  const std::string common =
      "--scene " + testing::SmallSyntheticScene() + " --set mesh.cache_dir=" + out.File("cache");
  std::string log = Label(common + " --threads 1 --store " + out.File("a"), &code);
  INFO(log);
  REQUIRE(code == 0);
  // Resumable: a first run that does not finalise, then a run that stores only what is missing.
  REQUIRE(
      Label(common + " --threads 2 --snippets 0:2 --no-finalize --store " + out.File("b"), &code)
          .find("\"valid\": 2") != std::string::npos);
  log = Label(common + " --threads 2 --store " + out.File("b"), &code);
  REQUIRE(code == 0);
  CHECK(log.find("\"already_stored\": 2") != std::string::npos);
  CHECK(ReadFile(out.File("a/manifest.json")) == ReadFile(out.File("b/manifest.json")));
  CHECK(ReadFile(out.File("a/shards/shard-000000.tar")) ==
        ReadFile(out.File("b/shards/shard-000000.tar")));
  std::string output;
  CHECK(RunCommand(testing::BinDir() + "/nbv_store verify " + out.File("a"), &output) == 0);
  CHECK(RunCommand(testing::BinDir() + "/nbv_store info " + out.File("a"), &output, false) == 0);
  const nlohmann::json info = nlohmann::json::parse(output);
  CHECK(info["samples"] == 5);
  CHECK(info["bytes_per_sample"].get<int64_t>() < 1000000);  // the minimal payload stays under 1 MB
  CHECK(RunCommand(testing::BinDir() + "/nbv_store fit-bins " + out.File("a") + " --k 15 --out " +
                       out.File("bins.json"),
                   &output) == 0);
  CHECK(nlohmann::json::parse(ReadFile(out.File("bins.json")))["edges"].size() == 14);
  CHECK(RunCommand(testing::BinDir() + "/nbv_store export " + out.File("a") +
                       " --key 5_000001 --out " + out.File("x"),
                   &output) == 0);
  CHECK(std::filesystem::exists(out.File("x/5_000001_points.ply")));
  // Stores are immutable: a rerun on the finished store finds everything stored and rewrites
  // nothing; a rerun with other store options is refused.
  const std::string manifest = ReadFile(out.File("a/manifest.json"));
  CHECK(Label(common + " --store " + out.File("a"), &code).find("\"already_stored\": 5") !=
        std::string::npos);
  CHECK(code == 0);
  CHECK(ReadFile(out.File("a/manifest.json")) == manifest);
  CHECK(Label(common + " --store " + out.File("a") + " --set store.samples_per_shard=2", &code)
            .find("immutable") != std::string::npos);
  CHECK(code == 1);
}

TEST_CASE("nbv_label: two scene directories of the same name are refused before any work",
          "[cli]") {
  TempDir dir;
  testing::WriteAseFixture(dir.File("a/3"));
  testing::WriteAseFixture(dir.File("b/3"));
  int code = 0;
  const std::string log = Label("--scene " + dir.File("a/3") + " --scene " + dir.File("b/3") +
                                    " --store " + dir.File("store"),
                                &code);
  CHECK(code == 1);
  CHECK(log.find(dir.File("b/3") + ": its scene id '3'") != std::string::npos);
  CHECK(log.find("taken by " + dir.File("a/3")) != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir.File("store/manifest.json")));
}

TEST_CASE(
    "nbv_label --store: another scene of a stored scene's id is refused, also when its keys are "
    "all stored",
    "[cli]") {
  TempDir dir;
  const std::string name = std::filesystem::path(testing::SmallSyntheticScene()).filename();
  const std::string store = dir.File("store"), cache = " --set mesh.cache_dir=" + dir.File("cache");
  int code = 0;
  std::string log = Label("--scene " + testing::SmallSyntheticScene() +
                              " --snippets 0:2 --no-finalize --store " + store + cache,
                          &code);
  INFO(log);
  REQUIRE(code == 0);
  // Another scene under the same directory name: the same scene id, another mesh.
  const std::string twin = dir.File("other/" + name);
  REQUIRE(
      RunCommand(testing::BinDir() + "/nbv_sim --out " + twin + " --seed 9 --rooms 1 --duration 5",
                 &log) == 0);
  for (const char* range : {"0:2", "2:4"}) {  // keys all stored already; keys still missing
    INFO(range);
    log = Label(
        "--scene " + twin + " --snippets " + range + " --no-finalize --store " + store + cache,
        &code);
    CHECK(code == 1);
    CHECK(log.find("scene '" + name + "'") != std::string::npos);
    CHECK(log.find("two scenes share this id") != std::string::npos);
  }
  // The store holds the first scene's two samples only, and finalises.
  log = Label(
      "--scene " + testing::SmallSyntheticScene() + " --snippets 0:2 --store " + store + cache,
      &code);
  REQUIRE(code == 0);
  REQUIRE(RunCommand(testing::BinDir() + "/nbv_store verify " + store, &log) == 0);
  REQUIRE(RunCommand(testing::BinDir() + "/nbv_store info " + store, &log) == 0);
  CHECK(nlohmann::json::parse(log.substr(log.find('{'))).at("samples") == 2);
}

TEST_CASE("nbv_label: a scene given only as mesh + trajectory + points", "[cli]") {
  TempDir dir;
  testing::FixtureOptions options;
  options.with_observations = false;
  options.with_mesh = false;
  testing::WriteAseFixture(dir.File("plain"), options);
  testing::WriteAseFixture(dir.File("meshsource"));
  int code = 0;
  const std::string log = Label("--scene " + dir.File("plain") + " --mesh " +
                                    dir.File("meshsource/scene_ply_meshsource.ply") +
                                    " --set mesh.decimate=false --out " + dir.File("labels.jsonl"),
                                &code);
  INFO(log);
  REQUIRE(code == 0);
  const std::vector<nlohmann::json> lines = ReadLines(dir.File("labels.jsonl"));
  REQUIRE(lines.size() == 3);
  for (const nlohmann::json& line : lines) {
    // Each snippet is labeled, or reported with its reason; none is dropped.
    CHECK((line["valid"] == true || !line["reason"].get<std::string>().empty()));
  }
}

TEST_CASE("nbv_label: bad input is reported with file, line or key, and leaves no output",
          "[cli]") {
  TempDir dir;
  int code = 0;
  std::string log =
      Label("--scene " + dir.File("missing") + " --out " + dir.File("l.jsonl"), &code);
  CHECK(code == 1);
  CHECK(log.find("not a directory") != std::string::npos);
  // Refused inputs leave no store behind: a file for a scene, a scene that fails to load.
  testing::WriteText(dir.File("a_file"), "not a scene\n");
  log = Label("--scene " + dir.File("a_file") + " --store " + dir.File("s1"), &code);
  CHECK(code == 1);
  CHECK(log.find(dir.File("a_file") + ": not a directory") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir.File("s1")));
  log = Label("--scene " + testing::SmallSyntheticScene() +
                  " --set scene.world_bound_m=1 --store " + dir.File("s2"),
              &code);
  CHECK(code == 1);
  CHECK(log.find("trajectory.csv:") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir.File("s2")));
  testing::WriteText(dir.File("bad.yaml"), "candidates:\n  num_candidate: 5\n");
  log = Label("--scene " + testing::SmallSyntheticScene() + " --config " + dir.File("bad.yaml") +
                  " --out " + dir.File("l.jsonl"),
              &code);
  CHECK(code == 1);
  CHECK(log.find("bad.yaml:2") != std::string::npos);
  CHECK(log.find("unknown parameter 'candidates.num_candidate'") != std::string::npos);
  log = Label("--scene " + testing::SmallSyntheticScene() +
                  " --set candidates.max_radius_m=0.1 --out " + dir.File("l.jsonl"),
              &code);
  CHECK(code == 1);
  CHECK(log.find("CandidateOptions::max_radius_m") != std::string::npos);
  log = Label(
      "--scene " + testing::SmallSyntheticScene() + " --snippets 9:x --out " + dir.File("l.jsonl"),
      &code);
  CHECK(code == 1);
  CHECK(log.find("--snippets") != std::string::npos);
  // A scene larger than the world bound the user set: refused naming the file and the parameter.
  log = Label("--scene " + testing::SmallSyntheticScene() + " --set scene.world_bound_m=1 --out " +
                  dir.File("l.jsonl"),
              &code);
  CHECK(code == 1);
  CHECK(log.find("trajectory.csv:") != std::string::npos);
  CHECK(log.find("beyond the world bound of 1 m (scene.world_bound_m)") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir.File("l.jsonl")));
  log = Label("--print-config", &code);
  CHECK(code == 0);
  CHECK(log.find("num_candidates: 60") != std::string::npos);
  CHECK(Label("--help", &code).find("--snippets") != std::string::npos);
  CHECK(code == 0);
}

}  // namespace
}  // namespace nbv
