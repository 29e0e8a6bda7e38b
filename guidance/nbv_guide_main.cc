// SPDX-License-Identifier: Apache-2.0
// nbv_guide: next-view guidance for a recording, mesh-free, in one process (docs/guidance.md).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "guidance/guidance_eval.h"
#include "guidance/guide.h"
#include "util/atomic_file.h"
#include "util/errors.h"
#include "util/index_range.h"
#include "util/parameter_cli.h"
#include "vin/net/vin_model.h"

namespace {

// nbv_guide eval: every scene graded, then the totals per kind and overall.
int RunEval(const std::vector<std::string>& scenes,
            std::vector<std::string> kinds,
            const std::string& out_path,
            const nbv::guidance::GuideOptions& options) {
  using nbv::guidance::GuidanceEval;
  if (kinds.empty()) kinds.assign(scenes.size(), "all");
  if (kinds.size() != scenes.size())
    throw nbv::ConfigError("--kind is given " + std::to_string(kinds.size()) + " times for " +
                           std::to_string(scenes.size()) + " scenes: once per scene, or never");
  std::map<std::string, GuidanceEval> totals;
  std::string lines;
  const auto add = [](GuidanceEval* total, const GuidanceEval& e) {
    total->snippets += e.snippets;
    total->mesh_unsafe += e.mesh_unsafe;
    total->mesh_unsafe_rejected_by_points += e.mesh_unsafe_rejected_by_points;
    total->mesh_kept += e.mesh_kept;
    total->mesh_kept_kept_by_points += e.mesh_kept_kept_by_points;
    total->picks += e.picks;
    total->unsafe_picks += e.unsafe_picks;
    total->no_recommendation += e.no_recommendation;
    total->points_ratio_sum += e.points_ratio_sum;
    total->mesh_ratio_sum += e.mesh_ratio_sum;
    total->seconds += e.seconds;
    for (size_t r = 0; r < e.mesh_kept_rejected_by.size(); ++r) {
      total->mesh_kept_rejected_by[r] += e.mesh_kept_rejected_by[r];
      total->mesh_pick_rejected_by[r] += e.mesh_pick_rejected_by[r];
    }
  };
  // Only the reasons that occur, by name.
  const auto by_reason = [](const GuidanceEval::ReasonCounts& counts) {
    nlohmann::json out = nlohmann::json::object();
    for (size_t r = 0; r < counts.size(); ++r)
      if (counts[r] > 0)
        out[nbv::oracle::ToString(static_cast<nbv::oracle::RejectionReason>(r))] = counts[r];
    return out;
  };
  const auto share = [](double part, double whole) { return whole > 0 ? part / whole : 0.0; };
  const auto json = [&](const std::string& name, const GuidanceEval& e) {
    return nlohmann::json{
        {"scene", name},
        {"kind", e.kind},
        {"snippets", e.snippets},
        {"mesh_unsafe", e.mesh_unsafe},
        {"unsafe_rejected_by_points", share(e.mesh_unsafe_rejected_by_points, e.mesh_unsafe)},
        {"mesh_kept", e.mesh_kept},
        {"kept_by_points", share(e.mesh_kept_kept_by_points, e.mesh_kept)},
        {"mesh_kept_rejected_by", by_reason(e.mesh_kept_rejected_by)},
        {"picks", e.picks},
        {"points_pick_rri_over_best", share(e.points_ratio_sum, e.picks)},
        {"mesh_pick_rri_over_best", share(e.mesh_ratio_sum, e.picks)},
        {"mesh_pick_rejected_by", by_reason(e.mesh_pick_rejected_by)},
        {"unsafe_pick_share", share(e.unsafe_picks, e.picks)},
        {"no_recommendation", e.no_recommendation},
        {"seconds", e.seconds}};
  };
  for (size_t i = 0; i < scenes.size(); ++i) {
    const GuidanceEval e = nbv::guidance::EvaluateGuidance(scenes[i], kinds[i], options);
    const std::string line = json(e.scene_id, e).dump();
    std::cout << line << std::endl;
    lines += line + "\n";
    GuidanceEval& total = totals[kinds[i]];
    total.kind = kinds[i];
    add(&total, e);
    GuidanceEval& all = totals["(all)"];
    all.kind = "(all)";
    add(&all, e);
    std::fprintf(stderr,
                 "[nbv_guide eval] %zu/%zu %s (%s): %.0f s\n",
                 i + 1,
                 scenes.size(),
                 e.scene_id.c_str(),
                 kinds[i].c_str(),
                 e.seconds);
  }
  std::printf(
      "\n| kind | snippets | mesh-unsafe draws rejected from the points | mesh-kept draws "
      "kept | mesh-free pick RRI / best | mesh-pruned pick RRI / best | unsafe "
      "mesh-free picks |\n|---|---|---|---|---|---|---|\n");
  for (const auto& [kind, t] : totals) {
    std::printf("| %s | %d | %.3f (%d) | %.3f (%d) | %.3f | %.3f | %.4f (%d of %d) |\n",
                kind.c_str(),
                t.snippets,
                share(t.mesh_unsafe_rejected_by_points, t.mesh_unsafe),
                t.mesh_unsafe,
                share(t.mesh_kept_kept_by_points, t.mesh_kept),
                t.mesh_kept,
                share(t.points_ratio_sum, t.picks),
                share(t.mesh_ratio_sum, t.picks),
                share(t.unsafe_picks, t.picks),
                t.unsafe_picks,
                t.picks);
  }
  const GuidanceEval& all = totals.at("(all)");
  std::printf(
      "\nThe point rules that reject mesh-kept draws: %s\n"
      "and the mesh-pruned pipeline's picks: %s\n",
      by_reason(all.mesh_kept_rejected_by).dump().c_str(),
      by_reason(all.mesh_pick_rejected_by).dump().c_str());
  if (!out_path.empty()) nbv::WriteFileAtomically(out_path, lines);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace nbv;
  guidance::GuideOptions options;
  ParameterSet parameters;
  guidance::RegisterParameters(&options, &parameters);

  CLI::App app{
      "Next-view guidance from the points alone: for every snippet of a recording (ASE, MPS or "
      "ATEK layout, no mesh needed), prune candidate views against the device's own point map, "
      "score them with the VIN and say where to look next, one line per update."};
  std::string scene_dir, mesh_path, snippets, save_map;
  bool realtime = false, json = false;
  double speed = 1.0;
  int stride = 0;
  ParameterCli parameter_cli;
  app.add_option("--scene", scene_dir, "Recording directory (ASE, MPS or ATEK layout)");
  app.add_option("--mesh",
                 mesh_path,
                 "GT mesh PLY: prune against it instead of the points (candidates.pruning=auto)");
  app.add_option(
      "--model", options.model_dir, "VIN run or ensemble directory (default: the committed model)");
  app.add_flag("--realtime", realtime, "Emit each update when its last frame's time has come");
  app.add_option("--speed", speed, "With --realtime: replay speed factor")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--stride",
                 stride,
                 "Frames between updates (same as --set snippets.stride_frames=K; 1 = 10 Hz)");
  app.add_option("--snippets", snippets, "Updates A:B (half-open), A: or :B (default: all)");
  app.add_flag("--json", json, "One JSON object per update with every field of nbv/next_view");
  app.add_option("--save-map", save_map, "Write the point map at the end as an OctoMap .bt file");
  parameter_cli.AddTo(&app);
  CLI::App* eval = app.add_subcommand(
      "eval",
      "Grade mesh-free guidance with the GT mesh on scenes that have one: pruning agreement with "
      "the mesh rules and the oracle RRI of the picks (docs/guidance.md); one JSON line per scene, "
      "then a table");
  std::vector<std::string> eval_scenes, eval_kinds;
  std::string eval_out;
  eval->add_option("--scene", eval_scenes, "Scene with a GT mesh (repeat)")->required();
  eval->add_option("--kind", eval_kinds, "Kind of each scene, for the table (repeat, same count)");
  eval->add_option("--out", eval_out, "Also write the JSON lines to this file");
  parameter_cli.AddTo(eval);
  CLI11_PARSE(app, argc, argv);

