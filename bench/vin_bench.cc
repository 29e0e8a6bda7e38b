// SPDX-License-Identifier: Apache-2.0
// nbv_bench_vin: vin_scorer latency per snippet (features and network), as the component runs it:
// oracle candidates of a synthetic scene's snippets, scored by a trained run.
//
//   build/bin/nbv_bench_vin [--model RUN] [--scene DIR] [--snippets N] [--threads T]
//
// Without an existing --scene it generates the default synthetic scene (seed 3) into --scene or a
// temporary directory. Target (issue #7): at most 50 ms per snippet of 60 candidates on 2 cores.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "aria/scene.h"
#include "geometry/mesh_raycaster.h"
#include "geometry/ply_io.h"
#include "oracle/candidate_generator.h"
#include "oracle/depth_renderer.h"
#include "scene_gen/scene_generator.h"
#include "util/errors.h"
#include "vin/vin_scorer.h"

int main(int argc, char** argv) {
  using namespace nbv;
  CLI::App app{
      "Benchmark of the VIN scorer: per-snippet feature and network times over oracle candidates."};
  std::string model = vin::DefaultModelDir(), scene_dir;
  int snippets = 10, threads = 2;
  app.add_option(
         "--model", model, "Run directory (model.pt, bin_values.pt, bins.json, config.json)")
      ->capture_default_str();
  app.add_option(
      "--scene", scene_dir, "Scene directory; generated there (and kept) if it does not exist");
  app.add_option("--snippets", snippets, "Snippets to score")->capture_default_str();
  app.add_option("--threads", threads, "Torch and feature threads")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    vin::ConfigureCpuRuntime(threads);
    if (scene_dir.empty() || !std::filesystem::exists(scene_dir)) {
      if (scene_dir.empty())
        scene_dir = std::filesystem::temp_directory_path() /
                    ("nbv_bench_vin_" + std::to_string(::getpid()));
      std::cerr << "[bench] generating a synthetic scene into " << scene_dir << "\n";
      scene_gen::GenerateScene(scene_gen::SceneGeneratorOptions{}, 3, scene_dir);
    }
    const aria::AriaScene scene = aria::LoadAriaScene(scene_dir);
    const aria::Snippetizer snippetizer(scene, aria::SnippetOptions{});
    const geometry::TriangleMesh mesh = geometry::ReadPly(*scene.mesh_path);
    const geometry::MeshRaycaster raycaster(mesh);
    const geometry::CameraModel camera =
        oracle::CandidateCamera(scene.cameras.at(0), oracle::RenderOptions{});
    vin::VinScorer scorer(model);
    const int count = std::min(snippets, snippetizer.num_snippets());
    const int stride = std::max(1, snippetizer.num_snippets() / std::max(count, 1));
    std::printf("model %s, scene %s, %d snippets, %d threads\n",
                scorer.model_id().c_str(),
                scene.scene_id.c_str(),
                count,
                threads);
    std::printf("%8s %8s %8s %12s %12s %10s\n",
                "snippet",
                "points",
                "cands",
                "features_ms",
                "network_ms",
                "total_ms");
    double features = 0, network = 0, candidates = 0;
    int scored = 0;
    for (int i = 0; i < count; ++i) {
      const aria::Snippet snippet = snippetizer.Make(i * stride);
      const oracle::CandidateSet set = oracle::GenerateCandidates(snippet.last_T_world_rig(),
                                                                  snippet.occupancy_bounds,
                                                                  snippet.scene_id,
                                                                  snippet.index,
                                                                  raycaster,
                                                                  oracle::CandidateOptions{});
      std::vector<geometry::Rigid3d> poses;
      for (const int index : set.kept) poses.push_back(set.shell[index].T_world_cam);
      if (poses.empty()) continue;
      if (scored == 0)
        scorer.Score(snippet, set.T_world_reference, poses, camera);  // warm-up (allocations)
      const vin::CandidateScores scores =
          scorer.Score(snippet, set.T_world_reference, poses, camera);
      std::printf("%8d %8zu %8zu %12.1f %12.1f %10.1f\n",
                  snippet.index,
                  snippet.points_world.size(),
                  poses.size(),
                  scores.features_ms,
                  scores.network_ms,
                  scores.features_ms + scores.network_ms);
      features += scores.features_ms;
      network += scores.network_ms;
      candidates += static_cast<double>(poses.size());
      ++scored;
    }
    if (scored == 0) throw ConfigError(scene_dir + ": no snippet has kept candidates");
    std::printf(
        "mean over %d snippets (%.1f candidates): features %.1f ms + network %.1f ms = %.1f ms per "
        "snippet\n",
        scored,
        candidates / scored,
        features / scored,
        network / scored,
        (features + network) / scored);
  } catch (const std::exception& error) {
    std::cerr << "nbv_bench_vin: error: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
