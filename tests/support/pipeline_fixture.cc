// SPDX-License-Identifier: Apache-2.0
#include "tests/support/pipeline_fixture.h"

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "scene_gen/scene_generator.h"
#include "store/store_verify.h"
#include "tests/support/child_process.h"
#include "tests/support/synthetic_scene.h"
#include "util/atomic_file.h"

namespace nbv::testing {

namespace fs = std::filesystem;

const PipelineFixture& PipelineScenes() {
  static PipelineFixture f;
  static const bool ready = [] {
    setenv("NBV_CACHE_DIR", f.dir.File("cache").c_str(), 1);
    f.scenes.push_back(SmallSyntheticScene());
    scene_gen::SceneGeneratorOptions options;
    options.layout.floor_plan.num_rooms = 2;
    options.walk.duration_s = 5.0;
    scene_gen::GenerateScene(options, 6, f.dir.File("6"));
    f.scenes.push_back(f.dir.File("6"));
    f.reference_store = f.dir.File("reference");
    std::string output;
    const int code = RunCommand(BinDir() + "/nbv_label --scene " + f.scenes[0] + " --scene " +
                                    f.scenes[1] + " --store " + f.reference_store,
                                &output);
    if (code != 0) throw std::runtime_error("reference labeling failed: " + output);
    return true;
  }();
  (void)ready;
  return f;
}

std::string SceneList(const std::vector<std::string>& scenes) {
  std::string list;
  for (const std::string& scene : scenes) list += (list.empty() ? "" : ",") + scene;
  return "scene_dirs=" + list;
}

size_t Pending(const std::string& store) {
  size_t count = 0;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(store + "/pending", error))
    count += entry.path().extension() == ".tar" ? 1 : 0;
  return count;
}

bool WaitForPending(const std::string& store, size_t count) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (Pending(store) < count) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

void CheckSameAsReference(const std::string& store, const std::string& reference) {
  REQUIRE(fs::exists(store + "/manifest.json"));
  CHECK(ReadFile(store + "/manifest.json") == ReadFile(reference + "/manifest.json"));
  CHECK(ReadFile(store + "/index.jsonl") == ReadFile(reference + "/index.jsonl"));
  for (const auto& entry : fs::directory_iterator(reference + "/shards")) {
    CHECK(ReadFile(entry.path().string()) ==
          ReadFile(store + "/shards/" + entry.path().filename().string()));
  }
  CHECK(store::VerifyStore(store).empty());
}

}  // namespace nbv::testing
