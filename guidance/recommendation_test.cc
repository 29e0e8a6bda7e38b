// SPDX-License-Identifier: Apache-2.0
#include "guidance/recommendation.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>

namespace nbv::guidance {
namespace {

using Eigen::Vector3d;

// An RDF camera (x right, y down, z forward) at `centre` looking along `forward`, level (up = +z).
geometry::Rigid3d Camera(const Vector3d& centre, const Vector3d& forward) {
  const Vector3d z = forward.normalized();
  const Vector3d x = z.cross(Vector3d::UnitZ()).normalized();  // right
  const Vector3d y = z.cross(x);                               // down
  Eigen::Matrix3d R;
  R << x, y, z;
  return geometry::Rigid3d(Eigen::Quaterniond(R), centre);
}

TEST_CASE("TurnBetween: hand-computed turns, tilts and steps in the levelled camera frame",
          "[guidance]") {
  const Vector3d up = Vector3d::UnitZ();
  const geometry::Rigid3d current = Camera(Vector3d(1, 2, 1.5), Vector3d(1, 0, 0));
  // A quarter turn to the left (+x to +y about +z), half a metre ahead and 0.2 m to the left.
  Turn turn = TurnBetween(current, Camera(Vector3d(1.5, 2.2, 1.5), Vector3d(0, 1, 0)), up);
  CHECK(turn.yaw_left_deg == Approx(90));
  CHECK(turn.pitch_up_deg == Approx(0).margin(1e-9));
  CHECK(turn.forward_m == Approx(0.5));
  CHECK(turn.left_m == Approx(0.2));
  CHECK(turn.up_m == Approx(0).margin(1e-12));
  CHECK(Instruction(turn) == "turn left 90°, step 0.5 m forward and 0.2 m left");
  // 30° to the right and 20° down, a step back, right and down.
  const Vector3d right_down(std::cos(-M_PI / 6) * std::cos(-M_PI / 9),
                            std::sin(-M_PI / 6) * std::cos(-M_PI / 9),
                            std::sin(-M_PI / 9));
  turn = TurnBetween(current, Camera(Vector3d(0.6, 1.7, 1.3), right_down), up);
  CHECK(turn.yaw_left_deg == Approx(-30));
  CHECK(turn.pitch_up_deg == Approx(-20));
  CHECK(turn.forward_m == Approx(-0.4));
  CHECK(turn.left_m == Approx(-0.3));
  CHECK(turn.up_m == Approx(-0.2));
  CHECK(Instruction(turn) ==
        "turn right 30°, look down 20°, step 0.4 m back, 0.3 m right and 0.2 m down");
  // Small moves are not worth telling.
  turn = TurnBetween(current, Camera(Vector3d(1.05, 2, 1.5), Vector3d(1, 0.05, 0)), up);
  CHECK(Instruction(turn) == "hold this view");
}

oracle::CandidateSet ThreeCandidates() {
  oracle::CandidateSet set;
  for (int i = 0; i < 5; ++i) {
    oracle::Candidate c;
    c.shell_index = i;
    c.T_world_cam = Camera(Vector3d(i, 0, 1.5), Vector3d(1, 0, 0));
    c.rejection = i == 1 || i == 3 ? oracle::RejectionReason::kTooCloseToPoints
                                   : oracle::RejectionReason::kNone;
    if (c.rejection == oracle::RejectionReason::kNone) set.kept.push_back(i);
    set.shell.push_back(c);
  }
  return set;  // kept: shell 0, 2, 4
}

aria::Snippet OneFrameSnippet() {
  aria::Snippet snippet;
  snippet.scene_id = "s";
  snippet.index = 7;
  snippet.timestamps_us = {1000000, 3000000};
  snippet.T_world_rig = {geometry::Rigid3d(), geometry::Rigid3d()};
  snippet.points_world = {Eigen::Vector3f(1, 1, 1)};
  snippet.point_uids = {1};
  return snippet;
}

TEST_CASE("Recommend: the best valid candidate, then the others by score; invalid with a reason",
          "[guidance]") {
  const oracle::CandidateSet set = ThreeCandidates();
  const std::vector<float> score = {0.2f, 0.9f, 0.5f}, rri = {0.01f, 0.3f, 0.1f};
  std::vector<bool> valid = {true, true, true};
  Recommendation r = Recommend(OneFrameSnippet(), set, {score, rri, valid}, "model");
  REQUIRE(r.valid);
  CHECK(r.best.kept_index == 1);
  CHECK(r.best.shell_index == 2);
  CHECK(r.best.expected_rri == 0.3f);
  REQUIRE(r.alternatives.size() == 2);
  CHECK(r.alternatives[0].shell_index == 4);
  CHECK(r.alternatives[1].shell_index == 0);
  CHECK(r.candidates_drawn == 5);
  CHECK(r.candidates_kept == 3);
  REQUIRE(r.rejections.size() == 1);
  CHECK(r.rejections[0] == std::make_pair(std::string("too_close_to_points"), 2));
  CHECK(r.timestamp_us == 3000000);
  CHECK(InstructionLine(r, 1000000).rfind("t=2.0 s  ", 0) == 0);
  CHECK_THAT(InstructionLine(r, 1000000),
             Catch::EndsWith("expected RRI 0.30 (candidate #2, kept 1 of 3)"));
  const nlohmann::json json = nlohmann::json::parse(RecommendationJson(r, false));
  CHECK(json.at("best").at("shell_index") == 2);
  CHECK(json.at("alternatives").size() == 2);
  CHECK_FALSE(json.contains("latency_ms"));

  valid = {false, false, false};
  r = Recommend(OneFrameSnippet(), set, {score, rri, valid}, "model");
  CHECK_FALSE(r.valid);
  CHECK(r.reason == "no kept candidate sees any of the points");
  CHECK(InstructionLine(r, 1000000) ==
        "t=2.0 s  no recommendation: no kept candidate sees any of the points");
  aria::Snippet empty = OneFrameSnippet();
  empty.points_world.clear();
  empty.point_uids.clear();
  CHECK(Recommend(empty, set, {score, rri, valid}, "m").reason ==
        "no semi-dense points in the snippet");
  oracle::CandidateSet none = set;
  none.kept.clear();
  CHECK(Recommend(OneFrameSnippet(), none, {{}, {}, {}}, "m").reason ==
        "no candidate view passed the pruning rules");
}

}  // namespace
}  // namespace nbv::guidance
