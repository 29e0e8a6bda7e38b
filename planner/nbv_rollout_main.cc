// SPDX-License-Identifier: Apache-2.0
// nbv_rollout: closed-loop next-best-view episodes of several policies (docs/closed_loop.md).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "aria/entities.h"
#include "aria/scene.h"
#include "mapping/point_map.h"
#include "oracle/job/label_viewer.h"
#include "oracle/oracle_parameters.h"
#include "planner/episode.h"
#include "planner/focus.h"
#include "planner/policies.h"
#include "planner/rollout_report.h"
#include "planner/rollout_viewer.h"
#include "planner/tool_parameters.h"
#include "util/atomic_file.h"
#include "util/csv_reader.h"
#include "util/errors.h"
#include "util/index_range.h"
#include "util/parameter_cli.h"
#include "util/random.h"

namespace {

using namespace nbv;

// A scene with its prepared mesh and the start snippets, all checked before any episode runs.
struct SceneTask {
  aria::AriaScene scene;
  oracle::PreparedMesh mesh;
  std::vector<aria::Snippet> starts;
  // With point pruning: per start, the device's map of the walk before it (WalkMapsBefore).
  std::vector<mapping::PointMap> walk_maps;
  // With --focus: per start, the entities to focus on (ResolveFocus).
  std::vector<std::vector<aria::Entity>> focus;
};

// Without --starts: `spread` snippets spread evenly over the scene (all of them when it has fewer).
std::vector<int> StartIndices(const std::string& starts,
                              int spread,
                              int num_snippets,
                              const std::string& dir) {
  std::vector<int> indices;
  if (starts.empty()) {
    const int count = std::min(spread, num_snippets);
    for (int i = 0; i < count; ++i) {
      const int index = count == 1 ? 0 : i * (num_snippets - 1) / (count - 1);
      if (indices.empty() || indices.back() != index) indices.push_back(index);
    }
    return indices;
  }
  const IndexRange range = ParseIndexRange(starts, "--starts");
  const int end = range.end < 0 ? num_snippets : range.end;
  if (range.first >= end || end > num_snippets) {
    throw ConfigError("--starts " + starts +
                      " is outside the snippets 0:" + std::to_string(num_snippets) + " of " + dir);
  }
  for (int i = range.first; i < end; ++i) indices.push_back(i);
  return indices;
}

std::string SafeName(std::string name) {
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  }
  return name;
}

}  // namespace

