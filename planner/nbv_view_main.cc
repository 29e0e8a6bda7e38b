// SPDX-License-Identifier: Apache-2.0
// nbv_view: a self-contained 3D page of a snippet, its candidates, their oracle labels and VIN
// scores, and the rollouts of nbv_rollout from it (docs/viewer.md).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>

#include "aria/entities.h"
#include "aria/scene.h"
#include "oracle/job/label_viewer.h"
#include "planner/rollout_viewer.h"
#include "planner/tool_parameters.h"
#include "planner/vin_policy.h"
#include "util/errors.h"
#include "util/parameter_cli.h"

int main(int argc, char** argv) {
  using namespace nbv;
  planner::ToolParameters tool;
  const oracle::LabelerOptions& labeler_options = tool.labeler;
  ParameterSet& parameters = tool.parameters;

  CLI::App app{
      "Write a 3D page of one snippet: the scene mesh, P_t, the rig path, every candidate of the "
      "shell as a frustum coloured by oracle RRI or VIN score (rejected ones in grey), and, with "
      "--rollout, each policy's episode from this snippet with a step slider. The page opens from "
      "the file system in any browser with WebGL, without a server or network."};
  std::string scene_dir, out_path, rollout_dir;
  int snippet_index = 0, threads = 0;
  bool no_vin = false;
  viz::ViewerPageOptions page_options;
  ParameterCli parameter_cli;
  app.add_option("--scene", scene_dir, "Scene directory (ASE or MPS layout)");
  app.add_option("--snippet", snippet_index, "Snippet index")->capture_default_str();
  app.add_option("--out", out_path, "The page (.html); its data and scripts go beside it");
  app.add_option("--rollout",
                 rollout_dir,
                 "nbv_rollout output directory: show its episodes from this snippet (its "
                 "config.yaml is read first, so that the replay is the run's)");
  app.add_option(
      "--model", tool.policy.vin_run_dir, "VIN run or ensemble directory (default: committed)");
  app.add_flag("--no-vin", no_vin, "Leave the VIN scores out");
  app.add_flag("--single-file",
               page_options.single_file,
               "One .html with the data and scripts inlined (easy to send; about 1 MB larger)");
  app.add_option("--three-dir", page_options.three_dir, "libjs-three's folder")
      ->capture_default_str();
  app.add_option("--threads", threads, "Worker threads (num_threads and vin.num_threads)");
  parameter_cli.AddTo(&app);
  CLI11_PARSE(app, argc, argv);

  try {
    if (!rollout_dir.empty() && std::filesystem::exists(rollout_dir + "/config.yaml"))
      parameters.LoadYaml(rollout_dir + "/config.yaml");
    parameter_cli.Apply(&parameters);
    tool.SetThreads(threads);
    if (parameter_cli.print_config) {
      std::cout << parameters.ToYaml();
      return 0;
    }
    if (scene_dir.empty() || out_path.empty()) throw ConfigError("--scene and --out are required");
    tool.Check();
    if (std::string error; !page_options.Check(&error)) throw ConfigError(error);
    // Everything that can be refused is read before any work: the scene, the snippet, the
    // episodes.
    const aria::AriaScene scene = aria::LoadAriaScene(scene_dir, labeler_options.scene);
    if (!scene.mesh_path) throw ParseError(scene_dir, "no GT mesh scene_ply_<id>.ply");
    const aria::Snippetizer snippetizer(scene, labeler_options.snippets);
    if (snippet_index < 0 || snippet_index >= snippetizer.num_snippets()) {
      throw ConfigError("--snippet " + std::to_string(snippet_index) +
                        " is outside the snippets 0:" + std::to_string(snippetizer.num_snippets()) +
                        " of " + scene_dir);
    }
    std::vector<planner::EpisodeResult> episodes;
    if (!rollout_dir.empty()) {
      const std::string path = rollout_dir + "/episodes.jsonl";
      for (planner::EpisodeResult& episode : planner::ReadEpisodesJsonl(path)) {
        if (episode.scene_id == scene.scene_id && episode.start_snippet == snippet_index)
          episodes.push_back(std::move(episode));
      }
      if (episodes.empty()) {
        throw ParseError(path,
                         "no episode of scene " + scene.scene_id + " starts at snippet " +
                             std::to_string(snippet_index) + " (nbv_rollout --starts)");
      }
    }

    const aria::Snippet snippet = snippetizer.Make(snippet_index);
    const oracle::PreparedMesh prepared = oracle::PrepareMesh(
        *scene.mesh_path, labeler_options.mesh, labeler_options.scene.world_bound_m);
    std::cerr << "[nbv_view] labeling snippet " << snippet_index << " of scene " << scene.scene_id
              << "\n";
    const oracle::OracleLabeler labeler(
        prepared.mesh,
        scene.RgbCamera(),
        labeler_options.oracle,
        labeler_options.oracle.entities.enabled()
            ? aria::ReadEntities(scene_dir, labeler_options.scene.world_bound_m)
            : std::vector<aria::Entity>{});
    const oracle::SnippetLabels labels = labeler.Label(snippet);
    viz::ViewerData data = oracle::SnippetViewerData(
        snippet, &labels, oracle::DisplayMesh(prepared.mesh), labeler.camera());
    if (!no_vin && !labels.candidate_set.kept.empty()) {
      std::cerr << "[nbv_view] scoring " << labels.candidate_set.kept.size()
                << " candidates with the VIN\n";
      planner::AddVinScores(tool.policy, snippet, labels.candidate_set, labeler.camera(), &data);
    }
    if (!episodes.empty()) {
      const planner::EpisodeWorld world(
          prepared.mesh, scene.RgbCamera(), labeler_options.oracle, tool.episode);
      for (planner::EpisodeResult& episode : episodes) {
        std::cerr << "[nbv_view] replaying the " << episode.policy << " episode ("
                  << episode.steps.size() - 1 << " steps)\n";
        const aria::Snippet reconstruction = planner::ReplayEpisode(world, snippet, &episode);
        data.episodes.push_back(planner::ViewerEpisodeOf(episode, reconstruction));
      }
    }
    viz::WriteViewerPage(out_path, data, page_options);
    std::cout << out_path << "\n";
  } catch (const std::exception& error) {
    std::cerr << "nbv_view: error: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
