// SPDX-License-Identifier: Apache-2.0
// End-to-end runs of nbv_rollout on a scene written to disk.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "tests/support/figure_check.h"
#include "tests/support/synthetic_scene.h"
#include "tests/support/temp_dir.h"
#include "util/atomic_file.h"

namespace nbv {
namespace {

using testing::RunCommand;
using testing::TempDir;

std::string Rollout(const std::string& arguments, int* code) {
  std::string output;
  *code = RunCommand(testing::BinDir() + "/nbv_rollout " + arguments, &output);
  return output;
}

// nbv_rollout on the small synthetic scene (mesh cache in `out`), writing out/<name>; it must
// succeed. Returns its log.
std::string RolloutOnSmallScene(const TempDir& out,
                                const std::string& arguments,
                                const std::string& name) {
  int code = 0;
  const std::string log =
      Rollout("--scene " + testing::SmallSyntheticScene() + " " + arguments +
                  " --set mesh.cache_dir=" + out.File("cache") + " --out " + out.File(name),
              &code);
  INFO(log);
  REQUIRE(code == 0);
  return log;
}

std::vector<nlohmann::json> JsonLines(const std::string& path) {
  std::ifstream stream(path);
  std::vector<nlohmann::json> lines;
  for (std::string line; std::getline(stream, line);) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

// --spread N: N starts from the first snippet to the last, each with every policy's episode, so the
// summary has the gaps' intervals (one start has none).
TEST_CASE("nbv_rollout: --spread spreads the starts over the walk and the summary has intervals",
          "[cli]") {
  TempDir out;
  RolloutOnSmallScene(out, "--spread 2 --steps 1 --policies oracle,random", "a");
  std::set<int> starts;
  for (const nlohmann::json& line : JsonLines(out.File("a/episodes.jsonl")))
    starts.insert(line["start_snippet"].get<int>());
  REQUIRE(starts.size() == 2);
  CHECK(*starts.begin() == 0);
  CHECK(*starts.rbegin() > 1);
  const nlohmann::json summary = nlohmann::json::parse(ReadFile(out.File("a/summary.json")));
  CHECK(summary["policies"][0]["gap_closed_95"] == nlohmann::json({1.0, 1.0}));
  CHECK(summary["policies"][1]["gap_closed_95"] == nlohmann::json({0.0, 0.0}));
}

TEST_CASE("nbv_rollout: episodes, summary and figures, same bytes for 1 and 2 threads", "[cli]") {
  TempDir out;
  const std::string common = "--starts 1:2 --steps 2 --policies oracle,semidense_emptiness,random";
  const std::string log = RolloutOnSmallScene(out, common + " --threads 1", "a");
  CHECK_THAT(log, Catch::Contains("| oracle | 1 |"));
  CHECK_THAT(log, Catch::Contains("3/3 episodes"));
  REQUIRE(RolloutOnSmallScene(out, common + " --threads 2", "b").size() > 0);
  CHECK(ReadFile(out.File("a/episodes.jsonl")) == ReadFile(out.File("b/episodes.jsonl")));
  CHECK(ReadFile(out.File("a/summary.json")) == ReadFile(out.File("b/summary.json")));

  const std::vector<nlohmann::json> lines = JsonLines(out.File("a/episodes.jsonl"));
  REQUIRE(lines.size() == 3 * 3);  // three policies, steps 0..2
  CHECK(lines[0]["policy"] == "oracle");
  CHECK(lines[0]["step"] == 0);
  CHECK(lines[0].count("rri") == 0);
  CHECK(lines[1]["step"] == 1);
  CHECK(lines[1]["T_world_cam"].size() == 16);
  CHECK(lines[1]["rri"].get<double>() > 0);
  CHECK(lines[1]["fscore"].get<double>() >= lines[0]["fscore"].get<double>());
  const nlohmann::json summary = nlohmann::json::parse(ReadFile(out.File("a/summary.json")));
  REQUIRE(summary["policies"].size() == 3);
  CHECK(summary["policies"][0]["gap_closed"].get<double>() == Approx(1.0));
  CHECK(summary["policies"][2]["gap_closed"].get<double>() == Approx(0.0));
  const std::string scene_id = std::filesystem::path(testing::SmallSyntheticScene()).filename();
  for (const std::string name : {"episodes.timings.jsonl", "config.yaml"})
    CHECK(std::filesystem::exists(out.File("a/" + name)));
  testing::CheckFigure(out.File("a/curves.png"));
  testing::CheckFigure(out.File("a/paths_" + scene_id + "_1.png"));
  CHECK(std::filesystem::exists(out.File("a/view_" + scene_id + "_1.html")));
  CHECK(ReadFile(out.File("a/view_" + scene_id + "_1.data.js")) ==
        ReadFile(out.File("b/view_" + scene_id + "_1.data.js")));
}

TEST_CASE("nbv_rollout --focus: episodes per entity with the focus region's metrics", "[cli]") {
  TempDir out;
  const std::string log = RolloutOnSmallScene(
      out, "--starts 2:3 --steps 2 --policies oracle,entity_coverage,random --focus near:2", "f");
  CHECK_THAT(log, Catch::Contains("6/6 episodes") && Catch::Contains("focus F-score@5cm"));
  const std::vector<nlohmann::json> lines = JsonLines(out.File("f/episodes.jsonl"));
  REQUIRE(lines.size() == 2 * 3 * 3);  // two entities, three policies, steps 0..2
  CHECK(lines[0]["focus"]["uid"] != lines[9]["focus"]["uid"]);
  CHECK(lines[0]["focus"]["chamfer"].get<double>() > 0);
  CHECK(lines[1]["focus"].count("rri") == 1);
  // The focused oracle's first step improves the entity at least as much as the others' do.
  CHECK(lines[1]["focus"]["rri"].get<double>() >= lines[4]["focus"]["rri"].get<double>());
  CHECK(lines[1]["focus"]["rri"].get<double>() >= lines[7]["focus"]["rri"].get<double>());
  const nlohmann::json summary = nlohmann::json::parse(ReadFile(out.File("f/summary.json")));
  CHECK(summary["policies"][0]["focus"]["gap_closed"].get<double>() == Approx(1.0));
  testing::CheckFigure(out.File("f/curves_focus.png"));
}

TEST_CASE("nbv_rollout: bad input fails before any work, naming what is wrong", "[cli]") {
  TempDir out;
  const std::string scene = " --scene " + testing::SmallSyntheticScene() + " --out " +
                            out.File("o") + " --set mesh.cache_dir=" + out.File("cache");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--policies oracle,greedy", "unknown policy 'greedy'"},
      {"--policies random,random", "twice"},
      {"--steps 0", "1 <= steps <= 2000"},
      {"--steps 5000", "1 <= steps <= 2000"},
      {"--starts 40:41", "outside the snippets"},
      {"--starts 2-3", "--starts '2-3'"},
      {"--spread 0", "--spread"},
      {"--spread 2 --starts 1:2", "excludes"},
      {"--policies vin --model /nonexistent/run", "/nonexistent/run"},
      {"--set planner.metrics.box=1,2", "planner.metrics.box"},
      {"--policies entity_coverage", "needs --focus"},
      {"--focus 99999", "no object 99999"},
      {"--focus near:x", "near:N"},
      {"--focus box:1,2,3", "expected cx,cy,cz"},
      {"--focus-boxes /nonexistent/boxes.yaml", "/nonexistent/boxes.yaml"},
      {"--focus bed", "no episode to run"},
  };
  for (const auto& [arguments, message] : cases) {
    INFO(arguments);
    int code = 0;
    const std::string log = Rollout(scene + " " + arguments, &code);
    CHECK(code != 0);
    CHECK_THAT(log, Catch::Contains(message));
    CHECK_FALSE(std::filesystem::exists(out.File("o")));
  }
  int code = 0;
  CHECK_THAT(Rollout("--help", &code), Catch::Contains("--policies"));
  CHECK(code == 0);
}

}  // namespace
}  // namespace nbv
