// SPDX-License-Identifier: Apache-2.0
#include "aria/mps_export.h"

#include <catch2/catch.hpp>
#include <filesystem>

#include "aria/snippetizer.h"
#include "tests/support/aria_fixtures.h"
#include "tests/support/temp_dir.h"

namespace nbv::aria {
namespace {

// The exported folder is read by the MPS path of the scene loader (another reader than the
// ASE one that read the source), and must give the same recording back.
TEST_CASE("WriteMpsLayout: an ASE scene written as MPS loads back as the same recording",
          "[aria]") {
  testing::TempDir dir;
  testing::WriteAseFixture(dir.File("ase"));
  const AriaScene ase = LoadAriaScene(dir.File("ase"));
  WriteMpsLayout(ase, dir.File("mps"));
  CHECK_FALSE(std::filesystem::exists(dir.File("mps/slam/scene_ply_mps.ply")));
  const AriaScene mps = LoadAriaScene(dir.File("mps"));
  CHECK(mps.layout == "mps");
  CHECK_FALSE(mps.mesh_path.has_value());
  // 1 kHz over the same span: 44 periods of 100 ms, 1000 rows each, plus the last.
  REQUIRE(mps.trajectory.poses.size() == 44 * 100 + 1);
  CHECK(mps.trajectory.poses.front().timestamp_us == ase.trajectory.poses.front().timestamp_us);
  // Halfway between two source poses, the position is their mean.
  const Eigen::Vector3d mid = 0.5 * (ase.trajectory.poses[3].T_world_device.translation +
                                     ase.trajectory.poses[4].T_world_device.translation);
  CHECK((mps.trajectory.poses[350].T_world_device.translation - mid).norm() < 1e-8);
  REQUIRE(mps.points.size() == ase.points.size());
  for (size_t i = 0; i < ase.points.size(); ++i) {
    CHECK(mps.points[i].uid == ase.points[i].uid);
    CHECK((mps.points[i].p_world - ase.points[i].p_world).norm() < 1e-6);
  }
  CHECK(mps.observations.rows.size() == ase.observations.rows.size());
  CHECK(mps.RgbCamera().model.params() == ase.RgbCamera().model.params());
  CHECK(mps.RgbCamera().model.width() == ase.RgbCamera().model.width());
  CHECK(mps.RgbCamera().model.valid_radius_px() == ase.RgbCamera().model.valid_radius_px());
  // Resampled to 10 Hz, the snippets hold the same frames and points.
  const Snippetizer from_ase(ase, SnippetOptions{}), from_mps(mps, SnippetOptions{});
  REQUIRE(from_mps.num_snippets() == from_ase.num_snippets());
  for (int s = 0; s < from_ase.num_snippets(); ++s) {
    const Snippet a = from_ase.Make(s), b = from_mps.Make(s);
    CHECK(a.timestamps_us == b.timestamps_us);
    CHECK(a.point_uids == b.point_uids);
    CHECK((a.last_T_world_rig().translation - b.last_T_world_rig().translation).norm() < 1e-8);
  }
}

TEST_CASE("WriteMpsLayout: refuses a trajectory rate outside 10 Hz to 1 MHz", "[aria]") {
  testing::TempDir dir;
  testing::WriteAseFixture(dir.File("ase"));
  const AriaScene ase = LoadAriaScene(dir.File("ase"));
  CHECK_THROWS_WITH(WriteMpsLayout(ase, dir.File("mps"), 1.0), Catch::Contains("10 <= rate"));
}

}  // namespace
}  // namespace nbv::aria
