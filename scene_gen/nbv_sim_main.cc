// SPDX-License-Identifier: Apache-2.0
// nbv_sim: procedural indoor scenes written in ASE format (the project's embedded data source).
#include <CLI/CLI.hpp>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "scene_gen/scene_generator.h"
#include "scene_gen/setting_ranges.h"
#include "util/parameter_cli.h"

int main(int argc, char** argv) {
  using namespace nbv::scene_gen;
  CLI::App app{
      "Generate synthetic indoor scenes in ASE format: mesh, walk-through trajectory, semi-dense "
      "SLAM points and observations, calibration, object boxes."};
  SceneGeneratorOptions options;
  nbv::ParameterSet parameters;
  RegisterParameters(&options, &parameters);
  std::string out, clutter, ranges_path;
  uint64_t seed = 0;
  int rooms = 0, count = 1, threads = 0;
  double duration = 0;
  bool depth_images = false;
  app.add_option(
      "--out", out, "Scene directory (with --count: parent directory of scenes named by seed)");
  app.add_option("--seed", seed, "Seed of the (first) scene");
  app.add_option("--rooms",
                 rooms,
                 "Rooms per scene, 1-10 (default: layout.floor_plan.num_rooms when set, else drawn "
                 "in 2-5 per seed)")
      ->check(CLI::Range(1, 10));
  app.add_option("--duration", duration, "Walk duration in seconds (same as --set walk.duration_s)")
      ->default_str(std::to_string(options.walk.duration_s));
  app.add_option("--clutter", clutter, "Small items and extra objects: low, medium (default), high")
      ->check(CLI::IsMember(ClutterLevelNames().Names()));
  app.add_flag(
      "--depth-images", depth_images, "Also write RGB-camera depth PNGs (uint16 mm along the ray)");
  app.add_option("--count", count, "Number of scenes, seeds N..N+M-1, written under --out")
      ->check(CLI::PositiveNumber);
  app.add_option("--ranges",
                 ranges_path,
                 "YAML file of parameter ranges; each scene draws its settings from them by its "
                 "seed, after every other option (e.g. scene_gen/configs/training_ranges.yaml)");
  app.add_option("--threads", threads, "Worker threads (same as --set slam.num_threads=N)")
      ->check(CLI::PositiveNumber);
  SettingRanges ranges;
  nbv::ParameterCli parameter_cli;
  parameter_cli.AddTo(&app, "generator parameters");
  CLI11_PARSE(app, argc, argv);

  try {
    parameter_cli.Apply(&parameters);
    if (duration > 0) options.walk.duration_s = duration;
    if (!clutter.empty()) ApplyClutterPreset(ClutterLevelNames().Parse(clutter), &options);
    if (depth_images) options.depth_images = true;
    if (threads > 0) options.slam.num_threads = threads;
    if (rooms > 0) options.layout.floor_plan.num_rooms = rooms;
    if (parameter_cli.print_config) {
      std::cout << parameters.ToYaml();
      return 0;
    }
    if (out.empty() || app.count("--seed") == 0) {
      throw nbv::ConfigError("--out and --seed are required");
    }
    if (!ranges_path.empty()) ranges = SettingRanges::Load(ranges_path, parameters);
  } catch (const std::exception& error) {
    std::cerr << "nbv_sim: error: " << error.what() << "\n";
    return 1;
  }
  const bool draw_rooms = rooms == 0 && !parameters.WasSet("layout.floor_plan.num_rooms");
  const SceneGeneratorOptions base = options;  // `parameters` points into `options`
  const auto start = std::chrono::steady_clock::now();
  int failures = 0;
  for (int i = 0; i < count; ++i) {
    const uint64_t scene_seed = seed + static_cast<uint64_t>(i);
    const std::string directory = count == 1 ? out : out + "/" + std::to_string(scene_seed);
    if (count > 1 && std::filesystem::exists(directory)) {
      std::cerr << "[nbv_sim] " << directory << " exists, skipped\n";
      continue;
    }
    options = base;
    if (draw_rooms) options.layout.floor_plan.num_rooms = DrawnRoomCount(scene_seed);
    nlohmann::json drawn = nlohmann::json::object();
    try {
      for (const std::string& assignment : ranges.Draw(scene_seed)) {
        parameters.Set(assignment);
        const size_t equals = assignment.find('=');
        drawn[assignment.substr(0, equals)] = assignment.substr(equals + 1);
      }
      const GeneratedScene scene = GenerateScene(options, scene_seed, directory);
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::cerr << "[nbv_sim] scene " << (i + 1) << "/" << count << " (seed " << scene_seed
                << "): " << scene.mesh_faces << " faces, " << scene.points << " points, "
                << scene.observations << " observations; " << elapsed << " s elapsed, ETA "
                << elapsed / (i + 1) * (count - i - 1) << " s\n";
      if (static_cast<int>(scene.rooms) != options.layout.floor_plan.num_rooms) {
        std::cerr << "[nbv_sim] seed " << scene_seed << ": the floor plan holds " << scene.rooms
                  << " of the " << options.layout.floor_plan.num_rooms
                  << " rooms asked (no room was wide enough to split again)\n";
      }
      std::cout << "{\"scene_id\": \"" << scene.scene_id << "\", \"directory\": \""
                << scene.directory << "\", \"faces\": " << scene.mesh_faces
                << ", \"rooms\": " << scene.rooms << ", \"objects\": " << scene.objects
                << ", \"frames\": " << scene.frames << ", \"points\": " << scene.points
                << ", \"observations\": " << scene.observations
                << ", \"drawn_settings\": " << drawn.dump() << "}" << std::endl;
    } catch (const std::exception& error) {
      std::cerr << "nbv_sim: error: seed " << scene_seed << ": " << error.what() << "\n";
      ++failures;
    }
  }
  return failures == 0 ? 0 : 1;
}
