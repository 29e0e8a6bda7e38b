// SPDX-License-Identifier: Apache-2.0
#include "scene_gen/scene_generator.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <map>
#include <unordered_map>

#include "aria/calibration.h"
#include "aria/scene.h"
#include "aria/snippetizer.h"
#include "geometry/mesh_raycaster.h"
#include "geometry/ply_io.h"
#include "scene_gen/scene_layout.h"
#include "tests/support/temp_dir.h"
#include "util/atomic_file.h"
#include "util/errors.h"
#include "util/parameters.h"
#include "util/random.h"

namespace nbv::scene_gen {
namespace {

namespace fs = std::filesystem;

SceneGeneratorOptions SmallScene(int threads = 2) {
  SceneGeneratorOptions options;
  options.layout.floor_plan.num_rooms = 3;
  options.walk.duration_s = 15.0;
  options.slam.num_threads = threads;
  return options;
}

// One scene shared by the tests of this file (generation takes a few seconds).
const std::string& SharedScene() {
  static testing::TempDir dir;
  static const std::string path = [] {
    GenerateScene(SmallScene(), 11, dir.File("11"));
    return dir.File("11");
  }();
  return path;
}

TEST_CASE("nbv_sim scene: readable by the Aria reader with sensible figures", "[scene_gen]") {
  const aria::AriaScene scene = aria::LoadAriaScene(SharedScene());
  CHECK(scene.layout == "ase");
  CHECK(scene.calibration_source == "calibration.json");
  CHECK(scene.warnings.empty());
  CHECK(scene.trajectory.poses.size() == 150);
  CHECK(scene.points.size() > 5000);
  const aria::Snippetizer snippetizer(scene, aria::SnippetOptions{});
  CHECK(snippetizer.num_snippets() == 14);
  CHECK(snippetizer.unmatched_observations() == 0);
  // Every point has at least min_observations observations.
  std::unordered_map<uint64_t, int> count;
  for (const auto& row : scene.observations.rows) ++count[row.uid];
  for (const auto& point : scene.points) CHECK(count[point.uid] >= 3);
  const aria::Snippet snippet = snippetizer.Make(5);
  CHECK(snippet.num_points() > 1000);
  const geometry::TriangleMesh mesh = geometry::ReadPly(*scene.mesh_path);
  CHECK(mesh.num_faces() > 20000);
  CHECK(mesh.num_faces() < 500000);
  // Many small faces on objects, few large ones: the median face is much smaller than the largest.
  std::vector<double> areas;
  for (size_t f = 0; f < mesh.num_faces(); ++f) areas.push_back(mesh.FaceArea(f));
  std::nth_element(areas.begin(), areas.begin() + areas.size() / 2, areas.end());
  CHECK(areas[areas.size() / 2] < 0.01);
  CHECK(*std::max_element(areas.begin(), areas.end()) > 0.1);
}

TEST_CASE("nbv_sim scene: layout.furnished=false gives the rooms' shell only, and a walk",
          "[scene_gen]") {
  SceneGeneratorOptions options = SmallScene();
  ParameterSet parameters;
  RegisterParameters(&options, &parameters);
  parameters.Set("layout.furnished=false");
  Rng rng(3);
  const SceneGeometry empty = BuildSceneGeometry(options.layout, &rng);
  CHECK(empty.objects.empty());
  CHECK(empty.footprints.empty());
  for (const Material material : empty.builder.face_materials())
    CHECK((material == Material::kWall || material == Material::kFloor ||
           material == Material::kCeiling));
  testing::TempDir dir;
  GenerateScene(options, 3, dir.File("3"));
  const aria::AriaScene scene = aria::LoadAriaScene(dir.File("3"));
  CHECK(scene.trajectory.poses.size() == 150);
  CHECK(scene.points.size() > 500);  // walls, floor, ceiling and their outlines
}

TEST_CASE("nbv_sim scene: the walk keeps 0.3 m clearance and stays indoors", "[scene_gen]") {
  const aria::AriaScene scene = aria::LoadAriaScene(SharedScene());
  const geometry::TriangleMesh mesh = geometry::ReadPly(*scene.mesh_path);
  const geometry::MeshRaycaster raycaster(mesh);
  const Eigen::AlignedBox3f bounds = mesh.Bounds();
  double walked = 0;
  for (size_t i = 0; i < scene.trajectory.poses.size(); ++i) {
    const Eigen::Vector3d p = scene.trajectory.poses[i].T_world_device.translation;
    CHECK(raycaster.Distance(p) >= 0.3);
    CHECK(bounds.contains(p.cast<float>()));
    CHECK(p.z() > 1.45);
    CHECK(p.z() < 1.8);
    // Upright device: x points down (within 45 deg).
    CHECK(scene.trajectory.poses[i].T_world_device.RotationMatrix().col(0).z() < -0.7);
    if (i > 0) {
      const double step = (p - scene.trajectory.poses[i - 1].T_world_device.translation).norm();
      CHECK(step < 0.2);  // below 2 m/s: no teleports
      walked += step;
    }
  }
  CHECK(walked > 3.0);
}

TEST_CASE("nbv_sim scene: semi-dense points lie on the mesh within their noise", "[scene_gen]") {
  const aria::AriaScene scene = aria::LoadAriaScene(SharedScene());
  const geometry::TriangleMesh mesh = geometry::ReadPly(*scene.mesh_path);
  const geometry::MeshRaycaster raycaster(mesh);
  std::vector<double> distances;
  int outside_noise = 0;
  for (const aria::SemidensePoint& point : scene.points) {
    const double distance = raycaster.Distance(point.p_world);
    distances.push_back(distance);
    if (distance > 4.0 * point.dist_std + 0.005) ++outside_noise;
    CHECK(point.inv_dist_std > 0);
    CHECK(point.dist_std > 0);
  }
  std::nth_element(distances.begin(), distances.begin() + distances.size() / 2, distances.end());
  CHECK(distances[distances.size() / 2] < 0.02);
  CHECK(outside_noise <= static_cast<int>(scene.points.size() / 1000));
  // inv_dist_std mostly below 0.01, as in real MPS output.
  const auto low =
      std::count_if(scene.points.begin(), scene.points.end(), [](const aria::SemidensePoint& p) {
        return p.inv_dist_std < 0.01f;
      });
  CHECK(low > 0.9 * scene.points.size());
}

TEST_CASE("nbv_sim scene: every observation projects back to its point within a pixel",
          "[scene_gen]") {
  const aria::AriaScene scene = aria::LoadAriaScene(SharedScene());
  std::map<std::string, const geometry::CameraCalibration*> camera_of;
  for (const auto& camera : scene.cameras) camera_of[camera.serial_number] = &camera;
  std::unordered_map<int64_t, geometry::Rigid3d> pose_at;
  for (const auto& pose : scene.trajectory.poses) pose_at[pose.timestamp_us] = pose.T_world_device;
  std::unordered_map<uint64_t, Eigen::Vector3d> point_of;
  for (const auto& point : scene.points) point_of[point.uid] = point.p_world;
  double worst = 0;
  for (const auto& row : scene.observations.rows) {
    const geometry::CameraCalibration* camera =
        camera_of.at(scene.observations.camera_serials[row.camera]);
    const geometry::Rigid3d T_camera_world =
        (pose_at.at(row.timestamp_us) * camera->T_device_camera).Inverse();
    const auto uv = camera->model.Project(T_camera_world * point_of.at(row.uid));
    REQUIRE(uv.has_value());
    worst = std::max(worst, (*uv - Eigen::Vector2d(row.u, row.v)).norm());
  }
  CHECK(worst < 1.0);
}

TEST_CASE("nbv_sim scene: same seed gives the same bytes for any thread count, seeds differ",
          "[scene_gen]") {
  testing::TempDir dir;
  GenerateScene(SmallScene(1), 11, dir.File("11"));
  for (const auto& entry : fs::directory_iterator(SharedScene())) {
    const std::string name = entry.path().filename().string();
    INFO(name);
    CHECK(ReadFile(entry.path().string()) == ReadFile(dir.File("11/" + name)));
  }
  GenerateScene(SmallScene(), 12, dir.File("12"));
  CHECK(ReadFile(dir.File("12/ase_scene_language.txt")) !=
        ReadFile(dir.File("11/ase_scene_language.txt")));
  CHECK(ReadFile(dir.File("12/trajectory.csv")) != ReadFile(dir.File("11/trajectory.csv")));
  CHECK_THROWS_WITH(GenerateScene(SmallScene(), 12, dir.File("12")),
                    Catch::Contains("exists already"));
  // Nothing half-written is left next to the scenes.
  int entries = 0;
  for (const auto& entry : fs::directory_iterator(dir.path()))
    entries += entry.is_directory() ? 1 : 0;
  CHECK(entries == 2);
}

TEST_CASE("SceneGeneratorOptions::Check rejects broken options", "[scene_gen]") {
  std::string error;
  SceneGeneratorOptions options;
  CHECK(options.Check(&error));
  options.layout.floor_plan.num_rooms = 0;
  CHECK_FALSE(options.Check(&error));
  CHECK(error.find("num_rooms = 0") != std::string::npos);
  // Seed 5005004 of the shifted benchmark drew a 2.3 m ceiling over 2.1 m doors: 0.2 m of wall
  // above them is allowed, as decimal arithmetic says (2.1 + 0.2 > 2.3 as doubles), 0.19 is not.
  options = SceneGeneratorOptions{};
  options.layout.floor_plan.door_height_m = 2.1;
  options.layout.floor_plan.min_wall_height_m = 2.3;
  CHECK(options.Check(&error));
  options.layout.floor_plan.min_wall_height_m = 2.29;
  CHECK_FALSE(options.Check(&error));
  options = SceneGeneratorOptions{};
  options.walk.duration_s = -1;
  CHECK_FALSE(options.Check(&error));
  CHECK(error.find("WalkOptions::duration_s") != std::string::npos);
  options = SceneGeneratorOptions{};
  options.slam.num_threads = 0;
  CHECK_FALSE(options.Check(&error));
  testing::TempDir dir;
  CHECK_THROWS_AS(GenerateScene(options, 1, dir.File("x")), ConfigError);
}

}  // namespace
}  // namespace nbv::scene_gen

