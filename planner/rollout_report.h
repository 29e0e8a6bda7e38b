// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "geometry/triangle_mesh.h"
#include "planner/episode.h"

namespace nbv::planner {

// What nbv_rollout reports per policy, over its episodes. An episode that ended early keeps its
// last state for the remaining steps (it stopped improving).
struct PolicySummary {
  std::string policy;
  int episodes = 0;
  double final_chamfer = 0;  // mean over episodes of CD at step K
  double final_fscore = 0;   // mean F-score@tau at step K
  // Mean over episodes of the area under F-score vs step over [0, K] (trapezoids), divided by K:
  // the F-score averaged over the episode, in [0, 1].
  double fscore_auc = 0;
  // (CD_random - CD_policy) / (CD_random - CD_oracle) of the final mean Chamfer distances; nullopt
  // without both baselines in the run or when oracle and random end equal.
  std::optional<double> gap_closed;
  // The same on F-score@tau: (F_policy - F_random) / (F_oracle - F_random) of the final mean
  // F-scores (nullopt when they end within 0.001 of each other). Chamfer over a whole multi-room
  // mesh is dominated by rooms no policy reached; the F-score counts what each policy did
  // reconstruct.
  std::optional<double> fscore_gap_closed;
  // 95 % intervals of the two, [low, high]: a paired bootstrap over the starts (2,000 resamples of
  // the starts with replacement, each start carrying every policy's episode of it; a fixed seed).
  // Twenty episodes of five scenes leave these wide: read a difference between two runs against
  // them. Unset without both baselines, with fewer than two starts, or when a policy lacks an
  // episode of some start.
  std::optional<std::array<double, 2>> gap_closed_95, fscore_gap_closed_95;
  double final_path_length_m = 0;
  // Steps taken over all episodes, and those the mesh rejects (StepRecord::mesh_rejection: a step
  // through geometry, possible only when the candidates were pruned against the points).
  int steps_taken = 0;
  int unsafe_steps = 0;
  // Steps taken after backing out of a dead end (StepRecord::retraced_poses > 0).
  int backed_out_steps = 0;
  // Over the episodes with a focus (nullopt without any): the same figures against the entity's
  // region; focus_gap_closed from the focus's final mean Chamfer distances.
  std::optional<double> focus_final_chamfer, focus_final_fscore, focus_fscore_auc, focus_gap_closed;
  // Wall times, printed, never in summary.json: per decision, and per episode (all its steps).
  double mean_decision_ms = 0;
  double mean_episode_s = 0;
};

// Per policy, in the order policies first appear.
std::vector<PolicySummary> Summarize(const std::vector<EpisodeResult>& episodes, int steps);

// episodes.jsonl lines of one episode (one per step, step 0 first), without wall times.
std::string EpisodeJsonLines(const EpisodeResult& episode);
// episodes.timings.jsonl lines: per step, the policy's decision time and the whole step's.
std::string EpisodeTimingLines(const EpisodeResult& episode);
// summary.json (deterministic: no wall times).
std::string SummaryJson(const std::vector<PolicySummary>& summaries, int steps, double tau_m);
// The printed table (with decision times).
std::string SummaryMarkdown(const std::vector<PolicySummary>& summaries, double tau_m);

// curves.png: F-score and Chamfer vs step, one line per policy, mean +- one standard deviation
// over episodes as a band. With `focus`, the same against the focus regions (episodes with a
// focus only; curves_focus.png).
void SaveCurves(const std::string& path,
                const std::vector<EpisodeResult>& episodes,
                int steps,
                double tau_m,
                bool focus = false);
// paths_<scene>_<start>.png: plan view of the mesh, the start's points, and every policy's rig
// path with its chosen views. `episodes` are the policies' episodes of that one start.
void SavePaths(const std::string& path,
               const geometry::TriangleMesh& mesh,
               const std::vector<Eigen::Vector3f>& start_points,
               const std::vector<EpisodeResult>& episodes);

}  // namespace nbv::planner
