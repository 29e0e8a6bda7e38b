// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "aria/snippet.h"
#include "geometry/rigid3d.h"
#include "oracle/candidate_generator.h"

namespace nbv::guidance {

// A move a person can follow, relative to the current RGB camera and levelled by gravity: turn
// (yaw, + left), tilt (pitch, + up, the change of the optical axis' elevation), and a step in the
// current camera's levelled frame (forward, left, up).
struct Turn {
  double yaw_left_deg = 0, pitch_up_deg = 0;
  double forward_m = 0, left_m = 0, up_m = 0;
};
// The turn from the current camera T_world_current to T_world_target (both RDF: +z looks ahead),
// about `up` (unit, UpFromGravity). A camera looking straight up or down has no heading: its yaw
// is taken as 0.
Turn TurnBetween(const geometry::Rigid3d& T_world_current,
                 const geometry::Rigid3d& T_world_target,
                 const Eigen::Vector3d& up);

// One scored candidate offered to a person.
struct ViewOption {
  int shell_index = -1;
  int kept_index = -1;
  geometry::Rigid3d T_world_cam;
  float expected_score = 0, expected_rri = 0;
  Turn turn;
};

// The recommendation of one update (one snippet): nbv/next_view's content (docs/guidance.md).
struct Recommendation {
  std::string scene_id;
  int snippet_id = 0;
  int64_t timestamp_us = 0;  // the snippet's last frame: the recording time it refers to
  bool valid = false;
  std::string reason;  // why there is no recommendation ("" when valid)
  ViewOption best;
  std::vector<ViewOption> alternatives;  // the next best valid ones, at most 3
  int candidates_drawn = 0, candidates_kept = 0;
  // Per rejection reason (its ToString name), how many draws it rejected, in code order; only
  // reasons that rejected something.
  std::vector<std::pair<std::string, int>> rejections;
  std::string model_id;
  double latency_ms = 0;  // from the snippet's arrival (or publication) to the recommendation
};

// The scores of the kept candidates of `candidates` (as vin::CandidateScores has them: one entry
// per kept candidate, `valid` per candidate).
struct KeptScores {
  const std::vector<float>& expected_score;
  const std::vector<float>& expected_rri;
  const std::vector<bool>& valid;
};

// The recommendation for `snippet`: the valid kept candidate of highest expected score (ties: the
// lower kept index), then the next three. Invalid, with the reason, when the snippet has no frames
// or no points, no candidate was kept, or the scorer found none valid.
Recommendation Recommend(const aria::Snippet& snippet,
                         const oracle::CandidateSet& candidates,
                         const KeptScores& scores,
                         const std::string& model_id);
// Invalid, with `reason`, for a snippet that could not be scored at all.
Recommendation NoRecommendation(const aria::Snippet& snippet, const std::string& reason);

// `t=12.0 s  turn left 35°, look up 10°, step 0.4 m forward — expected RRI 0.24 (candidate #80,
// kept 17 of 52)`; t counts from `recording_start_us`. Or `t=12.0 s  no recommendation: <reason>`.
std::string InstructionLine(const Recommendation& r, int64_t recording_start_us);
// The turn alone, as a person reads it: "turn left 35°, look up 10°, step 0.4 m forward".
std::string Instruction(const Turn& turn);
// One JSON object (one line, no newline) with every field of nbv/next_view; `with_latency` false
// leaves latency_ms out, so that two runs of the same recording compare byte for byte.
std::string RecommendationJson(const Recommendation& r, bool with_latency);

}  // namespace nbv::guidance
