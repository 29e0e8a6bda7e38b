// SPDX-License-Identifier: Apache-2.0
// nbv_sim: procedural indoor scenes written in ASE format (the project's embedded data source).
#include <CLI/CLI.hpp>
#include <chrono>
#include <filesystem>
#include <iostream>

#include "scene_gen/scene_generator.h"

int main(int argc, char** argv) {
  using namespace nbv::scene_gen;
  CLI::App app{
      "Generate synthetic indoor scenes in ASE format: mesh, walk-through trajectory, semi-dense "
      "SLAM "
      "points and observations, calibration, object boxes."};
  std::string out;
  uint64_t seed = 0;
  int rooms = 0, count = 1;
  double duration = 0;
  std::string clutter = "medium";
  bool depth_images = false;
  SceneGeneratorOptions options;
  app.add_option(
         "--out", out, "Scene directory (with --count: parent directory of scenes named by seed)")
      ->required();
  app.add_option("--seed", seed, "Seed of the (first) scene")->required();
  app.add_option("--rooms", rooms, "Rooms per scene, 1-8 (default: drawn in 2-5 per seed)")
      ->check(CLI::Range(1, 8));
  app.add_option("--duration", duration, "Walk duration in seconds")
      ->default_str(std::to_string(options.walk.duration_s));
  app.add_option("--clutter", clutter, "Amount of small items and extra objects")
      ->check(CLI::IsMember({"low", "medium", "high"}))
      ->capture_default_str();
  app.add_flag(
      "--depth-images", depth_images, "Also write RGB-camera depth PNGs (uint16 mm along the ray)");
  app.add_option("--count", count, "Number of scenes, seeds N..N+M-1, written under --out")
      ->check(CLI::PositiveNumber);
  app.add_option("--threads", options.slam.num_threads, "Worker threads")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);

  if (duration > 0) options.walk.duration_s = duration;
  options.layout.furniture.clutter = clutter == "low" ? 0.5 : clutter == "high" ? 1.6 : 1.0;
  options.depth_images = depth_images;
  const auto start = std::chrono::steady_clock::now();
  int failures = 0;
  for (int i = 0; i < count; ++i) {
    const uint64_t scene_seed = seed + static_cast<uint64_t>(i);
    const std::string directory = count == 1 ? out : out + "/" + std::to_string(scene_seed);
    if (count > 1 && std::filesystem::exists(directory)) {
      std::cerr << "[nbv_sim] " << directory << " exists, skipped\n";
      continue;
    }
    options.layout.floor_plan.num_rooms =
        rooms > 0 ? rooms : 2 + static_cast<int>(nbv::DeriveSeed(scene_seed, 7) % 4);
    try {
      const GeneratedScene scene = GenerateScene(options, scene_seed, directory);
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::cerr << "[nbv_sim] scene " << (i + 1) << "/" << count << " (seed " << scene_seed
                << "): " << scene.mesh_faces << " faces, " << scene.points << " points, "
                << scene.observations << " observations; " << elapsed << " s elapsed, ETA "
                << elapsed / (i + 1) * (count - i - 1) << " s\n";
      std::cout << "{\"scene_id\": \"" << scene.scene_id << "\", \"directory\": \""
                << scene.directory << "\", \"faces\": " << scene.mesh_faces
                << ", \"objects\": " << scene.objects << ", \"frames\": " << scene.frames
                << ", \"points\": " << scene.points << ", \"observations\": " << scene.observations
                << "}" << std::endl;
    } catch (const std::exception& error) {
      std::cerr << "nbv_sim: error: seed " << scene_seed << ": " << error.what() << "\n";
      ++failures;
    }
  }
  return failures == 0 ? 0 : 1;
}
