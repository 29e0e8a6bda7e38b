// SPDX-License-Identifier: Apache-2.0
#include "planner/rollout_viewer.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <tuple>

#include "util/check.h"
#include "util/errors.h"

namespace nbv::planner {
namespace {

using nlohmann::json;

// A field of one episodes.jsonl record, checked for type and finiteness.
class Record {
 public:
  Record(const std::string& path, int64_t line, json value)
      : path_(path), line_(line), value_(std::move(value)) {}

  bool Has(const std::string& field) const { return value_.contains(field); }
  const json& At(const std::string& field) const {
    if (!value_.contains(field)) throw ParseError(path_, line_, field, "missing");
    return value_.at(field);
  }
  double Number(const std::string& field) const {
    const json& v = At(field);
    if (!v.is_number() || !std::isfinite(v.get<double>()))
      throw ParseError(path_, line_, field, "not a finite number");
    return v.get<double>();
  }
  int64_t Integer(const std::string& field) const {
    const json& v = At(field);
    if (!v.is_number_integer()) throw ParseError(path_, line_, field, "not an integer");
    return v.get<int64_t>();
  }
  std::string String(const std::string& field) const {
    const json& v = At(field);
    if (!v.is_string()) throw ParseError(path_, line_, field, "not a string");
    return v.get<std::string>();
  }
  geometry::Rigid3d Pose(const std::string& field) const {
    const json& v = At(field);
    if (!v.is_array() || v.size() != 16) throw ParseError(path_, line_, field, "not 16 numbers");
    double values[16];
    for (size_t i = 0; i < 16; ++i) {
      if (!v[i].is_number() || !std::isfinite(v[i].get<double>()))
        throw ParseError(path_, line_, field, "not a finite number at " + std::to_string(i));
      values[i] = v[i].get<double>();
    }
    return geometry::Rigid3d::FromRowMajor3x4(values);
  }