  try {
    parameter_cli.Apply(&parameters);
    if (stride > 0) parameters.Set("snippets.stride_frames=" + std::to_string(stride));
    if (parameter_cli.print_config) {
      std::cout << parameters.ToYaml();
      return 0;
    }
    vin::ConfigureCpuRuntime(options.features.num_threads);
    if (*eval) return RunEval(eval_scenes, eval_kinds, eval_out, options);
    if (scene_dir.empty()) throw ConfigError("--scene is required (or the eval subcommand)");
    guidance::Guide guide(scene_dir, mesh_path, options);
    IndexRange range;
    if (!snippets.empty()) range = ParseIndexRange(snippets, "--snippets");
    const int end =
        range.end < 0 ? guide.num_snippets() : std::min(range.end, guide.num_snippets());
    std::fprintf(stderr,
                 "[nbv_guide] %s: %d updates, pruning against the %s, model %s\n",
                 guide.scene().scene_id.c_str(),
                 std::max(0, end - range.first),
                 guide.pruning() == oracle::CandidatePruning::kMesh ? "mesh" : "points",
                 guide.model_id().c_str());
    const auto wall_start = std::chrono::steady_clock::now();
    // The map of what came before the range: its snippets are mapped, not scored.
    for (int i = 0; i < range.first && i < end; ++i) guide.Skip(guide.MakeSnippet(i));
    for (int i = range.first; i < end; ++i) {
      const aria::Snippet snippet = guide.MakeSnippet(i);
      if (realtime) {
        const double due_s = (snippet.timestamps_us.back() - guide.start_us()) * 1e-6 / speed;
        std::this_thread::sleep_until(wall_start + std::chrono::duration<double>(due_s));
      }
      const auto update_start = std::chrono::steady_clock::now();
      guidance::Recommendation r = guide.Update(snippet);
      r.latency_ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - update_start)
              .count();
      std::cout << (json ? guidance::RecommendationJson(r, true)
                         : guidance::InstructionLine(r, guide.start_us()))
                << std::endl;
    }
    if (!save_map.empty()) {
      guide.map().Save(save_map);
      std::fprintf(
          stderr,
          "[nbv_guide] map: %zu leaves, %zu points in the window, %.1f MB, written to %s\n",
          guide.map().num_leaves(),
          guide.map().num_window_points(),
          guide.map().memory_bytes() / 1e6,
          save_map.c_str());
    }
  } catch (const std::exception& error) {
    std::cerr << "nbv_guide: error: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
