// SPDX-License-Identifier: Apache-2.0
// nbv_bench_vin: vin_scorer latency per snippet (features and network), as the component runs it:
// oracle candidates of synthetic scenes' snippets, scored by a trained run, one scorer for all
// scenes (as a long-running vin_scorer sees them).
//
//   build/bin/nbv_bench_vin [--model RUN] [--scene DIR ...] [--snippets N] [--threads T]
//                           [--repeats R]
//
// Without --scene it generates three kinds of scene into a temporary directory, because a slow
// path that only some scenes trigger is the one users hit: the default synthetic scene (seed 3),
// the four-room scene with a short walk (seed 4, 4 rooms, 20 s) that once made the network 7x
// slower, and a scene with four times the semi-dense point density (seed 3), nearer real MPS
// density. A --scene that does not exist is generated there (default options, seed 3).
// Each snippet is scored R times: the first scoring and the fastest are printed, because on a
// shared machine other processes' time lands in single measurements. Targets: at most 50 ms per
// snippet of 60 candidates on 2 cores, 20 ms on every scene.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "aria/scene.h"
#include "geometry/mesh_raycaster.h"
#include "geometry/ply_io.h"
#include "oracle/candidate_generator.h"
#include "oracle/depth_renderer.h"
#include "scene_gen/scene_generator.h"
#include "util/errors.h"
#include "vin/net/vin_scorer.h"

