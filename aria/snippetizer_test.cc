// SPDX-License-Identifier: Apache-2.0
#include "aria/snippetizer.h"

#include <algorithm>
#include <catch2/catch.hpp>

#include "tests/support/aria_fixtures.h"
#include "tests/support/temp_dir.h"
#include "util/errors.h"

namespace nbv::aria {
namespace {

using testing::FixtureOptions;
using testing::TempDir;

// Expected P_t of snippet 0 of the fixture (see aria_fixtures.h): points observed at frames 0..19
// are i = 0..19, 44 (frames 44, 0) and 45..59 (frames i - 45 and i - 44); 59 duplicates 0.
void CheckFirstSnippet(const Snippet& snippet) {
  CHECK(snippet.timestamps_us.size() == 20);
  CHECK(snippet.T_world_rig.size() == 20);
  CHECK(snippet.timestamps_us.front() == 0);
  CHECK(snippet.timestamps_us.back() == 1900000);
  CHECK(snippet.last_T_world_rig().translation.x() == Approx(0.5 + 1.9));
  CHECK(snippet.point_source == SnippetPointSource::kObservations);
  REQUIRE(snippet.num_points() == 35);
  CHECK(snippet.point_uids.front() == 1000);
  CHECK(std::is_sorted(snippet.point_uids.begin(), snippet.point_uids.end()));
  CHECK(std::find(snippet.point_uids.begin(), snippet.point_uids.end(), 1059) ==
        snippet.point_uids.end());
  CHECK(std::find(snippet.point_uids.begin(), snippet.point_uids.end(), 1020) ==
        snippet.point_uids.end());
  CHECK(std::find(snippet.point_uids.begin(), snippet.point_uids.end(), 1044) !=
        snippet.point_uids.end());
  // uid 1000 (frames 0, 1) merged with its duplicate 1059 (frames 14, 15).
  CHECK(snippet.num_observations[0] == 4);
  CHECK(snippet.inv_dist_std[0] == Approx((0.001f + 0.005f) / 2));
  const auto at = [&](uint64_t uid) {
    return std::find(snippet.point_uids.begin(), snippet.point_uids.end(), uid) -
           snippet.point_uids.begin();
  };
  CHECK(snippet.num_observations[at(1019)] == 1);
  CHECK(snippet.num_observations[at(1044)] == 1);
  CHECK(snippet.occupancy_bounds.min().y() == 3.0);
  CHECK(snippet.occupancy_bounds.max().x() == Approx(4.75));
}

TEST_CASE("Snippetizer: 20 frames, stride 10, points from observations", "[aria]") {
  TempDir dir;
  testing::WriteAseFixture(dir.File("7"));
  const AriaScene scene = LoadAriaScene(dir.File("7"));
  const Snippetizer snippetizer(scene, SnippetOptions{});
  CHECK_FALSE(snippetizer.resampled());
  CHECK(snippetizer.num_frames() == 45);
  CHECK(snippetizer.num_snippets() == 3);  // (45 - 20) / 10 + 1
  CheckFirstSnippet(snippetizer.Make(0));
  const Snippet last = snippetizer.Make(2);
  CHECK(last.timestamps_us.front() == 2000000);
  CHECK(last.scene_id == "7");
  CHECK(last.index == 2);
  CHECK_THROWS_AS(snippetizer.Make(3), ConfigError);
}

TEST_CASE("Snippetizer: a 1 kHz MPS trajectory is resampled to 10 Hz", "[aria]") {
  TempDir dir;
  testing::WriteMpsFixture(dir.File("mps"));
  const AriaScene scene = LoadAriaScene(dir.File("mps"));
  const Snippetizer snippetizer(scene, SnippetOptions{});
  CHECK(snippetizer.resampled());
  CHECK(snippetizer.num_frames() == 45);
  CHECK(snippetizer.num_snippets() == 3);
  const Snippet snippet = snippetizer.Make(0);
  CHECK(snippet.gravity_world.z() == -9.81);
  CheckFirstSnippet(snippet);
}

TEST_CASE("Snippetizer: a corrupt timestamp jump is refused, not resampled into 1e6 frames",
          "[aria]") {
  TempDir dir;
  testing::WriteMpsFixture(dir.File("mps"));
  AriaScene scene = LoadAriaScene(dir.File("mps"));
  for (size_t i = 100; i < scene.trajectory.poses.size(); ++i)
    scene.trajectory.poses[i].timestamp_us += 100000000000;  // 1e11 us after row 100
  CHECK_THROWS_WITH(Snippetizer(scene, SnippetOptions{}),
                    Catch::Contains("closed_loop_trajectory.csv:102") &&
                        Catch::Contains("timestamp") && Catch::Contains("max_pose_gap_s"));
  // Nanosecond stamps read as microseconds: a 1 kHz trajectory seems to run at 1 Hz.
  {
    AriaScene ns = LoadAriaScene(dir.File("mps"));
    for (TrajectoryPose& pose : ns.trajectory.poses) pose.timestamp_us *= 1000;
    SnippetOptions wide;
    wide.max_pose_gap_s = 1e9;
    CHECK_THROWS_WITH(Snippetizer(ns, wide),
                      Catch::Contains("closed_loop_trajectory.csv") &&
                          Catch::Contains("microseconds (nanoseconds?)"));
  }
  SnippetOptions tolerant;
  tolerant.max_pose_gap_s = 1e6;  // a user who knows the recording pauses can say so
  scene.trajectory.poses.resize(150);
  CHECK_NOTHROW(Snippetizer(scene, tolerant));
}

TEST_CASE("Snippetizer: without observations, points come from the camera frusta", "[aria]") {
  TempDir dir;
  FixtureOptions options;
  options.with_observations = false;
  testing::WriteAseFixture(dir.File("9"), options);
  const AriaScene scene = LoadAriaScene(dir.File("9"));
  CHECK(std::any_of(scene.warnings.begin(), scene.warnings.end(), [](const std::string& w) {
    return w.find("frusta") != std::string::npos;
  }));
  const Snippet snippet = Snippetizer(scene, SnippetOptions{}).Make(0);
  CHECK(snippet.point_source == SnippetPointSource::kFrustum);
  // The device passes x = 1.0 at frame 5, 2 m in front of uid 1004 (x = 1.0 on the wall).
  CHECK(std::find(snippet.point_uids.begin(), snippet.point_uids.end(), 1004) !=
        snippet.point_uids.end());
  SnippetOptions limited;
  limited.frustum_max_distance_m = 2.3;
  const Snippet within = Snippetizer(scene, limited).Make(0);
  CHECK(within.num_points() > 0);
  CHECK(within.num_points() < snippet.num_points());
  for (const Eigen::Vector3f& point : within.points_world) {
    double nearest = 1e9;
    for (const geometry::Rigid3d& pose : within.T_world_rig) {
      nearest = std::min(nearest, (point.cast<double>() - pose.translation).norm());
    }
    CHECK(nearest <= 2.3 + 0.02);  // the camera sits a few mm off the device origin
  }
  SnippetOptions near;
  near.frustum_max_distance_m = 1.5;  // every wall point is at least 2 m away
  CHECK(Snippetizer(scene, near).Make(0).num_points() == 0);
}

TEST_CASE("Snippetizer: a scene shorter than one snippet has none", "[aria]") {
  TempDir dir;
  FixtureOptions options;
  options.num_frames = 15;
  testing::WriteAseFixture(dir.File("short"), options);
  const AriaScene scene = LoadAriaScene(dir.File("short"));
  const Snippetizer snippetizer(scene, SnippetOptions{});
  CHECK(snippetizer.num_snippets() == 0);
  CHECK_THROWS_WITH(snippetizer.Make(0), Catch::Contains("has 0 snippets"));
}

TEST_CASE("SnippetOptions::Check names the field and rule", "[aria]") {
  SnippetOptions options;
  std::string error;
  CHECK(options.Check(&error));
  options.stride_frames = 0;
  CHECK_FALSE(options.Check(&error));
  CHECK(error.find("SnippetOptions::stride_frames = 0") != std::string::npos);
  CHECK(error.find("violated: stride_frames >= 1") != std::string::npos);
  options = SnippetOptions{};
  options.frame_rate_hz = -1;
  CHECK_FALSE(options.Check(&error));
  options = SnippetOptions{};
  options.frames_per_snippet = 1;
  CHECK_FALSE(options.Check(&error));
  TempDir dir;
  testing::WriteAseFixture(dir.File("x"));
  const AriaScene scene = LoadAriaScene(dir.File("x"));
  CHECK_THROWS_AS(Snippetizer(scene, options), ConfigError);
}

}  // namespace
}  // namespace nbv::aria
