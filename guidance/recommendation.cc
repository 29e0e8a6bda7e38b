// SPDX-License-Identifier: Apache-2.0
#include "guidance/recommendation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <numeric>

#include "geometry/rig_frames.h"

namespace nbv::guidance {

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;
// Below these a turn or a step is not worth telling a person.
constexpr double kMinTurnDeg = 5.0;
constexpr double kMinStepM = 0.1;

Eigen::Vector3d Horizontal(const Eigen::Vector3d& v, const Eigen::Vector3d& up) {
  return v - v.dot(up) * up;
}

double Elevation(const Eigen::Vector3d& forward, const Eigen::Vector3d& up) {
  return std::asin(std::clamp(forward.normalized().dot(up), -1.0, 1.0));
}

nlohmann::json PoseJson(const geometry::Rigid3d& pose) {
  const std::array<double, 7> qt = pose.ToQt();
  return nlohmann::json(std::vector<double>(qt.begin(), qt.end()));
}

nlohmann::json OptionJson(const ViewOption& o) {
  return {{"shell_index", o.shell_index},
          {"kept_index", o.kept_index},
          {"T_world_cam_qt", PoseJson(o.T_world_cam)},
          {"expected_score", o.expected_score},
          {"expected_rri", o.expected_rri},
          {"turn",
           {{"yaw_left_deg", o.turn.yaw_left_deg},
            {"pitch_up_deg", o.turn.pitch_up_deg},
            {"forward_m", o.turn.forward_m},
            {"left_m", o.turn.left_m},
            {"up_m", o.turn.up_m}}},
          {"instruction", Instruction(o.turn)}};
}

std::string Format(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, value);
  return buffer;
}

}  // namespace

Turn TurnBetween(const geometry::Rigid3d& T_world_current,
                 const geometry::Rigid3d& T_world_target,
                 const Eigen::Vector3d& up) {
  const Eigen::Matrix3d current = T_world_current.RotationMatrix();
  const Eigen::Vector3d f_current = current.col(2),
                        f_target = T_world_target.RotationMatrix().col(2);
  Eigen::Vector3d heading = Horizontal(f_current, up);
  if (heading.norm() < 1e-6) heading = up.cross(Horizontal(current.col(0), up));  // from the right
  heading.normalize();
  const Eigen::Vector3d left = up.cross(heading);
  Turn turn;
  const Eigen::Vector3d h_target = Horizontal(f_target, up);
  if (h_target.norm() > 1e-6) {
    turn.yaw_left_deg = std::atan2(h_target.dot(left), h_target.dot(heading)) * kRadToDeg;
  }
  turn.pitch_up_deg = (Elevation(f_target, up) - Elevation(f_current, up)) * kRadToDeg;
  const Eigen::Vector3d step = T_world_target.translation - T_world_current.translation;
  turn.forward_m = step.dot(heading);
  turn.left_m = step.dot(left);
  turn.up_m = step.dot(up);
  return turn;
}

std::string Instruction(const Turn& turn) {
  std::vector<std::string> parts;
  if (std::abs(turn.yaw_left_deg) >= kMinTurnDeg) {
    parts.push_back(std::string(turn.yaw_left_deg > 0 ? "turn left " : "turn right ") +
                    Format("%.0f°", std::abs(turn.yaw_left_deg)));
  }
  if (std::abs(turn.pitch_up_deg) >= kMinTurnDeg) {
    parts.push_back(std::string(turn.pitch_up_deg > 0 ? "look up " : "look down ") +
                    Format("%.0f°", std::abs(turn.pitch_up_deg)));
  }
  std::vector<std::string> steps;
  const auto add_step = [&](double metres, const char* positive, const char* negative) {
    if (std::abs(metres) >= kMinStepM)
      steps.push_back(Format("%.1f m ", std::abs(metres)) + (metres > 0 ? positive : negative));
  };
  add_step(turn.forward_m, "forward", "back");
  add_step(turn.left_m, "left", "right");
  add_step(turn.up_m, "up", "down");
  if (!steps.empty()) {
    std::string step = "step " + steps[0];
    for (size_t i = 1; i < steps.size(); ++i)
      step += (i + 1 == steps.size() ? " and " : ", ") + steps[i];
    parts.push_back(step);
  }
  if (parts.empty()) return "hold this view";
  std::string text = parts[0];
  for (size_t i = 1; i < parts.size(); ++i) text += ", " + parts[i];
  return text;
}

