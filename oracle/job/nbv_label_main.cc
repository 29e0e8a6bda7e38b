// SPDX-License-Identifier: Apache-2.0
// nbv_label: oracle RRI labels for the snippets of a scene (paper VI).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "aria/scene.h"
#include "dataset/labeled_sample.h"
#include "oracle/job/label_job.h"
#include "oracle/oracle_parameters.h"
#include "store/store_writer.h"
#include "util/errors.h"
#include "util/index_range.h"
#include "util/parameter_cli.h"
#include "util/sha256.h"

int main(int argc, char** argv) {
  using namespace nbv;
  oracle::LabelerOptions labeler;
  ParameterSet parameters;
  oracle::RegisterParameters(&labeler, &parameters);
  store::StoreOptions store_options;
  store::RegisterParameters(&store_options, &parameters);
  vin::FeatureOptions feature_options;
  vin::RegisterParameters(&feature_options, &parameters);

  CLI::App app{
      "Oracle RRI labels: sample candidate views around each snippet's last pose, render them from "
      "the GT "
      "mesh and score each by its Relative Reconstruction Improvement."};
  oracle::LabelJobOptions job;
  std::vector<std::string> scenes;
  std::string snippets, store_dir;
  bool no_finalize = false;
  ParameterCli parameter_cli;
  int threads = 0;
  app.add_option(
      "--scene", scenes, "Scene directory (ASE or MPS layout); repeat for several scenes");
  app.add_option("--mesh", job.mesh_path, "GT mesh PLY (default: scene_ply_<id>.ply in the scene)");
  app.add_option("--snippets", snippets, "Snippet range A:B (half-open), A: or :B (default: all)");
  app.add_option("--threads", threads, "Worker threads (same as --set num_threads=N)");
  app.add_option(
      "--out",
      job.out_path,
      "Output labels.jsonl (timings and config beside it); with several scenes a directory of "
      "<scene>.jsonl");
  app.add_option("--store",
                 store_dir,
                 "Write the labeled snippets into this offline store (resumes an unfinished one)");
  app.add_option("--store-blocks",
                 store_options.blocks,
                 "Optional store blocks to materialise (depths, vin_features, entities)");
  app.add_flag("--no-finalize",
               no_finalize,
               "Leave the store open for more scenes (finalise with a later run)");
  app.add_option("--dump",
                 job.dump_dir,
                 "Write per-snippet points, cropped mesh and candidates for outside tools (per "
                 "scene with several)");
  std::string dump_cloud_format = "ply";
  app.add_option("--dump-cloud-format",
                 dump_cloud_format,
                 "With --dump: points_<s> as ply or pcd (binary PCD for PCL tools)")
      ->check(CLI::IsMember(geometry::PointCloudFormatNames().Names()))
      ->capture_default_str();
  app.add_flag("--dump-depths",
               job.dump_depths,
               "With --dump: also the candidate depth maps (depth_<s>.npy)");
  app.add_option(
      "--figures", job.figures_dir, "Write diagnostic PNGs per snippet into this directory");
  parameter_cli.AddTo(&app);
  CLI11_PARSE(app, argc, argv);

  try {
    job.dump_cloud_format = geometry::PointCloudFormatNames().Parse(dump_cloud_format);
    parameter_cli.Apply(&parameters);
    if (threads > 0) parameters.Set("num_threads=" + std::to_string(threads));
    if (parameter_cli.print_config) {
      std::cout << parameters.ToYaml();
      return 0;
    }
    if (scenes.empty() || (job.out_path.empty() && store_dir.empty())) {
      throw ConfigError("--scene and at least one of --out and --store are required");
    }
    if (!snippets.empty()) {
      const IndexRange range = ParseIndexRange(snippets, "--snippets");
      job.first_snippet = range.first;
      job.end_snippet = range.end;
    }
    if (const auto duplicates = aria::DuplicateSceneIds(scenes); !duplicates.empty()) {
      throw ConfigError(duplicates.begin()->second);
    }
    const std::string config_yaml = parameters.ToYaml();
    std::string error;
    if (!labeler.Check(&error) || !feature_options.Check(&error) || !store_options.Check(&error)) {
      throw ConfigError(error);
    }
    if (std::find(store_options.blocks.begin(), store_options.blocks.end(), "entities") !=
            store_options.blocks.end() &&
        !labeler.oracle.entities.enabled()) {
      throw ConfigError(
          "--store-blocks entities needs entity labels: set entities.max_per_snippet, "
          "entities.uids or entities.classes");
    }
    for (const std::string& scene : scenes) {
      if (!std::filesystem::is_directory(scene))
        throw ParseError(scene,
                         "not a directory (a scene is a directory in ASE, MPS or ATEK-EFM layout)");
    }
    // The store is opened (created or resumed) once the first scene has loaded, so that a refused
    // input leaves no unfinished store behind.
    std::unique_ptr<store::StoreWriter> writer;
    auto open_store = [&]() -> store::StoreWriter& {
      if (!writer) writer = std::make_unique<store::StoreWriter>(store_dir, store_options);
      return *writer;
    };
    oracle::LabelSink sink;
    if (!store_dir.empty()) {
      store_options.signatures["labeler_config_sha256"] =
          oracle::LabelerConfigSignature(parameters);
      sink.begin = [&](const std::string& scene_id, const std::string& mesh_sha256) {
        open_store().CheckSceneMesh(scene_id, mesh_sha256, "scene " + scene_id + " of this run");
      };
      sink.done = [&](const std::string& scene_id, int index) {
        return open_store().Contains(store::SampleKey(scene_id, index));
      };
      sink.consume = [&](const aria::Snippet& snippet,
                         const oracle::SnippetLabels& labels,
                         const geometry::CameraModel& camera) {
        open_store().Add(
            dataset::MakeSample(snippet, labels, camera, store_options.blocks, feature_options));
      };
    }
    const bool terminal = isatty(STDERR_FILENO) != 0;
    const std::string out_base = job.out_path, figures_base = job.figures_dir,
                      dump_base = job.dump_dir;
    for (const std::string& scene : scenes) {
      job.scene_dir = scene;
      if (scenes.size() >
          1) {  // per-scene outputs: <out>/<scene>.jsonl, <figures>/<scene>/, <dump>/<scene>/
        const std::string name =
            std::filesystem::path(scene).lexically_normal().filename().string();
        if (!out_base.empty()) job.out_path = out_base + "/" + name + ".jsonl";
        if (!figures_base.empty()) job.figures_dir = figures_base + "/" + name;
        if (!dump_base.empty()) job.dump_dir = dump_base + "/" + name;
      }
      const oracle::LabelJobSummary summary = oracle::RunLabelJob(
          job,
          labeler,
          config_yaml,
          [terminal](int done, int total, double seconds) {
            // On a terminal the line is redrawn; in a log, one line per tenth of the work.
            if (!terminal && done != total && done % std::max(1, total / 10) != 0) return;
            const double rate = done / std::max(seconds, 1e-9);
            std::fprintf(stderr,
                         "%s[nbv_label] %d/%d snippets, %.2f snippets/s, ETA %.0f s%s",
                         terminal ? "\r" : "",
                         done,
                         total,
                         rate,
                         (total - done) / rate,
                         terminal && done != total ? "   " : "\n");
          },
          store_dir.empty() ? nullptr : &sink);
      std::cout << "{\"scene_id\": \"" << summary.scene_id
                << "\", \"snippets\": " << summary.snippets << ", \"valid\": " << summary.valid
                << ", \"invalid\": " << summary.invalid
                << ", \"already_stored\": " << summary.skipped
                << ", \"seconds\": " << summary.seconds << "}" << std::endl;
    }
    if (!store_dir.empty() && !no_finalize) {
      const store::FinalizeSummary done = open_store().Finalize();
      std::cout << "{\"store\": \"" << store_dir << "\", \"samples\": " << done.samples
                << ", \"shards\": " << done.shards << "}" << std::endl;
    }
  } catch (const std::exception& error) {
    std::cerr << "\nnbv_label: error: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