 private:
  const std::string& path_;
  int64_t line_;
  json value_;
};

}  // namespace

std::vector<EpisodeResult> ReadEpisodesJsonl(const std::string& path) {
  std::ifstream stream(path);
  if (!stream) throw ParseError(path, "cannot be read");
  std::vector<EpisodeResult> episodes;
  std::map<std::tuple<std::string, int, std::string>, size_t> index;
  int64_t number = 0;
  for (std::string text; std::getline(stream, text);) {
    ++number;
    if (text.empty()) continue;
    json value;
    try {
      value = json::parse(text);
    } catch (const json::parse_error& error) {
      throw ParseError(path, number, "", std::string("not JSON: ") + error.what());
    }
    if (!value.is_object()) throw ParseError(path, number, "", "not a JSON object");
    const Record record(path, number, std::move(value));
    const std::string scene_id = record.String("scene_id"), policy = record.String("policy");
    const int64_t start = record.Integer("start_snippet"), step_number = record.Integer("step");
    if (start < 0 || start > std::numeric_limits<int>::max())
      throw ParseError(path, number, "start_snippet", "out of range");
    const auto key = std::make_tuple(scene_id, static_cast<int>(start), policy);
    auto [at, added] = index.emplace(key, episodes.size());
    if (added) {
      episodes.emplace_back();
      episodes.back().scene_id = scene_id;
      episodes.back().start_snippet = static_cast<int>(start);
      episodes.back().policy = policy;
    }
    EpisodeResult& episode = episodes[at->second];
    if (step_number != static_cast<int64_t>(episode.steps.size()) ||
        step_number > aria::kMaxEpisodeSteps)
      throw ParseError(path,
                       number,
                       "step",
                       std::to_string(step_number) + " where step " +
                           std::to_string(episode.steps.size()) + " of this episode was expected");
    if (!episode.ended_early.empty())
      throw ParseError(
          path, number, "step", "after the episode ended (" + episode.ended_early + ")");
    StepRecord step;
    step.step = static_cast<int>(step_number);
    step.T_world_rig = record.Pose("T_world_rig");
    if (step.step > 0) {
      step.T_world_cam = record.Pose("T_world_cam");
      step.candidates = static_cast<int>(record.Integer("candidates"));
      step.chosen_index = static_cast<int>(record.Integer("chosen_index"));
      step.shell_index = static_cast<int>(record.Integer("chosen_shell_index"));
      step.rri = record.Number("rri");
      if (record.Has("retraced_poses")) {
        const int64_t retraced = record.Integer("retraced_poses");
        if (retraced < 0 || retraced > aria::kMaxEpisodeSteps)
          throw ParseError(path, number, "retraced_poses", std::to_string(retraced));
        step.retraced_poses = static_cast<int>(retraced);
      }
    }
    step.added_points = record.Integer("added_points");
    step.reconstruction_points = record.Integer("reconstruction_points");
    const int64_t previous = step.step == 0 ? 0 : episode.steps.back().reconstruction_points;
    if (step.added_points < 0 || step.reconstruction_points < previous + step.added_points ||
        (step.step > 0 && step.reconstruction_points != previous + step.added_points))
      throw ParseError(path,
                       number,
                       "reconstruction_points",
                       "does not add up with added_points and the step before");
    step.metrics.num_points = record.Integer("points_in_region");
    step.metrics.accuracy = record.Number("accuracy");
    step.metrics.completeness = record.Number("completeness");
    step.metrics.chamfer = record.Number("chamfer");
    step.metrics.precision = record.Number("precision");
    step.metrics.recall = record.Number("recall");
    step.metrics.fscore = record.Number("fscore");
    step.path_length_m = record.Number("path_length_m");
    if (record.Has("ended_early")) episode.ended_early = record.String("ended_early");
    episode.steps.push_back(step);
  }
  return episodes;
}

aria::Snippet ReplayEpisode(const EpisodeWorld& world,
                            const aria::Snippet& start,
                            EpisodeResult* recorded_episode) {
  EpisodeResult& recorded = *recorded_episode;
  Episode episode(world, start, recorded.policy);
  for (size_t k = 1; k < recorded.steps.size(); ++k) {
    StepRecord& step = recorded.steps[k];
    const StepRecord& replayed = episode.Take(step.T_world_cam,
                                              step.candidates,
                                              step.chosen_index,
                                              step.shell_index,
                                              step.retraced_poses);
    const double tolerance = 1e-6 * std::max(1.0, std::abs(step.metrics.chamfer));
    if (std::abs(replayed.metrics.chamfer - step.metrics.chamfer) > tolerance) {
      throw ConfigError("replaying " + recorded.policy + " from snippet " +
                        std::to_string(start.index) + " of scene " + start.scene_id + ": step " +
                        std::to_string(k) + " gives Chamfer " +
                        std::to_string(replayed.metrics.chamfer) + " m, the record " +
                        std::to_string(step.metrics.chamfer) +
                        " m (pass the run's config.yaml: the same oracle and planner options)");
    }
    step.way_back = replayed.way_back;
  }
  return episode.reconstruction();
}

viz::ViewerEpisode ViewerEpisodeOf(const EpisodeResult& episode,
                                   const aria::Snippet& reconstruction,
                                   size_t max_points_per_step) {
  viz::ViewerEpisode out;
  out.policy = episode.policy;
  out.ended_early = episode.ended_early;
  for (size_t k = 0; k < episode.steps.size(); ++k) {
    const StepRecord& s = episode.steps[k];
    viz::ViewerStep step;
    step.step = s.step;
    step.T_world_rig = s.T_world_rig;
    if (k > 0) step.T_world_cam = s.T_world_cam;
    step.way_back = s.way_back;
    step.rri = s.rri;
    step.accuracy = s.metrics.accuracy;
    step.completeness = s.metrics.completeness;
    step.chamfer = s.metrics.chamfer;
    step.fscore = s.metrics.fscore;
    step.reconstruction_points = s.reconstruction_points;
    if (k > 0) {
      const auto end = static_cast<size_t>(s.reconstruction_points);
      const size_t begin = end - static_cast<size_t>(s.added_points);
      NBV_CHECK(end <= reconstruction.points_world.size())
          << "episode " << episode.policy << " has " << end << " points at step " << k
          << ", its reconstruction " << reconstruction.points_world.size();
      step.added_points =
          viz::ThinPoints(std::vector<Eigen::Vector3f>(reconstruction.points_world.begin() + begin,
                                                       reconstruction.points_world.begin() + end),
                          max_points_per_step);
    }
    out.steps.push_back(std::move(step));
  }
  return out;
}

}  // namespace nbv::planner
