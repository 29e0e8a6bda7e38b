// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>
#include <filesystem>

#include "aria/scene.h"
#include "aria/semidense.h"
#include "aria/trajectory.h"
#include "tests/support/aria_fixtures.h"
#include "tests/support/temp_dir.h"
#include "util/atomic_file.h"
#include "util/errors.h"

namespace nbv::aria {
namespace {

using testing::TempDir;
using testing::WriteText;

const char kAseHeader[] =
    "graph_uid,tracking_timestamp_us,utc_timestamp_ns,tx_world_device,ty_world_device,tz_world_"
    "device,"
    "qx_world_device,qy_world_device,qz_world_device,qw_world_device\n";

TEST_CASE("Trajectory: ASE 10-column file", "[aria]") {
  TempDir dir;
  WriteText(
      dir.File("trajectory.csv"),
      std::string(kAseHeader) +
          "simulated,0,-1,1.5,3.8,1.4,0.17498913549,0.64200835397,-0.29180630147,0.68706124785\n"
          "simulated,100000,-1,1.6,3.8,1.4,0,0,0,1\n");
  const Trajectory trajectory = ReadTrajectoryCsv(dir.File("trajectory.csv"));
  REQUIRE(trajectory.poses.size() == 2);
  CHECK(trajectory.graph_uid == "simulated");
  CHECK(trajectory.poses[0].T_world_device.rotation.w() == Approx(0.68706124785).margin(1e-9));
  CHECK(trajectory.poses[0].T_world_device.rotation.x() == Approx(0.17498913549).margin(1e-9));
  CHECK(trajectory.poses[1].T_world_device.translation.x() == 1.6);
  CHECK_FALSE(trajectory.poses[0].gravity_world.has_value());
  CHECK_FALSE(trajectory.poses[0].quality_score.has_value());
  CHECK(trajectory.median_rate_hz() == Approx(10.0));
  CHECK(trajectory.duration_s() == Approx(0.1));
}

TEST_CASE("Trajectory: MPS columns, extras ignored, empty optional fields absent", "[aria]") {
  TempDir dir;
  testing::WriteMpsFixture(dir.File("mps"), {});
  const Trajectory trajectory = ReadTrajectoryCsv(dir.File("mps/slam/closed_loop_trajectory.csv"));
  CHECK(trajectory.poses.size() == 4401);
  CHECK(trajectory.median_rate_hz() == Approx(1000.0));
  const TrajectoryPose& pose = trajectory.poses[10];
  REQUIRE(pose.gravity_world.has_value());
  CHECK(pose.gravity_world->z() == -9.81);
  CHECK_FALSE(pose.linear_velocity_device.has_value());
  CHECK_FALSE(pose.angular_velocity_device.has_value());
  CHECK(pose.quality_score.value() == 1.0);
  // The fixture's device looks along world +Y with x pointing down.
  CHECK((pose.T_world_device.RotationMatrix().col(2) - Eigen::Vector3d::UnitY()).norm() < 1e-12);
  CHECK((pose.T_world_device.RotationMatrix().col(0) + Eigen::Vector3d::UnitZ()).norm() < 1e-12);
}

TEST_CASE("Trajectory: a gravity that is not about 1 g is refused, naming line and column",
          "[aria]") {
  TempDir dir;
  const std::string header =
      "tracking_timestamp_us,tx_world_device,ty_world_device,tz_world_device,qx_world_device,"
      "qy_world_device,qz_world_device,qw_world_device,gravity_x_world,gravity_y_world,"
      "gravity_z_world\n";
  WriteText(dir.File("y_up.csv"), header + "0,0,0,0,0,0,0,1,0,-9.81,0\n");
  CHECK(ReadTrajectoryCsv(dir.File("y_up.csv")).poses[0].gravity_world->y() == -9.81);
  for (const std::string gravity : {"0,0,0", "0,0,-9810", "0,nan,-9.81"}) {
    WriteText(dir.File("bad.csv"),
              header + "0,0,0,0,0,0,0,1,0,0,-9.81\n1000,0,0,0,0,0,0,1," + gravity + "\n");
    CHECK_THROWS_WITH(
        ReadTrajectoryCsv(dir.File("bad.csv")),
        Catch::Contains("bad.csv:3: column 'gravity_x_world'") && Catch::Contains("about 1 g"));
  }
}

TEST_CASE(
    "The world bound (scene.world_bound_m) refuses positions and points beyond it, naming "
    "line and column",
    "[aria]") {
  TempDir dir;
  WriteText(dir.File("t.csv"),
            std::string(kAseHeader) + "s,0,-1,1,2,3,0,0,0,1\ns,100000,-1,1,-250,3,0,0,0,1\n");
  CHECK(ReadTrajectoryCsv(dir.File("t.csv")).poses.size() == 2);  // default bound: 10 km
  CHECK_THROWS_WITH(ReadTrajectoryCsv(dir.File("t.csv"), 100.0),
                    Catch::Contains("t.csv:3: column 'ty_world_device'") &&
                        Catch::Contains("-250 m is beyond the world bound of 100 m") &&
                        Catch::Contains("scene.world_bound_m"));
  WriteText(dir.File("p.csv"),
            "uid,px_world,py_world,pz_world,inv_dist_std,dist_std\n1,0,0,0,0,0\n2,0,0,150,0,0\n");
  CHECK(ReadSemidensePoints(dir.File("p.csv")).size() == 2);
  CHECK_THROWS_WITH(ReadSemidensePoints(dir.File("p.csv"), 100.0),
                    Catch::Contains("p.csv:3: column 'pz_world'") &&
                        Catch::Contains("beyond the world bound of 100 m"));
  // A bound that is not one is refused before anything is read.
  SceneLoadOptions options;
  options.world_bound_m = 0;
  CHECK_THROWS_WITH(LoadAriaScene(dir.path(), options), Catch::Contains("scene.world_bound_m = 0"));
}

TEST_CASE("Trajectory: malformed files give file, line and column", "[aria]") {
  TempDir dir;
  WriteText(dir.File("nocol.csv"), "graph_uid,tracking_timestamp_us,tx_world_device\n");
  CHECK_THROWS_WITH(ReadTrajectoryCsv(dir.File("nocol.csv")),
                    Catch::Contains("nocol.csv:1") &&
                        Catch::Contains("missing required column 'ty_world_device'"));
  WriteText(dir.File("text.csv"),
            std::string(kAseHeader) + "s,0,-1,1,2,3,0,0,0,1\ns,100000,-1,1,two,3,0,0,0,1\n");
  CHECK_THROWS_WITH(ReadTrajectoryCsv(dir.File("text.csv")),
                    Catch::Contains("text.csv:3: column 'ty_world_device': not a number: 'two'"));
  WriteText(dir.File("nan.csv"), std::string(kAseHeader) + "s,0,-1,1,2,3,nan,0,0,1\n");
  CHECK_THROWS_WITH(ReadTrajectoryCsv(dir.File("nan.csv")),
                    Catch::Contains("nan.csv:2: column 'qx_world_device': non-finite pose"));
  WriteText(dir.File("empty.csv"), "");
  CHECK_THROWS_WITH(ReadTrajectoryCsv(dir.File("empty.csv")),
                    Catch::Contains("empty.csv") && Catch::Contains("empty"));
  WriteText(dir.File("header.csv"), kAseHeader);
  CHECK_THROWS_WITH(ReadTrajectoryCsv(dir.File("header.csv")), Catch::Contains("no rows"));
  WriteText(dir.File("order.csv"),
            std::string(kAseHeader) + "s,5,-1,1,2,3,0,0,0,1\ns,5,-1,1,2,3,0,0,0,1\n");
  CHECK_THROWS_WITH(ReadTrajectoryCsv(dir.File("order.csv")),
                    Catch::Contains("order.csv:3") && Catch::Contains("increase"));
}

TEST_CASE("Semi-dense points and observations: columns by name, gzip, errors", "[aria]") {
  TempDir dir;
  WriteText(dir.File("p.csv.gz"),
            "uid,graph_uid,px_world,py_world,pz_world,inv_dist_std,dist_std,num_observations\n"
            "25,g,-2.009920,-1.545991,-1.272240,0.007649,0.061433,7\n26,g,1,2,3,0.001,0.01,\n");
  const std::vector<SemidensePoint> points = ReadSemidensePoints(dir.File("p.csv.gz"));
  REQUIRE(points.size() == 2);
  CHECK(points[0].uid == 25);
  CHECK(points[0].p_world.x() == -2.009920);
  CHECK(points[0].inv_dist_std == 0.007649f);
  CHECK(points[0].num_observations == 7);
  CHECK(points[1].num_observations == SemidensePoint::kUnknownObservations);

  WriteText(dir.File("dup.csv"),
            "uid,px_world,py_world,pz_world,inv_dist_std,dist_std\n1,0,0,0,0,0\n1,1,1,1,0,0\n");
  CHECK_THROWS_WITH(ReadSemidensePoints(dir.File("dup.csv")),
                    Catch::Contains("dup.csv:3") && Catch::Contains("duplicate uid"));
  WriteText(dir.File("inf.csv"),
            "uid,px_world,py_world,pz_world,inv_dist_std,dist_std\n1,0,inf,0,0,0\n");
  CHECK_THROWS_WITH(ReadSemidensePoints(dir.File("inf.csv")),
                    Catch::Contains("column 'py_world': non-finite"));
  // Values no reader may accept silently, each named by file, line and column.
  const std::string header =
      "uid,px_world,py_world,pz_world,inv_dist_std,dist_std,num_observations\n";
  const std::vector<std::pair<std::string, std::string>> bad_rows = {
      {"1,0,0,0,nan,0.01,3", "column 'inv_dist_std'"},
      {"1,0,0,0,0.01,-0.5,3", "column 'dist_std'"},
      {"1,0,0,0,0.01,inf,3", "column 'dist_std'"},
      {"1,0,0,0,0.01,1e300,3", "column 'dist_std'"},  // finite, but infinite as float
      {"1,0,0,0,1e39,0.01,3", "column 'inv_dist_std'"},
      {"1,0,0,1e30,0.01,0.01,3", "column 'pz_world'"},
      {"1,0,0,0,0.01,0.01,1e12", "column 'num_observations'"},
      {"1,0,0,0,0.01,0.01,2.5", "column 'num_observations'"}};
  for (const auto& [row, column] : bad_rows) {
    INFO(row);
    WriteText(dir.File("bad.csv"), header + "0,0,0,0,0.01,0.01,1\n" + row + "\n");
    CHECK_THROWS_WITH(ReadSemidensePoints(dir.File("bad.csv")),
                      Catch::Contains("bad.csv:3") && Catch::Contains(column));
  }
  WriteText(dir.File("bad_obs.csv"),
            "uid,frame_tracking_timestamp_us,camera_serial,u,v\n5,200,camB,nan,2.5\n");
  CHECK_THROWS_WITH(ReadSemidenseObservations(dir.File("bad_obs.csv")),
                    Catch::Contains("bad_obs.csv:2") && Catch::Contains("column 'u'"));

  WriteText(dir.File("o.csv"),
            "uid,frame_tracking_timestamp_us,camera_serial,u,v\n5,200,camB,1.5,2.5\n4,100,camA,3,"
            "4\n5,100,camB,0,0\n");
  const Observations observations = ReadSemidenseObservations(dir.File("o.csv"));
  REQUIRE(observations.rows.size() == 3);
  CHECK(observations.camera_serials == std::vector<std::string>{"camB", "camA"});
  CHECK(observations.rows[0].timestamp_us == 100);  // sorted by time, then uid
  CHECK(observations.rows[0].uid == 4);
  CHECK(observations.rows[2].u == 1.5f);

  // With a calibration that names serials: unknown cameras and pixels outside the image are
  // refused naming line and column; the image edge (-0.5, W - 0.5) is inside.
  geometry::CameraCalibration camA;
  camA.serial_number = "camA";
  camA.model = geometry::CameraModel::Pinhole(100, 100, 4.5, 3.5, 10, 8);
  const std::vector<geometry::CameraCalibration> cameras = {camA};
  const std::string obs_header = "uid,frame_tracking_timestamp_us,camera_serial,u,v\n";
  WriteText(dir.File("edge.csv"), obs_header + "1,0,camA,-0.5,7.5\n2,0,camA,9.5,-0.5\n");
  CHECK(ReadSemidenseObservations(dir.File("edge.csv"), cameras).rows.size() == 2);
  const std::vector<std::pair<std::string, std::string>> bad_observations = {
      {"1,0,camB,1,1", "column 'camera_serial'"},
      {"1,0,camA,9.6,1", "column 'u'"},
      {"1,0,camA,1,-0.7", "column 'v'"}};
  for (const auto& [row, column] : bad_observations) {
    INFO(row);
    WriteText(dir.File("obs.csv"), obs_header + "1,0,camA,1,1\n" + row + "\n");
    CHECK_THROWS_WITH(ReadSemidenseObservations(dir.File("obs.csv"), cameras),
                      Catch::Contains("obs.csv:3") && Catch::Contains(column));
    CHECK_NOTHROW(ReadSemidenseObservations(dir.File("obs.csv")));  // no serials: unchecked
  }

  // A truncated gzip stream.
  std::string many = "uid,frame_tracking_timestamp_us,camera_serial,u,v\n";
  for (int i = 0; i < 50000; ++i)
    many += std::to_string(i) + "," + std::to_string(i * 37) + ",cam,1.25,2.5\n";
  WriteText(dir.File("full.csv.gz"), many);
  const std::string bytes = ReadFile(dir.File("full.csv.gz"));
  WriteText(dir.File("semidense_observations_cut.csv"), bytes.substr(0, bytes.size() * 2 / 3));
  CHECK_THROWS_WITH(
      ReadSemidenseObservations(dir.File("semidense_observations_cut.csv")),
      Catch::Contains("semidense_observations_cut.csv:") && Catch::Contains("truncated"));
}

TEST_CASE("LoadAriaScene: ASE and MPS layouts", "[aria]") {
  TempDir dir;
  testing::WriteAseFixture(dir.File("4242"));
  const AriaScene ase = LoadAriaScene(dir.File("4242"));
  CHECK(ase.scene_id == "4242");
  CHECK(ase.layout == "ase");
  CHECK(ase.trajectory.poses.size() == 45);
  CHECK(ase.points.size() == 60);
  CHECK(ase.observations.rows.size() == 120);
  CHECK(ase.calibration_source == "ase-fixed-rgb");
  REQUIRE(ase.mesh_path.has_value());
  CHECK(*ase.mesh_path == dir.File("4242/scene_ply_4242.ply"));

  testing::WriteMpsFixture(dir.File("mps_run"));
  const AriaScene mps = LoadAriaScene(dir.File("mps_run"));
  CHECK(mps.layout == "mps");
  CHECK(mps.calibration_source == "online_calibration.jsonl");
  CHECK(mps.cameras.size() == 3);
  CHECK(mps.points.size() == 60);
  CHECK(mps.points[0].num_observations == 2);
  CHECK_FALSE(mps.mesh_path.has_value());
  CHECK(mps.RgbCamera().label == "camera-rgb");
  // A calibration without an RGB camera is refused where the RGB camera is needed, not replaced by
  // another camera of the rig.
  AriaScene no_rgb = mps;
  for (geometry::CameraCalibration& camera : no_rgb.cameras) camera.label = "camera-slam-left";
  CHECK_THROWS_WITH(no_rgb.RgbCamera(),
                    Catch::Contains("online_calibration.jsonl") &&
                        Catch::Contains("no camera labelled camera-rgb") &&
                        Catch::Contains("camera-slam-left"));

  // An MPS recording without its calibration is refused, naming the folder (ASE has a fixed one).
  std::filesystem::remove(dir.File("mps_run/slam/online_calibration.jsonl"));
  CHECK_THROWS_WITH(LoadAriaScene(dir.File("mps_run")),
                    Catch::Contains("mps_run") && Catch::Contains("no online_calibration.jsonl"));

  CHECK_THROWS_WITH(LoadAriaScene(dir.File("missing")), Catch::Contains("not a directory"));
  testing::TempDir empty;
  CHECK_THROWS_WITH(LoadAriaScene(empty.path()), Catch::Contains("no trajectory.csv"));
  CHECK_THROWS_WITH(LoadAriaScene(dir.File("4242"), {dir.File("nope.ply")}),
                    Catch::Contains("mesh file not found"));
}

}  // namespace
}  // namespace nbv::aria
