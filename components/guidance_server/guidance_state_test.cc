// SPDX-License-Identifier: Apache-2.0
#include "components/guidance_server/guidance_state.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

namespace nbv::components {
namespace {

using std::chrono::milliseconds;

aria::Snippet Snippet(int index) {
  aria::Snippet s;
  s.scene_id = "rec";
  s.index = index;
  s.timestamps_us = {index * 1000000LL, index * 1000000LL + 1900000};
  s.T_world_rig = {geometry::Rigid3d(), geometry::Rigid3d()};
  s.points_world = {Eigen::Vector3f(1, 2, 3)};
  s.point_uids = {1};
  return s;
}

guidance::Recommendation View(int index, int shell) {
  guidance::Recommendation r;
  r.scene_id = "rec";
  r.snippet_id = index;
  r.timestamp_us = index * 1000000LL + 1900000;
  r.valid = true;
  r.best.shell_index = shell;
  r.best.kept_index = 0;
  r.best.turn.yaw_left_deg = 30;
  r.candidates_kept = 1;
  return r;
}

nlohmann::json Json(const GuidanceState& state) { return nlohmann::json::parse(state.Json()); }

TEST_CASE("GuidanceState: a recommendation is shown for the newest snippet only, stale when late",
          "[components]") {
  GuidanceState state(milliseconds(1000));
  CHECK(Json(state).at("status") == "waiting for the first snippet");
  const auto t0 = GuidanceState::Clock::now();
  state.OnSnippet(Snippet(5), t0);
  CHECK_FALSE(state.Tick(t0 + milliseconds(900)));
  CHECK_FALSE(state.stale());
  CHECK(state.Tick(t0 + milliseconds(1100)));  // no recommendation within 1 s
  CHECK(state.stale());
  CHECK_THAT(Json(state).at("status").get<std::string>(), Catch::StartsWith("stale: "));
  state.OnNextView(View(5, 12));
  CHECK_FALSE(state.stale());
  nlohmann::json json = Json(state);
  CHECK(json.at("best_shell_index") == 12);
  CHECK(json.at("snippet_id") == 5);
  CHECK(json.at("status") ==
        "t=1.9 s  turn left 30° — expected RRI 0.00 (candidate #12, kept 0 of 1)");
  // A newer snippet: the old recommendation is for an older pose, never shown again.
  const uint64_t version = state.version();
  state.OnSnippet(Snippet(6), t0 + milliseconds(2000));
  CHECK(state.version() > version);
  json = Json(state);
  CHECK(json.at("best_shell_index") == -1);
  CHECK(json.at("recommendation").is_null());
  state.OnNextView(View(5, 3));  // late, for the older snippet: ignored
  CHECK(Json(state).at("best_shell_index") == -1);
  // Parts that come before their snippet are kept for it.
  state.OnNextView(View(7, 4));
  state.OnSnippet(Snippet(7), t0 + milliseconds(3000));
  CHECK(Json(state).at("best_shell_index") == 4);
  // An older snippet arriving late changes nothing.
  state.OnSnippet(Snippet(6), t0 + milliseconds(3100));
  CHECK(Json(state).at("snippet_id") == 7);
  // At 10 Hz each unanswered snippet is soon replaced by the next: the wait counts from the
  // first of them.
  for (int i = 8; i <= 11; ++i)
    state.OnSnippet(Snippet(i), t0 + milliseconds(4000 + 300 * (i - 8)));
  CHECK_FALSE(state.Tick(t0 + milliseconds(4900)));
  CHECK(state.Tick(t0 + milliseconds(5100)));
  CHECK(state.stale());
}

TEST_CASE("GuidanceState: an invalid recommendation says why", "[components]") {
  GuidanceState state;
  state.OnSnippet(Snippet(0), GuidanceState::Clock::now());
  guidance::Recommendation r = View(0, 1);
  r.valid = false;
  r.reason = "no candidate view passed the pruning rules";
  state.OnNextView(r);
  const nlohmann::json json = Json(state);
  CHECK(json.at("status") ==
        "t=1.9 s  no recommendation: no candidate view passed the pruning rules");
  CHECK(json.at("best_shell_index") == -1);
}

}  // namespace
}  // namespace nbv::components