Recommendation NoRecommendation(const aria::Snippet& snippet, const std::string& reason) {
  Recommendation r;
  r.scene_id = snippet.scene_id;
  r.snippet_id = snippet.index;
  r.timestamp_us = snippet.timestamps_us.empty() ? 0 : snippet.timestamps_us.back();
  r.valid = false;
  r.reason = reason;
  return r;
}

Recommendation Recommend(const aria::Snippet& snippet,
                         const oracle::CandidateSet& candidates,
                         const KeptScores& scores,
                         const std::string& model_id) {
  if (snippet.T_world_rig.empty()) return NoRecommendation(snippet, "the snippet has no frames");
  Recommendation r = NoRecommendation(snippet, "");
  r.model_id = model_id;
  r.candidates_drawn = static_cast<int>(candidates.shell.size());
  r.candidates_kept = static_cast<int>(candidates.kept.size());
  r.rejections = candidates.RejectionCounts();
  if (snippet.points_world.empty()) {
    r.reason = "no semi-dense points in the snippet";
    return r;
  }
  if (candidates.kept.empty()) {
    r.reason = candidates.shell.empty() ? "no candidates were generated"
                                        : "no candidate view passed the pruning rules";
    return r;
  }
  const size_t kept = candidates.kept.size();
  if (scores.expected_score.size() != kept || scores.expected_rri.size() != kept ||
      scores.valid.size() != kept) {
    r.reason = "the scores do not match the kept candidates";
    return r;
  }
  std::vector<int> order;
  for (size_t k = 0; k < kept; ++k) {
    if (scores.valid[k]) order.push_back(static_cast<int>(k));
  }
  if (order.empty()) {
    r.reason = "no kept candidate sees any of the points";
    return r;
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return scores.expected_score[a] > scores.expected_score[b];
  });
  const Eigen::Vector3d up = geometry::UpFromGravity(snippet.gravity_world);
  const geometry::Rigid3d current = snippet.last_T_world_rgb();
  const auto option = [&](int k) {
    ViewOption o;
    o.kept_index = k;
    o.shell_index = candidates.kept[k];
    o.T_world_cam = candidates.shell[o.shell_index].T_world_cam;
    o.expected_score = scores.expected_score[k];
    o.expected_rri = scores.expected_rri[k];
    o.turn = TurnBetween(current, o.T_world_cam, up);
    return o;
  };
  r.valid = true;
  r.best = option(order[0]);
  for (size_t i = 1; i < order.size() && i <= 3; ++i) r.alternatives.push_back(option(order[i]));
  return r;
}

std::string InstructionLine(const Recommendation& r, int64_t recording_start_us) {
  const std::string t = Format("t=%.1f s  ", (r.timestamp_us - recording_start_us) * 1e-6);
  if (!r.valid) return t + "no recommendation: " + r.reason;
  return t + Instruction(r.best.turn) + " — expected RRI " + Format("%.2f", r.best.expected_rri) +
         " (candidate #" + std::to_string(r.best.shell_index) + ", kept " +
         std::to_string(r.best.kept_index) + " of " + std::to_string(r.candidates_kept) + ")";
}

std::string RecommendationJson(const Recommendation& r, bool with_latency) {
  nlohmann::json rejections = nlohmann::json::object();
  for (const auto& [name, count] : r.rejections) rejections[name] = count;
  nlohmann::json alternatives = nlohmann::json::array();
  for (const ViewOption& o : r.alternatives) alternatives.push_back(OptionJson(o));
  nlohmann::json line{{"scene_id", r.scene_id},
                      {"snippet_id", r.snippet_id},
                      {"timestamp_us", r.timestamp_us},
                      {"valid", r.valid},
                      {"reason", r.reason},
                      {"candidates_drawn", r.candidates_drawn},
                      {"candidates_kept", r.candidates_kept},
                      {"rejections", rejections},
                      {"model_id", r.model_id}};
  if (r.valid) {
    line["best"] = OptionJson(r.best);
    line["alternatives"] = alternatives;
  }
  if (with_latency) line["latency_ms"] = r.latency_ms;
  return line.dump();
}

}  // namespace nbv::guidance
