// SPDX-License-Identifier: Apache-2.0
// End-to-end runs of the nbv_scene executable on scenes written to disk.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "geometry/ply_io.h"
#include "tests/support/aria_fixtures.h"
#include "tests/support/synthetic_scene.h"
#include "tests/support/temp_dir.h"
#include "util/atomic_file.h"

namespace nbv {
namespace {

using testing::RunCommand;
using testing::TempDir;

nlohmann::json Info(const std::string& arguments) {
  std::string output;
  const int code = RunCommand(testing::BinDir() + "/nbv_scene info " + arguments, &output, false);
  INFO(output);
  REQUIRE(code == 0);
  return nlohmann::json::parse(output);
}

TEST_CASE("nbv_scene info: ASE layout figures", "[cli]") {
  TempDir dir;
  testing::WriteAseFixture(dir.File("1234"));
  const nlohmann::json info = Info(dir.File("1234"));
  CHECK(info["scene_id"] == "1234");
  CHECK(info["layout"] == "ase");
  CHECK(info["trajectory_rows"] == 45);
  CHECK(info["duration_s"].get<double>() == Approx(4.4));
  CHECK(info["points"] == 60);
  CHECK(info["observations"] == 120);
  CHECK(info["snippets"] == 3);
  CHECK(info["point_source"] == "observations");
  CHECK(info["calibration_source"] == "ase-fixed-rgb");
  CHECK(info["mesh"]["vertices"] == 8);
  CHECK(info["mesh"]["faces"] == 12);
  CHECK(info["warnings"].empty());
  // Every fixture point is seen twice (left and right, consecutive frames); a third of the points
  // have dist_std 1 cm, the only ones inside MPS's nominal quality filter.
  const nlohmann::json& stats = info["semidense_statistics"];
  CHECK(stats["observations_per_point"]["mean"].get<double>() == Approx(2.0));
  CHECK(stats["observations_per_point"]["p90"].get<double>() == Approx(2.0));
  CHECK(stats["observations_per_point"]["max"].get<double>() == Approx(2.0));
  CHECK(stats["points_per_image"]["mean"].get<double>() == Approx(120.0 / 90.0));
  CHECK(stats["nominal_quality_fraction"].get<double>() == Approx(1.0 / 3.0));
  CHECK(stats["inv_dist_std_per_m"]["p50"].get<double>() == Approx(0.003));
  CHECK(stats["observation_distance_m"]["p50"].get<double>() > 0.0);
}

TEST_CASE("nbv_scene info: a synthetic scene's objects, per class, as its generator counted them",
          "[cli]") {
  const std::string scene = testing::SmallSyntheticScene();
  const nlohmann::json info = Info(scene);
  std::ifstream summary(scene + "/scene.json");
  const nlohmann::json generated = nlohmann::json::parse(summary);
  REQUIRE(generated["counts"]["objects"].get<int>() > 0);
  CHECK(info["entities"]["count"] == generated["counts"]["objects"]);
  int per_class = 0;
  for (const auto& [name, count] : info["entities"]["per_class"].items()) {
    CHECK(!name.empty());  // every generated object has a class
    per_class += count.get<int>();
  }
  CHECK(per_class == generated["counts"]["objects"].get<int>());
}

TEST_CASE("nbv_scene info: a bad object box exits non-zero naming the file and line", "[cli]") {
  TempDir dir;
  testing::WriteAseFixture(dir.File("1234"));
  WriteFileAtomically(
      dir.File("1234/scene_objects.csv"),
      "object_uid,timestamp[ns],t_wo_x[m],t_wo_y[m],t_wo_z[m],q_wo_w,q_wo_x,q_wo_y,q_wo_z\n"
      "4,-1,0,0,0,1,0,0,0\n");
  WriteFileAtomically(dir.File("1234/3d_bounding_box.csv"),
                      "object_uid,timestamp[ns],p_local_obj_xmin[m],p_local_obj_xmax[m],p_local_"
                      "obj_ymin[m],p_local_obj_ymax[m],p_local_obj_zmin[m],p_local_obj_zmax[m]\n"
                      "4,-1,0,0,0,1,0,1\n");
  std::string output;
  CHECK(RunCommand(testing::BinDir() + "/nbv_scene info " + dir.File("1234"), &output) != 0);
  CHECK_THAT(output, Catch::Contains("3d_bounding_box.csv:2") && Catch::Contains("extent"));
}

TEST_CASE("nbv_scene info: MPS layout, mesh given on the command line", "[cli]") {
  TempDir dir;
  testing::WriteMpsFixture(dir.File("mps"));
  testing::WriteAseFixture(dir.File("ase"));
  const nlohmann::json info =
      Info(dir.File("mps") + " --mesh " + dir.File("ase/scene_ply_ase.ply"));
  CHECK(info["layout"] == "mps");
  CHECK(info["trajectory_rows"] == 4401);
  CHECK(info["frames"] == 45);
  CHECK(info["resampled"] == true);
  CHECK(info["snippets"] == 3);
  CHECK(info["calibration_source"] == "online_calibration.jsonl");
  CHECK(info["cameras"].size() == 3);
  CHECK(info["mesh"]["faces"] == 12);
}

TEST_CASE("nbv_scene info: short scene and missing observations are reported", "[cli]") {
  TempDir dir;
  testing::FixtureOptions options;
  options.num_frames = 12;
  options.with_observations = false;
  options.with_mesh = false;
  testing::WriteAseFixture(dir.File("tiny"), options);
  const nlohmann::json info = Info(dir.File("tiny"));
  CHECK(info["snippets"] == 0);
  CHECK(info["point_source"] == "frustum");
  CHECK(info["mesh"].is_null());
  const std::string warnings = info["warnings"].dump();
  CHECK(warnings.find("shorter than one snippet") != std::string::npos);
  CHECK(warnings.find("semidense_observations") != std::string::npos);
}

TEST_CASE("nbv_scene info: a scene without a points file is summarised with a warning", "[cli]") {
  TempDir dir;
  testing::FixtureOptions options;
  options.with_observations = false;
  testing::WriteAseFixture(dir.File("nopoints"), options);
  std::filesystem::remove(dir.File("nopoints/semidense_points.csv.gz"));
  const nlohmann::json info = Info(dir.File("nopoints"));
  CHECK(info["trajectory_rows"] == 45);
  CHECK(info["points"] == 0);
  CHECK(info["mesh"]["faces"] == 12);
  CHECK(info["warnings"].dump().find("no semidense_points.csv.gz") != std::string::npos);
  // Commands that need P_t still refuse, naming the directory.
  std::string output;
  CHECK(RunCommand(testing::BinDir() + "/nbv_scene snippet " + dir.File("nopoints") +
                       " --index 0 --out " + dir.File("p.ply"),
                   &output) == 1);
  CHECK(output.find("nopoints: no semidense_points.csv.gz") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir.File("p.ply")));
}

TEST_CASE("nbv_scene snippet: writes P_t as a PLY point cloud", "[cli]") {
  TempDir dir;
  testing::WriteAseFixture(dir.File("5"));
  std::string output;
  const std::string out = dir.File("p0.ply");
  REQUIRE(RunCommand(
              testing::BinDir() + "/nbv_scene snippet " + dir.File("5") + " --index 0 --out " + out,
              &output) == 0);
  CHECK(geometry::ReadPly(out).num_vertices() == 35);
  CHECK(RunCommand(testing::BinDir() + "/nbv_scene snippet " + dir.File("5") + " --index 9 --out " +
                       dir.File("p9.ply"),
                   &output) != 0);
  CHECK(output.find("out of range") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir.File("p9.ply")));
}

TEST_CASE("nbv_scene: bad input exits non-zero naming the file and line", "[cli]") {
  TempDir dir;
  testing::WriteAseFixture(dir.File("bad"));
  testing::WriteText(
      dir.File("bad/trajectory.csv"),
      "graph_uid,tracking_timestamp_us,utc_timestamp_ns,tx_world_device,ty_world_device,"
      "tz_world_device,qx_world_device,qy_world_device,qz_world_device,qw_world_device\n"
      "s,0,-1,1,2,3,0,0,0,1\ns,1,-1,x,2,3,0,0,0,1\n");
  std::string output;
  CHECK(RunCommand(testing::BinDir() + "/nbv_scene info " + dir.File("bad"), &output) == 1);
  CHECK(output.find("trajectory.csv:3: column 'tx_world_device'") != std::string::npos);
  CHECK(RunCommand(testing::BinDir() + "/nbv_scene --help", &output) == 0);
  CHECK(output.find("info") != std::string::npos);
  CHECK(RunCommand(testing::BinDir() + "/nbv_scene", &output) != 0);
}

}  // namespace
}  // namespace nbv