namespace nbv::scene_gen {
namespace {

TEST_CASE("SceneGeneratorOptions through the parameter loader; presets as library functions",
          "[scene_gen]") {
  SceneGeneratorOptions options;
  ParameterSet parameters;
  RegisterParameters(&options, &parameters);
  parameters.Set("walk.duration_s=12.5");
  parameters.Set("layout.floor_plan.num_rooms=6");
  parameters.Set("slam.bearing_std_rad=0.004");
  CHECK(options.walk.duration_s == 12.5);
  CHECK(options.layout.floor_plan.num_rooms == 6);
  CHECK(options.slam.bearing_std_rad == 0.004);
  CHECK(parameters.WasSet("walk.duration_s"));
  CHECK_FALSE(parameters.WasSet("walk.frame_rate_hz"));
  CHECK_THROWS_AS(parameters.Set("walk.nope=1"), ConfigError);
  ApplyClutterPreset(ClutterLevelNames().Parse("high"), &options);
  CHECK(options.layout.furniture.clutter == 1.6);
  CHECK_THROWS_WITH(ClutterLevelNames().Parse("extreme"), Catch::Contains("low, medium, high"));
  for (uint64_t seed = 0; seed < 50; ++seed) {
    CHECK(DrawnRoomCount(seed) >= 2);
    CHECK(DrawnRoomCount(seed) <= 5);
  }
}

}  // namespace
}  // namespace nbv::scene_gen
