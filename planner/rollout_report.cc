// SPDX-License-Identifier: Apache-2.0
#include "planner/rollout_report.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>

#include "util/random.h"
#include "util/statistics.h"
#include "viz/charts.h"
#include "viz/top_view.h"

namespace nbv::planner {
namespace {

// The state after step k, carried forward past an early end.
const StepRecord& StepAt(const EpisodeResult& episode, int k) {
  return episode.steps[std::min<size_t>(static_cast<size_t>(k), episode.steps.size() - 1)];
}

std::vector<std::string> PolicyOrder(const std::vector<EpisodeResult>& episodes) {
  std::vector<std::string> order;
  for (const EpisodeResult& e : episodes) {
    if (std::find(order.begin(), order.end(), e.policy) == order.end()) order.push_back(e.policy);
  }
  return order;
}

// 4 x 4 row-major, as labels.jsonl writes poses.
nlohmann::json PoseJson(const geometry::Rigid3d& pose) {
  return nlohmann::json(pose.ToRowMajor4x4());
}

// Per policy and step, over episodes: the mean of a metric, and the band between its 25th and 75th
// percentiles (values the metric takes, so the band stays inside the metric's range, as mean +- std
// did not: a Chamfer band below zero).
struct Curve {
  std::vector<double> mean, low, high;
};
template <typename Metric>
std::map<std::string, Curve> Curves(const std::vector<EpisodeResult>& episodes,
                                    int steps,
                                    const Metric& metric) {
  std::map<std::string, Curve> curves;
  for (const std::string& policy : PolicyOrder(episodes)) {
    Curve& curve = curves[policy];
    for (int k = 0; k <= steps; ++k) {
      std::vector<double> values;
      for (const EpisodeResult& e : episodes) {
        if (e.policy == policy) values.push_back(metric(StepAt(e, k)));
      }
      double sum = 0;
      for (const double v : values) sum += v;
      std::sort(values.begin(), values.end());
      curve.mean.push_back(sum / static_cast<double>(values.size()));
      curve.low.push_back(QuantileOfSorted(values, 0.25));
      curve.high.push_back(QuantileOfSorted(values, 0.75));
    }
  }
  return curves;
}

// (CD_random - CD) / (CD_random - CD_oracle); nullopt when the baselines end equal.
std::optional<double> ChamferGapClosed(double random, double oracle, double policy) {
  const double gap = random - oracle;
  if (!(std::abs(gap) > 1e-12 * std::max(1e-12, random))) return std::nullopt;
  return (random - policy) / gap;
}

// (F - F_random) / (F_oracle - F_random); below a thousandth of F-score the two baselines end
// level and the ratio is noise.
std::optional<double> FscoreGapClosed(double random, double oracle, double policy) {
  constexpr double kMinFscoreGap = 1e-3;
  const double gap = oracle - random;
  if (!(std::abs(gap) >= kMinFscoreGap)) return std::nullopt;
  return (policy - random) / gap;
}

// The 95 % intervals of the gaps closed (PolicySummary::gap_closed_95): every policy's episodes
// of one start (scene, start snippet, focus) form one unit, kResamples resamples of the units
// with replacement give each policy's final means and their gaps closed, and the interval lies
// between the 2.5th and 97.5th percentiles. Left unset unless every policy has exactly one
// episode of every unit and there are two units at least.
void AddBootstrapIntervals(const std::vector<EpisodeResult>& episodes,
                           int steps,
                           std::vector<PolicySummary>* summaries) {
  constexpr int kResamples = 2000;
  constexpr uint64_t kSeed = 0x6761705f636c6f73ull;  // fixed: summary.json stays deterministic
  std::map<std::string, size_t> units;
  std::map<std::string, size_t> policies;
  for (size_t p = 0; p < summaries->size(); ++p) policies[(*summaries)[p].policy] = p;
  const auto unit_of = [](const EpisodeResult& e) {
    return e.scene_id + "\n" + std::to_string(e.start_snippet) + "\n" +
           (e.focus ? std::to_string(e.focus->uid) + "\n" + e.focus->class_name : "");
  };
  for (const EpisodeResult& e : episodes) units.emplace(unit_of(e), units.size());
  if (units.size() < 2) return;
  // finals[p][u]: policy p's final Chamfer and F-score at unit u.
  std::vector<std::vector<std::optional<std::array<double, 2>>>> finals(
      summaries->size(), std::vector<std::optional<std::array<double, 2>>>(units.size()));
  for (const EpisodeResult& e : episodes) {
    std::optional<std::array<double, 2>>& slot =
        finals[policies.at(e.policy)][units.at(unit_of(e))];
    if (slot) return;  // two episodes of one policy and start: no pairing
    const StepRecord& last = StepAt(e, steps);
    slot = std::array<double, 2>{last.metrics.chamfer, last.metrics.fscore};
  }
  for (const auto& row : finals) {
    for (const auto& slot : row) {
      if (!slot) return;
    }
  }
  const size_t random = policies.at("random"), oracle = policies.at("oracle");
  std::vector<std::vector<double>> chamfer_gaps(summaries->size()), fscore_gaps(summaries->size());
  Rng rng(kSeed);
  std::vector<size_t> sample(units.size());
  for (int r = 0; r < kResamples; ++r) {
    for (size_t& u : sample) u = rng.UniformInt(units.size());
    std::vector<std::array<double, 2>> mean(summaries->size(), {0.0, 0.0});
    for (size_t p = 0; p < summaries->size(); ++p) {
      for (const size_t u : sample) {
        mean[p][0] += (*finals[p][u])[0] / static_cast<double>(sample.size());
        mean[p][1] += (*finals[p][u])[1] / static_cast<double>(sample.size());
      }
    }
    for (size_t p = 0; p < summaries->size(); ++p) {
      if (const auto g = ChamferGapClosed(mean[random][0], mean[oracle][0], mean[p][0]))
        chamfer_gaps[p].push_back(*g);
      if (const auto g = FscoreGapClosed(mean[random][1], mean[oracle][1], mean[p][1]))
        fscore_gaps[p].push_back(*g);
    }
  }
  const auto interval = [](std::vector<double> values) -> std::optional<std::array<double, 2>> {
    // Resamples whose baselines ended level have no gap; an interval of the rest would be biased
    // when they are many.
    if (values.size() < static_cast<size_t>(kResamples) * 9 / 10) return std::nullopt;
    std::sort(values.begin(), values.end());
    return std::array<double, 2>{QuantileOfSorted(values, 0.025), QuantileOfSorted(values, 0.975)};
  };
  for (size_t p = 0; p < summaries->size(); ++p) {
    (*summaries)[p].gap_closed_95 = interval(chamfer_gaps[p]);
    (*summaries)[p].fscore_gap_closed_95 = interval(fscore_gaps[p]);
  }
}

}  // namespace

std::vector<PolicySummary> Summarize(const std::vector<EpisodeResult>& episodes, int steps) {
  std::vector<PolicySummary> summaries;
  for (const std::string& policy : PolicyOrder(episodes)) {
    PolicySummary s;
    s.policy = policy;
    int decisions = 0;
    for (const EpisodeResult& e : episodes) {
      if (e.policy != policy) continue;
      ++s.episodes;
      const StepRecord& last = StepAt(e, steps);
      s.final_chamfer += last.metrics.chamfer;
      s.final_fscore += last.metrics.fscore;
      s.final_path_length_m += last.path_length_m;
      for (const StepRecord& step : e.steps) {
        s.unsafe_steps += !step.mesh_rejection.empty();
        s.backed_out_steps += step.retraced_poses > 0;
      }
      double area = 0;
      for (int k = 0; k < steps; ++k)
        area += 0.5 * (StepAt(e, k).metrics.fscore + StepAt(e, k + 1).metrics.fscore);
      s.fscore_auc += area / steps;
      for (size_t k = 1; k < e.steps.size(); ++k, ++decisions) {
        s.mean_decision_ms += e.steps[k].decision_ms;
        s.mean_episode_s += e.steps[k].step_ms / 1000.0;
      }
    }
    s.final_chamfer /= s.episodes;
    s.final_fscore /= s.episodes;
    s.final_path_length_m /= s.episodes;
    s.fscore_auc /= s.episodes;
    s.mean_episode_s /= s.episodes;
    s.mean_decision_ms = decisions > 0 ? s.mean_decision_ms / decisions : 0.0;
    s.steps_taken = decisions;
    int focused = 0;
    double chamfer = 0, fscore = 0, auc = 0;
    for (const EpisodeResult& e : episodes) {
      if (e.policy != policy || !e.focus) continue;
      ++focused;
      chamfer += StepAt(e, steps).focus_metrics->chamfer;
      fscore += StepAt(e, steps).focus_metrics->fscore;
      double area = 0;
      for (int k = 0; k < steps; ++k)
        area += 0.5 * (StepAt(e, k).focus_metrics->fscore + StepAt(e, k + 1).focus_metrics->fscore);
      auc += area / steps;
    }
    if (focused > 0) {
      s.focus_final_chamfer = chamfer / focused;
      s.focus_final_fscore = fscore / focused;
      s.focus_fscore_auc = auc / focused;
    }
    summaries.push_back(s);
  }
  const auto find = [&](const std::string& name) -> const PolicySummary* {
    for (const PolicySummary& s : summaries) {
      if (s.policy == name) return &s;
    }
    return nullptr;
  };
  const PolicySummary *random = find("random"), *oracle = find("oracle");
  if (random != nullptr && oracle != nullptr) {
    for (PolicySummary& s : summaries) {
      s.gap_closed =
          ChamferGapClosed(random->final_chamfer, oracle->final_chamfer, s.final_chamfer);
      s.fscore_gap_closed =
          FscoreGapClosed(random->final_fscore, oracle->final_fscore, s.final_fscore);
    }
    if (random->focus_final_chamfer && oracle->focus_final_chamfer) {
      for (PolicySummary& s : summaries) {
        if (s.focus_final_chamfer)
          s.focus_gap_closed = ChamferGapClosed(
              *random->focus_final_chamfer, *oracle->focus_final_chamfer, *s.focus_final_chamfer);
      }
    }
    AddBootstrapIntervals(episodes, steps, &summaries);
  }
  return summaries;
}

std::string EpisodeJsonLines(const EpisodeResult& episode) {
  std::string lines;
  for (size_t i = 0; i < episode.steps.size(); ++i) {
    const StepRecord& s = episode.steps[i];
    nlohmann::json line = {{"scene_id", episode.scene_id},
                           {"start_snippet", episode.start_snippet},
                           {"policy", episode.policy},
                           {"step", s.step}};
    if (s.step > 0) {
      line["candidates"] = s.candidates;
      line["chosen_index"] = s.chosen_index;
      line["chosen_shell_index"] = s.shell_index;
      line["T_world_cam"] = PoseJson(s.T_world_cam);
      line["rri"] = s.rri;
      line["mesh_rejection"] = s.mesh_rejection;
      if (s.retraced_poses > 0) line["retraced_poses"] = s.retraced_poses;
    }
    line["T_world_rig"] = PoseJson(s.T_world_rig);
    line["added_points"] = s.added_points;
    line["reconstruction_points"] = s.reconstruction_points;
    line["points_in_region"] = s.metrics.num_points;
    line["accuracy"] = s.metrics.accuracy;
    line["completeness"] = s.metrics.completeness;
    line["chamfer"] = s.metrics.chamfer;
    line["precision"] = s.metrics.precision;
    line["recall"] = s.metrics.recall;
    line["fscore"] = s.metrics.fscore;
    line["path_length_m"] = s.path_length_m;
    if (episode.focus) {
      const ReconstructionMetrics& f = *s.focus_metrics;
      line["focus"] = {{"uid", episode.focus->uid},
                       {"class", episode.focus->class_name},
                       {"points_in_region", f.num_points},
                       {"accuracy", f.accuracy},
                       {"completeness", f.completeness},
                       {"chamfer", f.chamfer},
                       {"precision", f.precision},
                       {"recall", f.recall},
                       {"fscore", f.fscore}};
      if (s.step > 0) line["focus"]["rri"] = s.focus_rri;
    }
    if (i + 1 == episode.steps.size() && !episode.ended_early.empty()) {
      line["ended_early"] = episode.ended_early;
      if (!episode.ended_early_rejections.empty())
        line["ended_early_rejections"] = episode.ended_early_rejections;
    }
    lines += line.dump() + "\n";
  }
  return lines;
}

std::string EpisodeTimingLines(const EpisodeResult& episode) {
  std::string lines;
  for (size_t i = 1; i < episode.steps.size(); ++i) {
    lines += nlohmann::json{{"scene_id", episode.scene_id},
                            {"start_snippet", episode.start_snippet},
                            {"policy", episode.policy},
                            {"step", episode.steps[i].step},
                            {"decision_ms", episode.steps[i].decision_ms},
                            {"step_ms", episode.steps[i].step_ms}}
                 .dump() +
             "\n";
  }
  return lines;
}

std::string SummaryJson(const std::vector<PolicySummary>& summaries, int steps, double tau_m) {
  nlohmann::json policies = nlohmann::json::array();
  for (const PolicySummary& s : summaries) {
    policies.push_back(
        {{"policy", s.policy},
         {"episodes", s.episodes},
         {"final_chamfer", s.final_chamfer},
         {"final_fscore", s.final_fscore},
         {"fscore_auc", s.fscore_auc},
         {"gap_closed", s.gap_closed ? nlohmann::json(*s.gap_closed) : nullptr},
         {"fscore_gap_closed",
          s.fscore_gap_closed ? nlohmann::json(*s.fscore_gap_closed) : nullptr},
         {"gap_closed_95", s.gap_closed_95 ? nlohmann::json(*s.gap_closed_95) : nullptr},
         {"fscore_gap_closed_95",
          s.fscore_gap_closed_95 ? nlohmann::json(*s.fscore_gap_closed_95) : nullptr},
         {"final_path_length_m", s.final_path_length_m},
         {"steps_taken", s.steps_taken},
         {"unsafe_steps", s.unsafe_steps},
         {"backed_out_steps", s.backed_out_steps}});
    if (s.focus_final_fscore) {
      policies.back()["focus"] = {
          {"final_chamfer", *s.focus_final_chamfer},
          {"final_fscore", *s.focus_final_fscore},
          {"fscore_auc", *s.focus_fscore_auc},
          {"gap_closed", s.focus_gap_closed ? nlohmann::json(*s.focus_gap_closed) : nullptr}};
    }
  }
  return nlohmann::json{{"steps", steps}, {"fscore_threshold_m", tau_m}, {"policies", policies}}
             .dump(2) +
         "\n";
}

std::string SummaryMarkdown(const std::vector<PolicySummary>& summaries, double tau_m) {
  const bool focus = std::any_of(summaries.begin(), summaries.end(), [](const PolicySummary& s) {
    return s.focus_final_fscore.has_value();
  });
  char buffer[512];
  std::snprintf(buffer,
                sizeof(buffer),
                "| policy | episodes | final Chamfer (m^2) | final F-score@%.0fcm | F-score AUC | "
                "gap closed [95 %%] | F-score gap closed [95 %%] | path (m) | unsafe steps | "
                "backed out | ms/decision | s/episode |",
                tau_m * 100);
  std::string table = buffer;
  if (focus) {
    std::snprintf(buffer,
                  sizeof(buffer),
                  " focus Chamfer (m^2) | focus F-score@%.0fcm | focus AUC | focus gap closed |",
                  tau_m * 100);
    table += buffer;
  }
  table += "\n|---|---|---|---|---|---|---|---|---|---|---|---|";
  table += focus ? "---|---|---|---|\n" : "\n";
  const auto percent = [](const std::optional<double>& value,
                          const std::optional<std::array<double, 2>>& interval = std::nullopt) {
    char text[64] = "n/a";
    if (value && interval) {
      std::snprintf(text,
                    sizeof(text),
                    "%.1f %% [%.0f, %.0f]",
                    100 * *value,
                    100 * (*interval)[0],
                    100 * (*interval)[1]);
    } else if (value) {
      std::snprintf(text, sizeof(text), "%.1f %%", 100 * *value);
    }
    return std::string(text);
  };
  for (const PolicySummary& s : summaries) {
    std::snprintf(buffer,
                  sizeof(buffer),
                  "| %s | %d | %.5f | %.3f | %.3f | %s | %s | %.2f | %d of %d | %d | %.1f | %.2f |",
                  s.policy.c_str(),
                  s.episodes,
                  s.final_chamfer,
                  s.final_fscore,
                  s.fscore_auc,
                  percent(s.gap_closed, s.gap_closed_95).c_str(),
                  percent(s.fscore_gap_closed, s.fscore_gap_closed_95).c_str(),
                  s.final_path_length_m,
                  s.unsafe_steps,
                  s.steps_taken,
                  s.backed_out_steps,
                  s.mean_decision_ms,
                  s.mean_episode_s);
    table += buffer;
    if (focus && s.focus_final_fscore) {
      std::snprintf(buffer,
                    sizeof(buffer),
                    " %.5f | %.3f | %.3f | %s |",
                    *s.focus_final_chamfer,
                    *s.focus_final_fscore,
                    *s.focus_fscore_auc,
                    percent(s.focus_gap_closed).c_str());
      table += buffer;
    } else if (focus) {
      table += " n/a | n/a | n/a | n/a |";
    }
    table += "\n";
  }
  return table;
}

void SaveCurves(const std::string& path,
                const std::vector<EpisodeResult>& all_episodes,
                int steps,
                double tau_m,
                bool focus) {
  std::vector<EpisodeResult> focused;
  if (focus) {
    for (const EpisodeResult& e : all_episodes) {
      if (e.focus) focused.push_back(e);
    }
  }
  const std::vector<EpisodeResult>& episodes = focus ? focused : all_episodes;
  const auto metrics = [focus](const StepRecord& s) -> const ReconstructionMetrics& {
    return focus ? *s.focus_metrics : s.metrics;
  };
  std::vector<double> x;
  for (int k = 0; k <= steps; ++k) x.push_back(k);
  const auto fscore =
      Curves(episodes, steps, [&](const StepRecord& s) { return metrics(s).fscore; });
  const auto chamfer =
      Curves(episodes, steps, [&](const StepRecord& s) { return metrics(s).chamfer; });
  std::vector<viz::Series> left, right;
  for (const std::string& policy : PolicyOrder(episodes)) {
    const Curve &f = fscore.at(policy), &c = chamfer.at(policy);
    left.push_back({policy, f.mean, f.low, f.high});
    right.push_back({policy, c.mean, c.low, c.high});
  }
  char title[200];
  std::snprintf(title,
                sizeof(title),
                "%sF-score@%.0fcm (left) and Chamfer m^2 (right) vs step: mean, band 25th-75th "
                "percentile over %zu episodes per policy",
                focus ? "Focus: " : "",
                tau_m * 100,
                episodes.size() / std::max<size_t>(1, left.size()));
  viz::SaveLineChart(path, x, left, right, title, "step");
}

void SavePaths(const std::string& path,
               const geometry::TriangleMesh& mesh,
               const std::vector<Eigen::Vector3f>& start_points,
               const std::vector<EpisodeResult>& episodes) {
  Eigen::AlignedBox2d bounds;
  double z_min = INFINITY, z_max = -INFINITY;
  for (const Eigen::Vector3f& v : mesh.vertices) bounds.extend(v.head<2>().cast<double>());
  for (const Eigen::Vector3f& p : start_points) {
    z_min = std::min<double>(z_min, p.z());
    z_max = std::max<double>(z_max, p.z());
  }
  const double extent = std::max(1.0, bounds.sizes().maxCoeff());
  viz::TopView view(bounds, std::clamp(900.0 / extent, 20.0, 200.0));
  view.DrawMesh(mesh);
  view.DrawPoints(start_points, z_min, z_max);
  const viz::Color palette[] = {
      {220, 40, 40}, {40, 90, 220}, {30, 160, 60}, {230, 140, 20}, {140, 60, 180}, {20, 170, 190}};
  int row = 0;
  for (size_t e = 0; e < episodes.size(); ++e) {
    const viz::Color colour = palette[e % (sizeof(palette) / sizeof(palette[0]))];
    std::vector<Eigen::Vector3d> positions;
    for (const StepRecord& s : episodes[e].steps) {
      positions.insert(positions.end(), s.way_back.begin(), s.way_back.end());
      positions.push_back(s.T_world_rig.translation);
    }
    view.DrawPath(positions, colour);
    for (size_t k = 1; k < episodes[e].steps.size(); ++k)
      view.DrawCamera(episodes[e].steps[k].T_world_cam, colour, 0.3);
    char legend[160];
    std::snprintf(legend,
                  sizeof(legend),
                  "%s: F-score %.3f after %zu steps",
                  episodes[e].policy.c_str(),
                  episodes[e].steps.back().metrics.fscore,
                  episodes[e].steps.size() - 1);
    view.DrawText(legend, row++, colour);
  }
  if (!episodes.empty()) {
    view.DrawText("scene " + episodes[0].scene_id + ", start snippet " +
                      std::to_string(episodes[0].start_snippet),
                  row);
  }
  view.Save(path);
}

}  // namespace nbv::planner
