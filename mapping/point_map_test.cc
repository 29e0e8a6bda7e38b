// SPDX-License-Identifier: Apache-2.0
#include "mapping/point_map.h"

#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <map>

#include "aria/scene.h"
#include "aria/snippetizer.h"
#include "geometry/mesh_raycaster.h"
#include "geometry/ply_io.h"
#include "mapping/point_rules.h"
#include "oracle/candidate_generator.h"
#include "tests/support/synthetic_scene.h"
#include "tests/support/temp_dir.h"
#include "util/atomic_file.h"
#include "util/errors.h"
#include "util/random.h"

namespace nbv::mapping {
namespace {

using Eigen::Vector3d;
using Eigen::Vector3f;

// A closed box room [0, 4] x [0, 4] x [0, 2.5] m seen from a rig standing at (2, 2, 1.5): points
// spread over its six faces, uids 1..n.
aria::Snippet BoxRoomSnippet(int points_per_face) {
  aria::Snippet snippet;
  snippet.scene_id = "box";
  snippet.timestamps_us = {0, 100000};
  snippet.T_world_rig = {geometry::Rigid3d(Eigen::Quaterniond::Identity(), Vector3d(2, 2, 1.5)),
                         geometry::Rigid3d(Eigen::Quaterniond::Identity(), Vector3d(2.1, 2, 1.5))};
  snippet.gravity_world = Vector3d(0, 0, -9.81);
  Rng rng(3);
  const Vector3d size(4, 4, 2.5);
  for (int axis = 0; axis < 3; ++axis) {
    for (const double side : {0.0, 1.0}) {
      for (int i = 0; i < points_per_face; ++i) {
        Vector3d p(rng.Uniform() * size.x(), rng.Uniform() * size.y(), rng.Uniform() * size.z());
        p[axis] = side * size[axis];
        snippet.points_world.push_back(p.cast<float>());
        snippet.point_uids.push_back(snippet.point_uids.size() + 1);
      }
    }
  }
  return snippet;
}

oracle::PointPruningOptions Options() {
  oracle::PointPruningOptions options;
  options.map_resolution_m = 0.1;
  return options;
}

TEST_CASE("PointMap: the rays carve the room free, its walls occupied, beyond them unknown",
          "[mapping]") {
  PointMap map(Options());
  map.Insert(BoxRoomSnippet(4000));
  CHECK(map.At(Vector3d(2, 2, 1.2)) == Occupancy::kFree);
  CHECK(map.At(Vector3d(1, 3, 0.8)) == Occupancy::kFree);
  CHECK(map.At(Vector3d(0.02, 2, 1.2)) == Occupancy::kOccupied);  // the wall x = 0
  CHECK(map.At(Vector3d(-1, 2, 1.2)) == Occupancy::kUnknown);     // behind it
  CHECK(map.OccupiedNear(Vector3d(0.15, 2, 1.2), 0.2));
  CHECK_FALSE(map.OccupiedNear(Vector3d(2, 2, 1.2), 0.2));
  CHECK(map.SegmentCrossesOccupied(Vector3d(2, 2, 1.2), Vector3d(-0.5, 2, 1.2)));
  CHECK_FALSE(map.SegmentCrossesOccupied(Vector3d(2, 2, 1.2), Vector3d(1, 1, 1)));
  // The nearest point to the room centre is a wall, at least 1.25 m (the ceiling) away.
  CHECK(map.SquaredDistanceToPoints(Vector3d(2, 2, 1.25), Vector3d(2, 2, 1.25), INFINITY) >=
        1.25 * 1.25 * 0.95);
  const auto floor_ceiling = map.FloorAndCeiling();
  REQUIRE(floor_ceiling);
  CHECK(floor_ceiling->first == Approx(0).margin(0.03));
  CHECK(floor_ceiling->second == Approx(2.5).margin(0.03));
  CHECK(map.PointInCone(Vector3d(0.3, 2, 1.2), Vector3d(-1, 0, 0), 0.3, 0.4));
  CHECK_FALSE(map.PointInCone(Vector3d(0.3, 2, 1.2), Vector3d(1, 0, 0), 0.3, 0.4));
}

TEST_CASE("PointMap: the window holds the latest snippets' points; a point is inserted once",
          "[mapping]") {
  oracle::PointPruningOptions options = Options();
  options.window_s = 0.15;  // the newest snippet and the one 0.1 s before it
  options.recall_radius_m = 0;
  PointMap map(options);
  aria::Snippet snippet = BoxRoomSnippet(100);
  const auto later = [](aria::Snippet s, int64_t by_us) {
    for (int64_t& t : s.timestamps_us) t += by_us;
    return s;
  };
  map.Insert(snippet);
  const size_t leaves = map.num_leaves();
  map.Insert(later(snippet, 100000));  // the same points again: nothing new for the octree
  CHECK(map.num_leaves() == leaves);
  CHECK(map.num_window_points() == 600);
  aria::Snippet other = later(snippet, 200000);
  for (uint64_t& uid : other.point_uids) uid += 10000;
  map.Insert(other);  // the snippet 0.2 s before has left the window, the one 0.1 s before not
  CHECK(map.num_window_points() == 1200);
  map.Insert(later(other, 100000));  // now both copies of the first points have left
  CHECK(map.num_window_points() == 600);
}

TEST_CASE(
    "PointMap: points that left the window are recalled near the newest camera, one per "
    "5 cm voxel",
    "[mapping]") {
  oracle::PointPruningOptions options = Options();
  options.window_s = 1.0;
  options.recall_radius_m = 4.0;
  const aria::Snippet room = BoxRoomSnippet(100);
  // A snippet 10 s later, without points, with the rig at `x`.
  const auto empty_at = [&](double x) {
    aria::Snippet s = room;
    s.timestamps_us = {10000000, 10100000};
    for (geometry::Rigid3d& T : s.T_world_rig) T.translation.x() = x;
    s.points_world.clear();
    s.point_uids.clear();
    return s;
  };
  // Brute force: the room's points, the first of each 5 cm voxel, within 4 m of (2, 2, 1.5).
  std::map<std::array<int64_t, 3>, Vector3f> first;
  for (const Vector3f& p : room.points_world) {
    first.try_emplace({static_cast<int64_t>(std::floor(p.x() / 0.05)),
                       static_cast<int64_t>(std::floor(p.y() / 0.05)),
                       static_cast<int64_t>(std::floor(p.z() / 0.05))},
                      p);
  }
  const Vector3d wall(0.05, 2, 1.2);
  double nearest = std::numeric_limits<double>::infinity();
  for (const auto& [key, p] : first)
    nearest = std::min(nearest, (p.cast<double>() - wall).squaredNorm());

  PointMap map(options);
  map.Insert(room);
  map.Insert(empty_at(2.0));  // the room's snippet has left the window
  CHECK(map.num_recall_voxels() == first.size());
  CHECK(map.num_window_points() == first.size());  // all within 3.3 m of the camera
  CHECK(map.SquaredDistanceToPoints(wall, wall, 10.0) == Approx(nearest).epsilon(1e-6));
  map.Insert(empty_at(30.0));  // 26 m away: nothing within 4 m
  CHECK(map.num_window_points() == 0);
  options.recall_radius_m = 0;  // the window's points only
  PointMap window_only(options);
  window_only.Insert(room);
  window_only.Insert(empty_at(2.0));
  CHECK(window_only.num_window_points() == 0);
  CHECK(window_only.num_recall_voxels() == 0);
}

TEST_CASE("PointMap: the same snippets give the same map bytes; it saves as OctoMap .bt",
          "[mapping]") {
  testing::TempDir dir;
  const aria::Snippet snippet = BoxRoomSnippet(500);
  PointMap a(Options()), b(Options());
  a.Insert(snippet);
  b.Insert(snippet);
  a.Save(dir.path() + "/a.bt");
  b.Save(dir.path() + "/b.bt");
  const std::string bytes = ReadFile(dir.path() + "/a.bt");
  CHECK(bytes == ReadFile(dir.path() + "/b.bt"));
  CHECK(bytes.rfind("# Octomap OcTree binary file", 0) == 0);
}

TEST_CASE("PointMap: a copy is the same map and grows on its own", "[mapping]") {
  testing::TempDir dir;
  PointMap original(Options());
  original.Insert(BoxRoomSnippet(300));
  PointMap copy(original);
  const Vector3d centre(2, 2, 1.2), wall(0.05, 2, 1.2);
  CHECK(copy.num_window_points() == original.num_window_points());
  CHECK(copy.At(centre) == original.At(centre));
  CHECK(copy.SquaredDistanceToPoints(wall, wall, 1.0) ==
        original.SquaredDistanceToPoints(wall, wall, 1.0));
  original.Save(dir.path() + "/original.bt");
  copy.Save(dir.path() + "/copy.bt");
  CHECK(ReadFile(dir.path() + "/copy.bt") == ReadFile(dir.path() + "/original.bt"));
  // A later snippet with a point of its own goes into the copy only.
  aria::Snippet later = BoxRoomSnippet(300);
  later.timestamps_us = {200000, 300000};
  later.point_uids.push_back(1000000);
  later.points_world.push_back(Vector3f(2, 2, 0.8));
  copy.Insert(later);
  CHECK(copy.num_window_points() == original.num_window_points() + 1);
  CHECK(copy.SquaredDistanceToPoints(centre, centre, 10.0) == Approx(0.16).epsilon(1e-6));
  CHECK(original.SquaredDistanceToPoints(centre, centre, 10.0) > 0.5);
}

TEST_CASE("PointMap: snippets without frames or with non-finite points are refused", "[mapping]") {
  PointMap map(Options());
  aria::Snippet snippet = BoxRoomSnippet(10);
  snippet.points_world[3].x() = NAN;
  CHECK_THROWS_WITH(map.Insert(snippet), Catch::Contains("point 3 not finite"));
  snippet.T_world_rig.clear();
  CHECK_THROWS_WITH(map.Insert(snippet), Catch::Contains("no frames"));
  oracle::PointPruningOptions bad = Options();
  bad.map_resolution_m = 0;
  CHECK_THROWS_WITH(PointMap(bad), Catch::Contains("map_resolution_m"));
}

// Each point rule on hand-placed candidates in the box room, looking towards +x.
TEST_CASE("PointRules: each rule rejects the candidate it is for, with its reason", "[mapping]") {
  PointMap map(Options());
  map.Insert(BoxRoomSnippet(4000));
  oracle::CandidateOptions candidates;
  candidates.points = Options();
  const oracle::CandidateRules rules =
      PointRules(map, Eigen::AlignedBox3d(Vector3d(0, 0, 0), Vector3d(4, 4, 2.5)), candidates);
  const Vector3d reference(2, 2, 1.5);
  const auto reason = [&](const Vector3d& centre, const Eigen::Matrix3d& R) {
    const geometry::Rigid3d T_world_cam(Eigen::Quaterniond(R), centre);
    for (const auto& rule : rules) {
      if (!rule->Accept(T_world_cam, reference)) return rule->reason();
    }
    return oracle::RejectionReason::kNone;
  };
  // RDF camera looking along +x: z_cam = +x, x_cam = -y, y_cam = -z.
  Eigen::Matrix3d look_x;
  look_x.col(0) = Vector3d(0, -1, 0);
  look_x.col(1) = Vector3d(0, 0, -1);
  look_x.col(2) = Vector3d(1, 0, 0);
  using R = oracle::RejectionReason;
  CHECK(reason(Vector3d(2.5, 2.2, 1.4), look_x) == R::kNone);
  CHECK(reason(Vector3d(6, 2, 1.4), look_x) == R::kOutsideOccupancy);
  CHECK(reason(Vector3d(2, 2, 0.1), look_x) == R::kOutsideFloorCeiling);
  CHECK(reason(Vector3d(2, 2, 2.45), look_x) == R::kOutsideFloorCeiling);
  CHECK(reason(Vector3d(-0.2, 2, 1.4), look_x) == R::kOutsideOccupancy);  // behind the wall
  CHECK(reason(Vector3d(0.12, 2, 1.4), -look_x) == R::kTooCloseToPoints);
  CHECK(reason(Vector3d(3.7, 2, 1.4), look_x) == R::kFacingSurface);  // 0.3 m from the wall x = 4

  // A snippet that sees one wall has bounds too thin for a shell; the map's window holds the
  // room, so a centre inside it passes the free-space rule, and one outside the room does not.
  const oracle::CandidateRules thin_rules =
      PointRules(map, Eigen::AlignedBox3d(Vector3d(3.9, 0, 0), Vector3d(4, 4, 2.5)), candidates);
  const auto thin_reason = [&](const Vector3d& centre) {
    const geometry::Rigid3d T_world_cam(Eigen::Quaterniond(look_x), centre);
    for (const auto& rule : thin_rules) {
      if (!rule->Accept(T_world_cam, reference)) return rule->reason();
    }
    return oracle::RejectionReason::kNone;
  };
  CHECK(thin_reason(Vector3d(2.5, 2.2, 1.4)) == R::kNone);
  CHECK(thin_reason(Vector3d(6, 2, 1.4)) == R::kOutsideOccupancy);
  CHECK((map.PointBounds().min() - Vector3d(0, 0, 0)).norm() < 1e-3);
  CHECK((map.PointBounds().max() - Vector3d(4, 4, 2.5)).norm() < 1e-3);

  // With points on the wall x = 4 only, no ray crosses the room's other half.
  aria::Snippet far_wall = BoxRoomSnippet(4000);
  std::vector<Vector3f> kept_points;
  std::vector<uint64_t> kept_uids;
  for (size_t i = 0; i < far_wall.points_world.size(); ++i) {
    if (far_wall.points_world[i].x() != 4.0f) continue;
    kept_points.push_back(far_wall.points_world[i]);
    kept_uids.push_back(far_wall.point_uids[i]);
  }
  far_wall.points_world = kept_points;
  far_wall.point_uids = kept_uids;
  PointMap partial(Options());
  partial.Insert(far_wall);
  const oracle::CandidateRules partial_rules =
      PointRules(partial, Eigen::AlignedBox3d(Vector3d(0, 0, 0), Vector3d(4, 4, 2.5)), candidates);
  const geometry::Rigid3d unobserved(Eigen::Quaterniond(look_x), Vector3d(0.5, 0.5, 1.4));
  oracle::RejectionReason partial_reason = R::kNone;
  for (const auto& rule : partial_rules) {
    if (!rule->Accept(unobserved, reference)) {
      partial_reason = rule->reason();
      break;
    }
  }
  CHECK(partial_reason == R::kUnobservedSpace);
}

// The point rules against the mesh rules on a real (synthetic) scene, snippet by snippet as a
// recording is replayed: the same shells, pruned by each. The unsafe views the mesh rejects
// (clearance, path) must be rejected from the points too in most cases, and most mesh-kept views
// kept. Figures over many scenes: docs/guidance.md.
TEST_CASE("PointRules: on a synthetic scene they reject what the mesh rejects as unsafe",
          "[mapping]") {
  const aria::AriaScene scene = aria::LoadAriaScene(testing::SmallSyntheticScene());
  const geometry::TriangleMesh mesh = geometry::ReadPly(*scene.mesh_path);
  const geometry::MeshRaycaster raycaster(mesh);
  const aria::Snippetizer snippetizer(scene, aria::SnippetOptions{});
  oracle::CandidateOptions options;
  PointMap map(options.points);
  int unsafe = 0, unsafe_rejected = 0, kept = 0, kept_too = 0;
  for (int i = 0; i < snippetizer.num_snippets(); ++i) {
    const aria::Snippet snippet = snippetizer.Make(i);
    const oracle::CandidateSet by_mesh =
        oracle::GenerateSnippetCandidates(snippet, raycaster, options);
    const oracle::CandidateSet by_points =
        mapping::GeneratePointPrunedCandidates(&map, snippet, options);
    REQUIRE(by_points.shell.size() == by_mesh.shell.size());
    for (size_t d = 0; d < by_mesh.shell.size(); ++d) {
      REQUIRE(by_points.shell[d].T_world_cam.translation ==
              by_mesh.shell[d].T_world_cam.translation);
      const oracle::RejectionReason mesh_reason = by_mesh.shell[d].rejection;
      const bool points_reject = by_points.shell[d].rejection != oracle::RejectionReason::kNone &&
                                 by_points.shell[d].rejection != oracle::RejectionReason::kOverCap;
      if (mesh_reason == oracle::RejectionReason::kTooCloseToMesh ||
          mesh_reason == oracle::RejectionReason::kPathCollision) {
        ++unsafe;
        unsafe_rejected += points_reject;
      } else if (mesh_reason == oracle::RejectionReason::kNone ||
                 mesh_reason == oracle::RejectionReason::kOverCap) {
        ++kept;
        kept_too += !points_reject;
      }
    }
  }
  INFO("unsafe " << unsafe << ", rejected from the points " << unsafe_rejected << "; mesh-kept "
                 << kept << ", kept from the points " << kept_too);
  REQUIRE(unsafe > 20);
  REQUIRE(kept > 20);
  CHECK(static_cast<double>(unsafe_rejected) / unsafe >= 0.9);
  CHECK(static_cast<double>(kept_too) / kept >= 0.5);
}

// Rejection reasons of every draw, and the kept draws: what a candidate set decides.
std::vector<int> Decisions(const oracle::CandidateSet& set) {
  std::vector<int> decisions;
  for (const oracle::Candidate& c : set.shell) decisions.push_back(static_cast<int>(c.rejection));
  decisions.insert(decisions.end(), set.kept.begin(), set.kept.end());
  return decisions;
}

TEST_CASE(
    "RecordingPointPruning: an episode state is pruned against the map before its start and "
    "never enters the recording's map",
    "[mapping]") {
  const aria::AriaScene scene = aria::LoadAriaScene(testing::SmallSyntheticScene());
  const aria::Snippetizer snippetizer(scene, aria::SnippetOptions{});
  REQUIRE(snippetizer.num_snippets() >= 3);
  const oracle::CandidateOptions options;
  const aria::Snippet s0 = snippetizer.Make(0), s1 = snippetizer.Make(1), s2 = snippetizer.Make(2);
  // A state of the episode from s1: its points and a dense cloud of "captured" points around the
  // rig's place in s2, which would turn s2's candidates away if they reached the recording's map.
  aria::Snippet state = s1;
  state.episode_start = 1;
  state.episode_step = 1;
  state.index = aria::EpisodeSnippetIndex(1, 1);
  Rng rng(5);
  const Eigen::Vector3d around = s2.last_T_world_rig().translation;
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector3d p =
        around +
        Eigen::Vector3d(rng.Uniform(-1.5, 1.5), rng.Uniform(-1.5, 1.5), rng.Uniform(-1, 1));
    state.points_world.push_back(p.cast<float>());
    state.point_uids.push_back((uint64_t{1} << 40) + i);
    state.inv_dist_std.push_back(1.0f);
    state.dist_std.push_back(0.01f);
    state.num_observations.push_back(3);
  }