int main(int argc, char** argv) {
  planner::ToolParameters tool;
  const oracle::LabelerOptions& labeler = tool.labeler;
  const planner::EpisodeOptions& episode_options = tool.episode;
  const planner::PolicyOptions& policy_options = tool.policy;
  ParameterSet& parameters = tool.parameters;

  CLI::App app{
      "Closed-loop next-best-view episodes: from each start snippet, every policy picks a view, "
      "the simulated sensor captures it from the GT mesh, the reconstruction grows, and the "
      "policy picks again; reports accuracy, completeness, Chamfer and F-score per step."};
  std::vector<std::string> scenes;
  std::string starts, policies_text = "oracle,vin,coverage,semidense_emptiness,random", out_dir;
  int steps = 0, threads = 0;
  ParameterCli parameter_cli;
  app.add_option("--scene", scenes, "Scene directory (ASE or MPS layout); repeat for several");
  CLI::Option* starts_option = app.add_option(
      "--starts",
      starts,
      "Start snippets A:B (half-open), A: or :B (default: --spread of them over each scene)");
  int spread = 4;
  app.add_option("--spread",
                 spread,
                 "Without --starts: this many start snippets spread evenly over each scene (more "
                 "starts narrow the gaps' 95 % intervals)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000))
      ->excludes(starts_option);
  app.add_option("--steps", steps, "Steps K per episode (same as --set planner.steps=K)");
  std::string pruning;
  app.add_option(
      "--pruning",
      pruning,
      "Prune each step's candidates against the mesh or the points (mesh, points, auto; "
      "same as --set candidates.pruning=...; captures and metrics use the mesh either way)");
  app.add_option("--policies", policies_text, "Comma-separated policies")->capture_default_str();
  app.add_option(
      "--model", tool.policy.vin_run_dir, "VIN run or ensemble directory (default: committed)");
  app.add_option("--entity-model",
                 tool.policy.vin_entity_run_dir,
                 "Entity VIN run directory of vin_entity (default: committed, vin/models/entity)");
  app.add_option("--out", out_dir, "Output directory");
  app.add_option("--threads", threads, "Worker threads (num_threads and vin.num_threads)");
  std::vector<std::string> focus_specs;
  std::string focus_boxes;
  double focus_weight = 0, scene_weight = 0;
  app.add_option(
      "--focus",
      focus_specs,
      "Entities to focus on, each its own episodes (repeatable): UID, CLASS (the nearest "
      "of that class), near:N (the N nearest of different classes) or "
      "box:cx,cy,cz,sx,sy,sz[,yaw_deg[,class]] (docs/entities.md)");
  app.add_option("--focus-boxes", focus_boxes, "YAML file of boxes to focus on (docs/entities.md)");
  app.add_option("--focus-weight",
                 focus_weight,
                 "eq. 51's weight of RRI_e in the oracle's score (same as --set "
                 "entities.entity_weight=W; default 1)");
  app.add_option("--scene-weight",
                 scene_weight,
                 "eq. 51's lambda_scene (same as --set entities.scene_weight=L; default 0)");
  parameter_cli.AddTo(&app);
  CLI11_PARSE(app, argc, argv);

  try {
    parameter_cli.Apply(&parameters);
    tool.SetThreads(threads);
    if (app.count("--steps") > 0) parameters.Set("planner.steps=" + std::to_string(steps));
    if (app.count("--pruning") > 0) parameters.Set("candidates.pruning=" + pruning);
    if (app.count("--focus-weight") > 0)
      parameters.Set("entities.entity_weight=" + std::to_string(focus_weight));
    if (app.count("--scene-weight") > 0)
      parameters.Set("entities.scene_weight=" + std::to_string(scene_weight));
    if (parameter_cli.print_config) {
      std::cout << parameters.ToYaml();
      return 0;
    }
    if (scenes.empty() || out_dir.empty()) throw ConfigError("--scene and --out are required");
    tool.Check();
    if (const auto duplicates = aria::DuplicateSceneIds(scenes); !duplicates.empty())
      throw ConfigError(duplicates.begin()->second);

    // Everything that can be refused is refused before the first episode.
    std::vector<std::unique_ptr<planner::Policy>> policies;
    for (const std::string& name : SplitList(policies_text)) {
      for (const auto& policy : policies) {
        if (policy->name() == name) throw ConfigError("--policies names '" + name + "' twice");
      }
      policies.push_back(planner::MakePolicy(name, policy_options));
    }
    if (policies.empty()) throw ConfigError("--policies is empty");
    const bool focused = !focus_specs.empty() || !focus_boxes.empty();
    for (const auto& policy : policies) {
      if ((policy->name() == "entity_coverage" || policy->name() == "vin_entity") && !focused)
        throw ConfigError("--policies " + policy->name() + " needs --focus or --focus-boxes");
    }
    const std::vector<aria::Entity> user_boxes =
        focus_boxes.empty() ? std::vector<aria::Entity>{}
                            : aria::ReadEntityBoxesYaml(focus_boxes, labeler.scene.world_bound_m);
    std::vector<std::string> skipped_focus;
    std::vector<SceneTask> tasks;
    for (const std::string& dir : scenes) {
      SceneTask task;
      task.scene = aria::LoadAriaScene(dir, labeler.scene);
      if (!task.scene.mesh_path) throw ParseError(dir, "no GT mesh scene_ply_<id>.ply");
      const aria::Snippetizer snippetizer(task.scene, labeler.snippets);
      if (snippetizer.num_snippets() == 0) throw ParseError(dir, "the scene has no whole snippet");
      const std::vector<int> start_indices =
          StartIndices(starts, spread, snippetizer.num_snippets(), dir);
      for (const int index : start_indices) {
        aria::Snippet snippet = snippetizer.Make(index);
        if (snippet.points_world.empty()) {
          throw ParseError(dir,
                           "start snippet " + std::to_string(index) +
                               " has no semi-dense point to start a reconstruction from");
        }
        task.starts.push_back(std::move(snippet));
      }
      if (oracle::ResolvePruning(labeler.oracle.candidates.pruning, true) ==
          oracle::CandidatePruning::kPoints) {
        task.walk_maps =
            planner::WalkMapsBefore(snippetizer, start_indices, labeler.oracle.candidates.points);
      }
      task.mesh =
          oracle::PrepareMesh(*task.scene.mesh_path, labeler.mesh, labeler.scene.world_bound_m);
      if (focused) {
        const std::vector<aria::Entity> entities =
            aria::ReadEntities(dir, labeler.scene.world_bound_m);
        for (const aria::Snippet& start : task.starts) {
          task.focus.push_back(planner::ResolveFocus(focus_specs,
                                                     entities,
                                                     user_boxes,
                                                     start,
                                                     task.mesh.mesh,
                                                     labeler.oracle.entities.margin_m,
                                                     labeler.scene.world_bound_m,
                                                     &skipped_focus));
        }
      }
      tasks.push_back(std::move(task));
    }

    for (const std::string& line : skipped_focus) std::cerr << "[nbv_rollout] " << line << "\n";
    size_t total = 0, done = 0;
    for (const SceneTask& task : tasks) {
      for (size_t s = 0; s < task.starts.size(); ++s)
        total += (focused ? task.focus[s].size() : 1) * policies.size();
    }
    if (total == 0)
      throw ConfigError("no episode to run: no start can focus on what --focus names");
    std::filesystem::create_directories(out_dir);
    const bool terminal = isatty(STDERR_FILENO) != 0;
    const auto begin = std::chrono::steady_clock::now();
    std::vector<planner::EpisodeResult> episodes;
    std::string lines, timing_lines;
    for (const SceneTask& task : tasks) {
      const planner::EpisodeWorld world(
          task.mesh.mesh, task.scene.RgbCamera(), labeler.oracle, episode_options);
      const geometry::TriangleMesh display_mesh = oracle::DisplayMesh(task.mesh.mesh);
      for (size_t s = 0; s < task.starts.size(); ++s) {
        const aria::Snippet& start = task.starts[s];
        const mapping::PointMap* walk_map = task.walk_maps.empty() ? nullptr : &task.walk_maps[s];
        // One group of episodes per focus target (one group without a focus).
        std::vector<std::optional<planner::Focus>> targets;
        if (!focused) targets.emplace_back();
        for (const aria::Entity& entity : focused ? task.focus[s] : std::vector<aria::Entity>{}) {
          targets.emplace_back(planner::MakeFocus(entity,
                                                  task.mesh.mesh,
                                                  labeler.oracle.entities.margin_m,
                                                  episode_options.metrics,
                                                  DeriveSeed(episode_options.seed, 1)));
        }
        for (const std::optional<planner::Focus>& target : targets) {
          const planner::Focus* focus = target ? &*target : nullptr;
          std::vector<planner::EpisodeResult> of_start;
          viz::ViewerData page =
              oracle::SnippetViewerData(start, nullptr, display_mesh, world.camera());
          if (focus) page.entities.push_back(oracle::ViewerEntityOf(focus->entity));
          for (const auto& policy : policies) {
            aria::Snippet reconstruction;
            of_start.push_back(
                planner::RunEpisode(world, start, policy.get(), &reconstruction, walk_map, focus));
            page.episodes.push_back(planner::ViewerEpisodeOf(of_start.back(), reconstruction));
            lines += planner::EpisodeJsonLines(of_start.back());
            timing_lines += planner::EpisodeTimingLines(of_start.back());
            ++done;
            const double seconds =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
            std::fprintf(stderr,
                         "%s[nbv_rollout] %zu/%zu episodes (%s, start %d%s, %s), ETA %.0f s%s",
                         terminal ? "\r" : "",
                         done,
                         total,
                         start.scene_id.c_str(),
                         start.index,
                         focus ? (", focus " + planner::FocusName(focus->entity)).c_str() : "",
                         policy->name().c_str(),
                         seconds / done * (total - done),
                         terminal && done != total ? "   " : "\n");
          }
          std::string name = SafeName(start.scene_id) + "_" + std::to_string(start.index);
          if (focus) name += "_focus_" + SafeName(std::to_string(focus->entity.uid));
          planner::SavePaths(
              out_dir + "/paths_" + name + ".png", task.mesh.mesh, start.points_world, of_start);
          page.title = "rollouts from snippet " + std::to_string(start.index) + " of scene " +
                       start.scene_id +
                       (focus ? ", focus " + planner::FocusName(focus->entity) : "");
          viz::WriteViewerPage(out_dir + "/view_" + name + ".html", page, viz::ViewerPageOptions());
          episodes.insert(episodes.end(), of_start.begin(), of_start.end());
        }
      }
    }
    const double tau = episode_options.metrics.fscore_threshold_m;
    const std::vector<planner::PolicySummary> summaries =
        planner::Summarize(episodes, episode_options.steps);
    WriteFileAtomically(out_dir + "/episodes.jsonl", lines);
    WriteFileAtomically(out_dir + "/episodes.timings.jsonl", timing_lines);
    WriteFileAtomically(out_dir + "/summary.json",
                        planner::SummaryJson(summaries, episode_options.steps, tau));
    WriteFileAtomically(out_dir + "/config.yaml", parameters.ToYaml());
    planner::SaveCurves(out_dir + "/curves.png", episodes, episode_options.steps, tau);
    if (focused)
      planner::SaveCurves(
          out_dir + "/curves_focus.png", episodes, episode_options.steps, tau, true);
    std::cout << planner::SummaryMarkdown(summaries, tau);
  } catch (const std::exception& error) {
    std::cerr << "\nnbv_rollout: error: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