namespace {

using namespace nbv;

// Sums over a scene's snippets: of the first scoring of each (what a user sees once), and of the
// fastest of its repeats (the code's own cost, without what other processes on a shared machine
// take from it).
struct SceneFigures {
  std::string scene;
  int snippets = 0;
  double points = 0, candidates = 0;
  double features_ms = 0, network_ms = 0, fastest_features_ms = 0, fastest_network_ms = 0;
};

// Scores `count` snippets spread over the scene (after one warm-up), each `repeats` times, and
// prints each.
SceneFigures BenchScene(vin::VinScorer* scorer,
                        const std::string& scene_dir,
                        int count,
                        int repeats) {
  const aria::AriaScene scene = aria::LoadAriaScene(scene_dir);
  const aria::Snippetizer snippetizer(scene, aria::SnippetOptions{});
  const geometry::TriangleMesh mesh = geometry::ReadPly(*scene.mesh_path);
  const geometry::MeshRaycaster raycaster(mesh);
  const geometry::CameraModel camera =
      oracle::CandidateCamera(scene.RgbCamera(), oracle::RenderOptions{});
  count = std::min(count, snippetizer.num_snippets());
  const int stride = std::max(1, snippetizer.num_snippets() / std::max(count, 1));
  std::printf("scene %s (%s), %d snippets\n", scene.scene_id.c_str(), scene_dir.c_str(), count);
  std::printf("%8s %8s %8s %12s %12s %10s %14s %14s\n",
              "snippet",
              "points",
              "cands",
              "features_ms",
              "network_ms",
              "total_ms",
              "fastest_feat",
              "fastest_net");
  SceneFigures figures;
  figures.scene = scene_dir;
  for (int i = 0; i < count; ++i) {
    const aria::Snippet snippet = snippetizer.Make(i * stride);
    const oracle::CandidateSet set =
        oracle::GenerateSnippetCandidates(snippet, raycaster, oracle::CandidateOptions{});
    const std::vector<geometry::Rigid3d> poses = set.KeptPoses();
    if (poses.empty()) continue;
    if (figures.snippets == 0)
      scorer->Score(snippet, set.T_world_reference, poses, camera);  // warm-up (allocations)
    const vin::CandidateScores scores =
        scorer->Score(snippet, set.T_world_reference, poses, camera);
    double fastest_features = scores.features_ms, fastest_network = scores.network_ms;
    for (int r = 1; r < repeats; ++r) {
      const vin::CandidateScores again =
          scorer->Score(snippet, set.T_world_reference, poses, camera);
      fastest_features = std::min(fastest_features, again.features_ms);
      fastest_network = std::min(fastest_network, again.network_ms);
    }
    std::printf("%8d %8zu %8zu %12.1f %12.1f %10.1f %14.1f %14.1f\n",
                snippet.index,
                snippet.points_world.size(),
                poses.size(),
                scores.features_ms,
                scores.network_ms,
                scores.features_ms + scores.network_ms,
                fastest_features,
                fastest_network);
    figures.fastest_features_ms += fastest_features;
    figures.fastest_network_ms += fastest_network;
    figures.points += static_cast<double>(snippet.points_world.size());
    figures.candidates += static_cast<double>(poses.size());
    figures.features_ms += scores.features_ms;
    figures.network_ms += scores.network_ms;
    ++figures.snippets;
  }
  if (figures.snippets == 0) throw ConfigError(scene_dir + ": no snippet has kept candidates");
  return figures;
}

// The default scenes of the bench, generated into `dir`.
std::vector<std::string> GenerateDefaultScenes(const std::string& dir) {
  std::cerr << "[bench] generating three synthetic scenes into " << dir << "\n";
  std::vector<std::string> scenes;
  for (const scene_gen::BenchmarkScene& scene : scene_gen::BenchmarkScenes()) {
    scenes.push_back(dir + "/" + scene.name);
    scene_gen::GenerateScene(scene.options, scene.seed, scenes.back());
  }
  return scenes;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace nbv;
  CLI::App app{
      "Benchmark of the VIN scorer: per-snippet feature and network times over oracle candidates."};
  std::string model = vin::DefaultModelDir();
  std::vector<std::string> scenes;
  int snippets = 10, threads = 2, repeats = 3;
  app.add_option("--model",
                 model,
                 "Run directory (model.pt, bin_values.pt, bins.json, config.json) or ensemble")
      ->capture_default_str();
  app.add_option("--scene",
                 scenes,
                 "Scene directory, repeatable (default: three generated kinds); generated there "
                 "(and kept) if it does not exist");
  app.add_option("--snippets", snippets, "Snippets to score per scene")->capture_default_str();
  app.add_option("--threads", threads, "Torch and feature threads")->capture_default_str();
  app.add_option("--repeats", repeats, "Scorings per snippet (the fastest is reported too)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  // Measure the scorer as bringup runs it: libgomp reads GOMP_SPINCOUNT only when it is loaded,
  // so the bench sets it and starts itself again (docs/vin.md, "Latency").
  if (std::getenv("GOMP_SPINCOUNT") == nullptr) {
    setenv("GOMP_SPINCOUNT", "20000", 1);
    execv("/proc/self/exe", argv);
    std::cerr << "nbv_bench_vin: could not restart with GOMP_SPINCOUNT set; measuring without\n";
  }
  try {
    vin::ConfigureCpuRuntime(threads);
    if (scenes.empty()) {
      scenes = GenerateDefaultScenes(std::filesystem::temp_directory_path() /
                                     ("nbv_bench_vin_" + std::to_string(::getpid())));
    }
    for (const std::string& dir : scenes) {
      if (!std::filesystem::exists(dir)) {
        std::cerr << "[bench] generating a synthetic scene into " << dir << "\n";
        scene_gen::GenerateScene(scene_gen::SceneGeneratorOptions{}, 3, dir);
      }
    }
    vin::FeatureOptions features;
    features.num_threads = threads;
    vin::VinScorer scorer(model, features);
    std::printf("model %s, %d threads\n", scorer.model_id().c_str(), threads);
    std::vector<SceneFigures> all;
    for (const std::string& dir : scenes)
      all.push_back(BenchScene(&scorer, dir, snippets, repeats));
    std::printf("\n%-40s %8s %8s %12s %12s %10s %14s %14s %14s\n",
                "scene (means per snippet)",
                "points",
                "cands",
                "features_ms",
                "network_ms",
                "total_ms",
                "fastest_feat",
                "fastest_net",
                "fastest_total");
    for (const SceneFigures& f : all) {
      std::printf("%-40s %8.0f %8.1f %12.1f %12.1f %10.1f %14.1f %14.1f %14.1f\n",
                  f.scene.c_str(),
                  f.points / f.snippets,
                  f.candidates / f.snippets,
                  f.features_ms / f.snippets,
                  f.network_ms / f.snippets,
                  (f.features_ms + f.network_ms) / f.snippets,
                  f.fastest_features_ms / f.snippets,
                  f.fastest_network_ms / f.snippets,
                  (f.fastest_features_ms + f.fastest_network_ms) / f.snippets);
    }
  } catch (const std::exception& error) {
    std::cerr << "nbv_bench_vin: error: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