  // By hand: the recording's maps, and R_k on a copy of the map before its start.
  PointMap before_s1(options.points);
  GeneratePointPrunedCandidates(&before_s1, s0, options);
  PointMap walk_state = before_s1;
  const oracle::CandidateSet state_reference =
      GeneratePointPrunedCandidates(&walk_state, state, options);
  PointMap recording = before_s1;
  GeneratePointPrunedCandidates(&recording, s1, options);
  PointMap contaminated = recording;
  contaminated.Insert(state);
  const oracle::CandidateSet s2_reference = GeneratePointPrunedCandidates(&recording, s2, options);
  // The test can fail: a map the state had entered would decide s2's draws otherwise.
  REQUIRE(Decisions(GeneratePointPrunedCandidates(&contaminated, s2, options)) !=
          Decisions(s2_reference));

  RecordingPointPruning pruning(options, true);
  pruning.Candidates(s0);
  pruning.Candidates(s1);
  CHECK(pruning.HasWalkMap(1));
  CHECK(Decisions(pruning.Candidates(state)) == Decisions(state_reference));
  CHECK(Decisions(pruning.Candidates(s2)) == Decisions(s2_reference));
  CHECK(Decisions(pruning.Candidates(state)) == Decisions(state_reference));  // after s2 too

  // Without the walk's maps: R_k alone, and still nothing reaches the recording.
  RecordingPointPruning alone(options, false);
  alone.Candidates(s0);
  alone.Candidates(s1);
  PointMap empty(options.points);
  CHECK(Decisions(alone.Candidates(state)) ==
        Decisions(GeneratePointPrunedCandidates(&empty, state, options)));
  CHECK_FALSE(alone.HasWalkMap(1));
  CHECK(Decisions(alone.Candidates(s2)) == Decisions(s2_reference));
}

}  // namespace
}  // namespace nbv::mapping
