// SPDX-License-Identifier: Apache-2.0
#include "components/guidance_server/guidance_state.h"

#include <nlohmann/json.hpp>

namespace nbv::components {

namespace {

constexpr size_t kMaxEarly = 64;  // parts kept for snippets not seen yet

nlohmann::json Qt(const geometry::Rigid3d& pose) {
  const std::array<double, 7> qt = pose.ToQt();
  return std::vector<double>(qt.begin(), qt.end());
}

}  // namespace

GuidanceState::GuidanceState(std::chrono::milliseconds stale_after, size_t max_points)
    : stale_after_(stale_after), max_points_(max_points) {}

void GuidanceState::OnSnippet(const aria::Snippet& snippet, Clock::time_point arrived) {
  if (snippet.T_world_rig.empty()) return;
  const int64_t end_us = snippet.timestamps_us.back();
  // A snippet older than the one shown (a replay that came back, a late sample) changes nothing.
  if (newest_ && newest_->scene_id == snippet.scene_id && end_us <= newest_->end_us) return;
  if (!newest_ || newest_->scene_id != snippet.scene_id)
    recording_start_us_ = snippet.timestamps_us.front();
  Newest n;
  n.scene_id = snippet.scene_id;
  n.snippet_id = snippet.index;
  n.end_us = end_us;
  const size_t step = std::max<size_t>(1, (snippet.num_points() + max_points_ - 1) / max_points_);
  for (size_t i = 0; i < snippet.num_points(); i += step) {
    const Eigen::Vector3f& p = snippet.points_world[i];
    n.points.insert(n.points.end(), {p.x(), p.y(), p.z()});
  }
  for (const geometry::Rigid3d& pose : snippet.T_world_rig) {
    n.path.insert(n.path.end(), {pose.translation.x(), pose.translation.y(), pose.translation.z()});
  }
  n.camera = snippet.last_T_world_rgb();
  const std::pair<std::string, int> key{n.scene_id, n.snippet_id};
  newest_ = std::move(n);
  if (!waiting_since_) waiting_since_ = arrived;
  if (const auto c = early_candidates_.find(key); c != early_candidates_.end())
    OnCandidates(key.first, key.second, c->second);
  if (const auto s = early_scores_.find(key); s != early_scores_.end())
    OnScores(key.first, key.second, s->second);
  if (const auto v = early_views_.find(key); v != early_views_.end()) OnNextView(v->second);
  early_candidates_.clear();
  early_scores_.clear();
  early_views_.clear();
  Changed();
}

template <typename Part>
bool GuidanceState::ForNewest(const std::string& scene_id,
                              int snippet_id,
                              const Part& part,
                              std::map<std::pair<std::string, int>, Part>* early) {
  if (newest_ && newest_->scene_id == scene_id && newest_->snippet_id == snippet_id) return true;
  if (!newest_ || snippet_id > newest_->snippet_id || scene_id != newest_->scene_id) {
    (*early)[{scene_id, snippet_id}] = part;
    while (early->size() > kMaxEarly) early->erase(early->begin());
  }
  return false;
}

void GuidanceState::OnCandidates(const std::string& scene_id,
                                 int snippet_id,
                                 const oracle::CandidateSet& set) {
  if (!ForNewest(scene_id, snippet_id, set, &early_candidates_)) return;
  newest_->candidates.clear();
  for (const int shell : set.kept)
    newest_->candidates.emplace_back(shell, set.shell.at(shell).T_world_cam);
  Changed();
}

void GuidanceState::OnScores(const std::string& scene_id,
                             int snippet_id,
                             const std::vector<float>& scores) {
  if (!ForNewest(scene_id, snippet_id, scores, &early_scores_)) return;
  newest_->scores = scores;
  Changed();
}

void GuidanceState::OnNextView(const guidance::Recommendation& r) {
  // Never shown for a pose older than the newest snippet's.
  if (!ForNewest(r.scene_id, r.snippet_id, r, &early_views_)) return;
  newest_->recommendation = r;
  waiting_since_.reset();
  stale_ = false;
  Changed();
}

bool GuidanceState::Tick(Clock::time_point now) {
  const bool stale = waiting_since_ && now - *waiting_since_ > stale_after_;
  if (stale == stale_) return false;
  stale_ = stale;
  Changed();
  return true;
}

std::string GuidanceState::Json() const {
  nlohmann::json state{{"stale", stale_}, {"best_shell_index", -1}, {"recommendation", nullptr}};
  if (!newest_) {
    state["status"] = "waiting for the first snippet";
    return state.dump();
  }
  const Newest& n = *newest_;
  state["scene_id"] = n.scene_id;
  state["snippet_id"] = n.snippet_id;
  state["points"] = n.points;
  state["path"] = n.path;
  state["camera"] = Qt(n.camera);
  nlohmann::json candidates = nlohmann::json::array();
  for (size_t k = 0; k < n.candidates.size(); ++k) {
    candidates.push_back({{"shell_index", n.candidates[k].first},
                          {"qt", Qt(n.candidates[k].second)},
                          {"score", k < n.scores.size() ? nlohmann::json(n.scores[k]) : nullptr}});
  }
  state["candidates"] = candidates;
  if (n.recommendation) {
    state["recommendation"] =
        nlohmann::json::parse(guidance::RecommendationJson(*n.recommendation, true));
    if (n.recommendation->valid) state["best_shell_index"] = n.recommendation->best.shell_index;
    state["status"] = guidance::InstructionLine(*n.recommendation, recording_start_us_);
  } else if (stale_) {
    state["status"] = "stale: no recommendation for snippet " + std::to_string(n.snippet_id) +
                      " yet (is candidate_generator or vin_scorer running?)";
  } else {
    state["status"] = "waiting for the recommendation of snippet " + std::to_string(n.snippet_id);
  }
  return state.dump();
}

}  // namespace nbv::components
