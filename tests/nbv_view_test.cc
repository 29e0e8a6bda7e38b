// SPDX-License-Identifier: Apache-2.0
// The browser viewer end to end: pages written by nbv_view from a scene, labels and rollouts on
// disk, opened in headless Chromium (Debian's chromium, installed by bringup/install.sh --tests)
// with its software WebGL.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "tests/support/synthetic_scene.h"
#include "tests/support/temp_dir.h"
#include "util/atomic_file.h"

namespace nbv {
namespace {

namespace fs = std::filesystem;
using testing::RunCommand;
using testing::TempDir;

int Run(const std::string& tool, const std::string& arguments, std::string* log) {
  return RunCommand(testing::BinDir() + "/" + tool + " " + arguments, log);
}

void RequireRun(const std::string& tool, const std::string& arguments) {
  std::string log;
  const int code = Run(tool, arguments, &log);
  INFO(tool + " " + arguments + "\n" + log);
  REQUIRE(code == 0);
}

// Chromium in headless mode with SwiftShader's WebGL, its own profile, and a fixed window. The
// page is loaded from the file system, as a user opens it.
std::string Chromium(const TempDir& dir, const std::string& arguments, int* code) {
  std::string output;
  *code = RunCommand(
      "timeout 120 chromium --headless --no-sandbox --use-gl=angle --use-angle=swiftshader-webgl "
      "--enable-unsafe-swiftshader --window-size=1280,800 --user-data-dir=" +
          dir.File("chromium-profile") + " " + arguments,
      &output,
      /*merge_stderr=*/false);
  return output;
}

// The page's #nbv-status JSON (viewer.js keeps it current) from a --dump-dom of the page.
nlohmann::json PageStatus(const std::string& dom) {
  const std::string open = "<pre id=\"nbv-status\" hidden=\"\">";
  const size_t begin = dom.find(open);
  REQUIRE(begin != std::string::npos);
  const size_t end = dom.find("</pre>", begin);
  REQUIRE(end != std::string::npos);
  std::string text = dom.substr(begin + open.size(), end - begin - open.size());
  for (const auto& [entity, character] : std::vector<std::pair<std::string, std::string>>{
           {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&amp;", "&"}}) {
    for (size_t at; (at = text.find(entity)) != std::string::npos;)
      text.replace(at, entity.size(), character);
  }
  return nlohmann::json::parse(text);
}

uintmax_t FolderBytes(const std::string& dir) {
  uintmax_t bytes = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) bytes += entry.file_size();
  }
  return bytes;
}

double Shown(const nlohmann::json& selected, const std::string& field) {
  REQUIRE(selected.contains(field));
  return std::stod(selected[field].get<std::string>());
}

TEST_CASE(
    "nbv_view: a snippet page with VIN scores and rollouts loads in Chromium and shows the "
    "labels' numbers",
    "[viewer][browser]") {
  TempDir out;
  const std::string scene = testing::SmallSyntheticScene();
  const std::string cache = " --set mesh.cache_dir=" + out.File("cache");
  RequireRun("nbv_label",
             "--scene " + scene + " --snippets 1:2 --out " + out.File("labels.jsonl") + cache);
  RequireRun("nbv_rollout",
             "--scene " + scene + " --starts 1:2 --steps 2 --policies oracle,random --out " +
                 out.File("rollout") + cache);
  const std::string page = out.File("page/snippet1.html");
  RequireRun(
      "nbv_view",
      "--scene " + scene + " --snippet 1 --rollout " + out.File("rollout") + " --out " + page);
  // The page, its data and the scripts it needs, nothing else and nothing from a network.
  CHECK(fs::exists(out.File("page/snippet1.data.js")));
  CHECK(fs::exists(out.File("page/nbv_viewer/three.min.js")));
  CHECK(ReadFile(page).find("http") == std::string::npos);
  const uintmax_t bytes = FolderBytes(out.File("page"));
  CHECK(bytes < 5'000'000);

  std::ifstream labels_file(out.File("labels.jsonl"));
  std::string line;
  REQUIRE(std::getline(labels_file, line));
  const nlohmann::json labels = nlohmann::json::parse(line);
  REQUIRE(labels["valid"] == true);
  const nlohmann::json& candidate = labels["candidates"][3];
  const int shell_index = candidate["shell_index"];

  int code = 0;
  const std::string dom = Chromium(
      out, "--dump-dom 'file://" + page + "#select=" + std::to_string(shell_index) + "'", &code);
  REQUIRE(code == 0);
  const nlohmann::json status = PageStatus(dom);
  INFO(status.dump(1));
  CHECK(status["ready"] == true);
  CHECK(status["errors"].empty());
  CHECK(status["kept_frusta"] == labels["candidates"].size());
  CHECK(status["kept_frusta"] == labels["shell"]["kept"]);
  CHECK(status["kept_frusta"].get<int>() + status["rejected_frusta"].get<int>() ==
        labels["shell"]["draws"]);
  CHECK(status["episodes"] == 2);
  CHECK(status["steps"] == 2);
  CHECK(status["rig_path_points"] == 2 * 3);  // steps 0..2 of each, no step backed out
  const nlohmann::json& selected = status["selected"];
  CHECK(Shown(selected, "shell_index") == shell_index);
  CHECK(selected["status"] == candidate["reason"]);
  for (const auto& [field, expected] : std::vector<std::pair<std::string, double>>{
           {"rri", candidate["rri"]},
           {"accuracy", candidate["after"]["accuracy"]},
           {"completeness", candidate["after"]["completeness"]},
           {"chamfer", candidate["after"]["chamfer"]},
           {"num_points", candidate["num_points"]},
           {"hit_ratio", candidate["hit_ratio"]},
           {"chamfer_before", labels["before"]["chamfer"]}}) {
    INFO(field);
    CHECK(Shown(selected, field) == Approx(expected).epsilon(1e-5));
  }
  CHECK(Shown(selected, "vin_expected_score") >= 0);
  CHECK(Shown(selected, "vin_expected_score") <= 1);
  // Reported, not asserted (timings are the benches' business): docs/viewer.md quotes it.
  std::printf("nbv_view page: %.2f MB, ready %d ms after navigation start\n",
              bytes / 1e6,
              status["load_ms"].get<int>());

  // A screenshot of the WebGL canvas is not blank: its pixels vary.
  Chromium(out, "--screenshot=" + out.File("shot.png") + " 'file://" + page + "'", &code);
  REQUIRE(code == 0);
  const cv::Mat shot = cv::imread(out.File("shot.png"), cv::IMREAD_GRAYSCALE);
  REQUIRE(!shot.empty());
  cv::Scalar mean, deviation;
  cv::meanStdDev(shot(cv::Rect(0, 0, shot.cols - 400, shot.rows)), mean, deviation);  // the 3D view
  CHECK(deviation[0] > 10.0);
}

TEST_CASE("nbv_view: a single-file page works alone, without its folder", "[viewer][browser]") {
  TempDir out;
  RequireRun("nbv_view",
             "--scene " + testing::SmallSyntheticScene() + " --snippet 0 --no-vin --single-file " +
                 "--set mesh.cache_dir=" + out.File("cache") + " --out " + out.File("a/one.html"));
  CHECK(!fs::exists(out.File("a/nbv_viewer")));
  fs::create_directories(out.File("b"));
  fs::rename(out.File("a/one.html"), out.File("b/one.html"));
  int code = 0;
  const nlohmann::json status =
      PageStatus(Chromium(out, "--dump-dom 'file://" + out.File("b/one.html") + "'", &code));
  REQUIRE(code == 0);
  INFO(status.dump(1));
  CHECK(status["ready"] == true);
  CHECK(status["errors"].empty());
  CHECK(status["kept_frusta"].get<int>() > 0);
  CHECK(status["episodes"] == 0);
  CHECK(status["selected"].contains("rri"));  // the oracle's best is selected by default
  CHECK(!status["selected"].contains("vin_expected_score"));
}

TEST_CASE("nbv_view: entity boxes are drawn, and one is selected by a link", "[viewer][browser]") {
  TempDir out;
  const std::string page = out.File("entities.html");
  RequireRun("nbv_view",
             "--scene " + testing::SmallSyntheticScene() +
                 " --snippet 2 --no-vin --set entities.max_per_snippet=2 --set "
                 "entities.radius_m=10 --set mesh.cache_dir=" +
                 out.File("cache") + " --out " + page);
  const std::string data = ReadFile(out.File("entities.data.js"));
  const size_t at = data.find("\"entities\":[{");
  REQUIRE(at != std::string::npos);
  // The second entity's uid, as the data lists it.
  const size_t second = data.find("\"uid\":", data.find("\"uid\":", at) + 6);
  REQUIRE(second != std::string::npos);
  const int uid = std::stoi(data.substr(second + 6));
  int code = 0;
  const nlohmann::json status = PageStatus(
      Chromium(out, "--dump-dom 'file://" + page + "#entity=" + std::to_string(uid) + "'", &code));
  REQUIRE(code == 0);
  INFO(status.dump(1));
  CHECK(status["ready"] == true);
  CHECK(status["errors"].empty());
  CHECK(status["entities"] == 2);
  CHECK(status["selected_entity"] == uid);
}

TEST_CASE("nbv_view: bad input is refused with the file, line or option named, and no page",
          "[viewer][cli]") {
  TempDir out;
  const std::string scene = testing::SmallSyntheticScene();
  const std::string common = "--scene " + scene +
                             " --no-vin --set mesh.cache_dir=" + out.File("cache") + " --out " +
                             out.File("page/p.html");
  std::string log;
  CHECK(Run("nbv_view", common + " --snippet 99", &log) != 0);
  CHECK_THAT(log, Catch::Contains("--snippet 99 is outside the snippets"));

  RequireRun("nbv_rollout",
             "--scene " + scene + " --starts 0:1 --steps 2 --policies random --out " +
                 out.File("rollout") + " --set mesh.cache_dir=" + out.File("cache"));
  CHECK(Run("nbv_view", common + " --snippet 2 --rollout " + out.File("rollout"), &log) != 0);
  CHECK_THAT(log, Catch::Contains("episodes.jsonl: no episode of scene"));
  // The run's config is read from the rollout folder; another capture mode replays other points.
  CHECK(Run("nbv_view",
            common + " --snippet 0 --rollout " + out.File("rollout") +
                " --set planner.capture.mode=semidense",
            &log) != 0);
  CHECK_THAT(log, Catch::Contains("replaying random from snippet 0"));

  std::string episodes = ReadFile(out.File("rollout/episodes.jsonl"));
  const size_t second_line = episodes.find('\n') + 1;
  const size_t at = episodes.find("\"chamfer\":", second_line);
  episodes.replace(at, std::string("\"chamfer\":").size(), "\"chamfer\":\"x\",\"_\":");
  WriteFileAtomically(out.File("rollout/episodes.jsonl"), episodes);
  CHECK(Run("nbv_view", common + " --snippet 0 --rollout " + out.File("rollout"), &log) != 0);
  CHECK_THAT(log, Catch::Contains("episodes.jsonl:2: chamfer: not a finite number"));
  CHECK(!fs::exists(out.File("page/p.html")));
}

}  // namespace
}  // namespace nbv
