// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "aria/snippet.h"
#include "guidance/recommendation.h"
#include "oracle/candidate_generator.h"

namespace nbv::components {

// What the guidance page shows, kept from the pipeline's topics (no DDS here): the newest snippet
// of the newest scene with its points, rig path and RGB camera, its kept candidates with their VIN
// scores, and its recommendation. A recommendation is shown only for the newest snippet: one for an
// older pose never is. The guidance is stale when no recommendation has been shown for
// `stale_after` since the first snippet still waiting for one arrived (a component upstream is
// down, or slow): at 10 Hz each snippet is soon replaced by the next, so the wait is counted from
// the first snippet after the last one answered, not from the newest.
class GuidanceState {
 public:
  using Clock = std::chrono::steady_clock;
  explicit GuidanceState(std::chrono::milliseconds stale_after = std::chrono::seconds(1),
                         size_t max_points = 20000);

  void OnSnippet(const aria::Snippet& snippet, Clock::time_point arrived);
  void OnCandidates(const std::string& scene_id, int snippet_id, const oracle::CandidateSet& set);
  void OnScores(const std::string& scene_id, int snippet_id, const std::vector<float>& scores);
  void OnNextView(const guidance::Recommendation& recommendation);
  // Re-evaluates staleness; true when the page's state changed.
  bool Tick(Clock::time_point now);

  // Bumped by every change the page should see.
  uint64_t version() const { return version_; }
  bool stale() const { return stale_; }
  // The page's state: {"scene_id", "snippet_id", "stale", "status" (the line a person reads:
  // the instruction, "no recommendation: <reason>", "waiting ..." or "stale: ..."),
  // "recommendation" (RecommendationJson of the newest snippet's, or null), "points" (flat x, y,
  // z), "path" (flat x, y, z), "camera" (qt), "candidates" ([{shell_index, qt, score}]),
  // "best_shell_index" (-1 without a valid recommendation)}.
  // The instruction's t counts from the first frame of the first snippet seen of the scene.
  std::string Json() const;

 private:
  struct Newest {
    std::string scene_id;
    int snippet_id = -1;
    int64_t end_us = 0;
    std::vector<float> points;
    std::vector<double> path;
    geometry::Rigid3d camera;
    std::vector<std::pair<int, geometry::Rigid3d>> candidates;  // kept: shell index, pose
    std::vector<float> scores;
    std::optional<guidance::Recommendation> recommendation;
  };
  void Changed() { ++version_; }
  // Whether a part of (scene_id, snippet_id) is for the snippet shown. One for a snippet not seen
  // yet (newer, or of another scene) is kept in `early` until it arrives; one for an older snippet
  // is dropped.
  template <typename Part>
  bool ForNewest(const std::string& scene_id,
                 int snippet_id,
                 const Part& part,
                 std::map<std::pair<std::string, int>, Part>* early);

  std::chrono::milliseconds stale_after_;
  size_t max_points_;
  std::optional<Newest> newest_;
  int64_t recording_start_us_ = 0;
  // Parts that came before their snippet (another topic, another order), by key.
  std::map<std::pair<std::string, int>, oracle::CandidateSet> early_candidates_;
  std::map<std::pair<std::string, int>, std::vector<float>> early_scores_;
  std::map<std::pair<std::string, int>, guidance::Recommendation> early_views_;
  std::optional<Clock::time_point> waiting_since_;  // the first unanswered snippet's arrival
  bool stale_ = false;
  uint64_t version_ = 0;
};

}  // namespace nbv::components
