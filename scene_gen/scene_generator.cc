// SPDX-License-Identifier: Apache-2.0
#include "scene_gen/scene_generator.h"

#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "aria/calibration.h"
#include "geometry/mesh_raycaster.h"
#include "geometry/ply_io.h"
#include "scene_gen/depth_images.h"
#include "scene_gen/scene_files.h"
#include "util/atomic_file.h"
#include "util/errors.h"
#include "util/temporary_directory.h"

namespace nbv::scene_gen {
namespace {

namespace fs = std::filesystem;
using geometry::CameraCalibration;
using geometry::Rigid3d;

constexpr char kGeneratorVersion[] = "1.0";
constexpr int kMaxWalkAttempts = 6;

bool WalkKeepsClearance(const std::vector<DeviceFrame>& frames,
                        const geometry::MeshRaycaster& raycaster,
                        const FloorPlan& plan,
                        double clearance) {
  for (const DeviceFrame& frame : frames) {
    const Eigen::Vector3d& p = frame.T_world_device.translation;
    if (!plan.bounds.contains(Eigen::Vector2d(p.x(), p.y())) || p.z() <= 0 ||
        p.z() >= plan.wall_height_m)
      return false;
    if (raycaster.Distance(p) < clearance) return false;
  }
  return true;
}

// scene.json's "parameters": every registered field and its value but the thread count, which
// changes no byte of a scene.
nlohmann::json OptionsJson(const SceneGeneratorOptions& options) {
  SceneGeneratorOptions copy = options;
  ParameterSet parameters;
  RegisterParameters(&copy, &parameters);
  nlohmann::json json = nlohmann::json::object();
  for (const auto& [key, value] : parameters.Values()) {
    if (key != "slam.num_threads") json[key] = value;
  }
  return json;
}

}  // namespace

bool SceneGeneratorOptions::Check(std::string* error) const {
  return layout.Check(error) && walk.Check(error) && slam.Check(error);
}

void RegisterParameters(SceneGeneratorOptions* o, ParameterSet* p) {
  FloorPlanOptions& f = o->layout.floor_plan;
  p->Add("layout.floor_plan.num_rooms", &f.num_rooms, "rooms on the plan, 1-10");
  p->Add("layout.floor_plan.min_room_side_m", &f.min_room_side_m, "no room is narrower, m");
  p->Add("layout.floor_plan.min_room_area_m2", &f.min_room_area_m2, "room areas drawn from, m^2");
  p->Add("layout.floor_plan.max_room_area_m2", &f.max_room_area_m2, "room areas drawn to, m^2");
  p->Add("layout.floor_plan.wall_thickness_m", &f.wall_thickness_m, "m");
  p->Add("layout.floor_plan.min_wall_height_m", &f.min_wall_height_m, "ceiling heights from, m");
  p->Add("layout.floor_plan.max_wall_height_m", &f.max_wall_height_m, "ceiling heights to, m");
  p->Add("layout.floor_plan.door_width_m", &f.door_width_m, "m");
  p->Add("layout.floor_plan.door_height_m", &f.door_height_m, "m");
  p->Add(
      "layout.floor_plan.window_probability", &f.window_probability, "per exterior wall of a room");
  p->Add(
      "layout.furniture.max_edge_m", &o->layout.furniture.max_edge_m, "object triangle sides, m");
  p->Add("layout.furniture.clutter",
         &o->layout.furniture.clutter,
         "scales the number of small items, 0-4");
  p->Add("layout.furnished",
         &o->layout.furnished,
         "false: walls, floor, ceiling, doors and windows only (no furniture, no clutter)");
  p->Add("layout.wall_max_edge_m", &o->layout.wall_max_edge_m, "wall, floor, ceiling triangles, m");
  p->Add("layout.door_clearance_m", &o->layout.door_clearance_m, "no furniture this near doors, m");
  WalkOptions& w = o->walk;
  p->Add("walk.duration_s", &w.duration_s, "length of the recording, s");
  p->Add("walk.frame_rate_hz", &w.frame_rate_hz, "trajectory rate, Hz (ASE: 10)");
  p->Add("walk.min_eye_height_m", &w.min_eye_height_m, "eye heights drawn from, m");
  p->Add("walk.max_eye_height_m", &w.max_eye_height_m, "eye heights drawn to, m");
  p->Add("walk.walking_speed_mps", &w.walking_speed_mps, "mean speed while walking, m/s");
  p->Add("walk.clearance_m", &w.clearance_m, "the device never comes closer to the mesh, m");
  p->Add("walk.planning_margin_m", &w.planning_margin_m, "extra 2D planner clearance, m");
  p->Add("walk.grid_resolution_m", &w.grid_resolution_m, "of the 2D planning grid, m");
  p->Add("walk.look_around_deg", &w.look_around_deg, "amplitude of head yaw sweeps, deg");
  p->Add("walk.pause_probability", &w.pause_probability, "at each look-around point");
  SlamOptions& s = o->slam;
  p->Add("slam.wall_density_per_m2", &s.wall_density_per_m2, "candidate features per m^2");
  p->Add("slam.floor_density_per_m2", &s.floor_density_per_m2, "candidate features per m^2");
  p->Add("slam.ceiling_density_per_m2", &s.ceiling_density_per_m2, "candidate features per m^2");
  p->Add(
      "slam.furniture_density_per_m2", &s.furniture_density_per_m2, "candidate features per m^2");
  p->Add("slam.clutter_density_per_m2", &s.clutter_density_per_m2, "candidate features per m^2");
  p->Add("slam.edge_spacing_m", &s.edge_spacing_m, "feature spacing along creases, m");
  p->Add("slam.contour_density_per_m2",
         &s.contour_density_per_m2,
         "candidate outline features per m^2 of curved surface");
  p->Add("slam.contour_band_deg",
         &s.contour_band_deg,
         "outline features track within this of grazing, deg");
  p->Add("slam.max_range_m", &s.max_range_m, "observation range, m");
  p->Add("slam.max_incidence_deg", &s.max_incidence_deg, "from the surface normal, deg");
  p->Add("slam.detection_probability", &s.detection_probability, "per visible point and frame");
  p->Add("slam.max_observations_per_image", &s.max_observations_per_image, "per frame");
  p->Add("slam.mean_track_length", &s.mean_track_length, "frames");
  p->Add("slam.min_observations", &s.min_observations, "before a point is emitted");
  p->Add("slam.min_baseline_m", &s.min_baseline_m, "between its observations, m");
  p->Add("slam.max_inv_dist_std", &s.max_inv_dist_std, "less certain points are not reported, 1/m");
  p->Add("slam.bearing_std_rad",
         &s.bearing_std_rad,
         "tracked bearing noise; sets the triangulation uncertainty, rad");
  p->Add("slam.pixel_noise_px", &s.pixel_noise_px, "observation noise, px");
  p->Add("slam.num_threads", &s.num_threads, "worker threads; scenes are identical for any value");
  p->Add("depth_images", &o->depth_images, "also write RGB depth PNGs (uint16 mm along the ray)");
}

const EnumNames<ClutterLevel>& ClutterLevelNames() {
  static const EnumNames<ClutterLevel> kNames("clutter level",
                                              {{ClutterLevel::kLow, "low"},
                                               {ClutterLevel::kMedium, "medium"},
                                               {ClutterLevel::kHigh, "high"}});
  return kNames;
}

void ApplyClutterPreset(ClutterLevel level, SceneGeneratorOptions* options) {
  options->layout.furniture.clutter = level == ClutterLevel::kLow    ? 0.5
                                      : level == ClutterLevel::kHigh ? 1.6
                                                                     : 1.0;
}

std::vector<BenchmarkScene> BenchmarkScenes() {
  SceneGeneratorOptions four_rooms;
  four_rooms.layout.floor_plan.num_rooms = 4;
  four_rooms.walk.duration_s = 20;
  SceneGeneratorOptions dense;
  for (double* density : {&dense.slam.wall_density_per_m2,
                          &dense.slam.floor_density_per_m2,
                          &dense.slam.ceiling_density_per_m2,
                          &dense.slam.furniture_density_per_m2,
                          &dense.slam.clutter_density_per_m2}) {
    *density *= 4;
  }
  return {
      {"bench", SceneGeneratorOptions{}, 3}, {"four_rooms", four_rooms, 4}, {"dense", dense, 3}};
}

int DrawnRoomCount(uint64_t seed) { return 2 + static_cast<int>(DeriveSeed(seed, 7) % 4); }

std::vector<CameraCalibration> SyntheticRigCameras() {
  const CameraCalibration rgb = aria::AseRgbCalibration();
  // Gen1-like SLAM cameras: 640x480 fisheye with a 1.4 rad half field of view.
  const geometry::CameraModel slam_model = geometry::CameraModel::Fisheye624(
      {241.0, 319.5, 239.5, 0.02, -0.01, 0.005, 0.0, 0.0, 0.0, 0.0005, -0.0003, 0.0, 0.0, 0.0, 0.0},
      640,
      480,
      330.0,
      1.4);
  CameraCalibration left;
  left.label = "camera-slam-left";
  left.serial_number = "nbv-sim-slam-left";
  left.model = slam_model;
  // The device frame is camera-slam-left's frame. The right camera mirrors it about the RGB axis.
  CameraCalibration right = left;
  right.label = "camera-slam-right";
  right.serial_number = "nbv-sim-slam-right";
  right.T_device_camera = Rigid3d(rgb.T_device_camera.rotation * rgb.T_device_camera.rotation,
                                  rgb.T_device_camera.rotation * Eigen::Vector3d(0.0, -0.11, 0.0));
  return {rgb, left, right};
}

GeneratedScene GenerateScene(const SceneGeneratorOptions& options,
                             uint64_t seed,
                             const std::string& directory) {
  std::string error;
  if (!options.Check(&error)) throw ConfigError(error);
  const fs::path target = fs::absolute(directory).lexically_normal();
  if (fs::exists(target))
    throw ConfigError(target.string() + " exists already; not overwriting it");
  GeneratedScene summary;
  summary.scene_id = target.filename().string();
  summary.directory = target.string();

  Rng layout_rng(DeriveSeed(seed, 1));
  const SceneGeometry scene = BuildSceneGeometry(options.layout, &layout_rng);
  const geometry::TriangleMesh& mesh = scene.builder.mesh();
  const geometry::MeshRaycaster raycaster(mesh);
  const std::vector<CameraCalibration> cameras = SyntheticRigCameras();
  // The walker's gaze is the RGB axis; the device (camera-slam-left) is turned from it.
  const Rigid3d T_head_device(cameras[0].T_device_camera.rotation.conjugate(),
                              Eigen::Vector3d::Zero());

  std::vector<DeviceFrame> frames;
  for (int attempt = 0; attempt < kMaxWalkAttempts && frames.empty(); ++attempt) {
    Rng walk_rng(DeriveSeed(seed, 100 + attempt));
    std::vector<DeviceFrame> candidate;
    for (const WalkFrame& walk : PlanWalk(scene, options.walk, &walk_rng)) {
      candidate.push_back({walk.timestamp_us, walk.T_world_head * T_head_device});
    }
    if (WalkKeepsClearance(candidate, raycaster, scene.plan, options.walk.clearance_m))
      frames = candidate;
  }
  if (frames.empty()) {
    throw ConfigError("seed " + std::to_string(seed) + ": no walk keeping " +
                      std::to_string(options.walk.clearance_m) + " m clearance; try another seed");
  }
  const std::vector<CameraCalibration> slam_cameras(cameras.begin() + 1, cameras.end());
  const SlamResult slam = SimulateSlam(
      scene.builder, raycaster, frames, slam_cameras, options.slam, DeriveSeed(seed, 2));

  const fs::path temporary_path =
      target.parent_path() / (target.filename().string() + ".tmp." + std::to_string(::getpid()));
  fs::remove_all(temporary_path);
  TemporaryDirectory temporary(temporary_path);
  const std::string out = temporary.path().string();
  WriteTrajectoryCsv(out + "/trajectory.csv", frames);
  WriteSemidensePointsCsv(out + "/semidense_points.csv.gz", slam.points);
  WriteObservationsCsv(out + "/semidense_observations.csv.gz", slam.observations);
  geometry::WritePly(out + "/scene_ply_" + summary.scene_id + ".ply", mesh);
  WriteFileAtomically(out + "/calibration.json", aria::CalibrationJson(cameras));
  WriteObjectFiles(out, scene.objects);
  WriteSceneLanguage(out + "/ase_scene_language.txt", scene.plan);
  if (options.depth_images) {
    fs::create_directories(out + "/depth");
    WriteDepthImages(out + "/depth", raycaster, cameras[0], frames, options.slam.num_threads);
  }

  summary.mesh_vertices = mesh.num_vertices();
  summary.mesh_faces = mesh.num_faces();
  summary.objects = scene.objects.size();
  summary.rooms = scene.plan.rooms.size();
  summary.frames = frames.size();
  summary.candidate_features = static_cast<size_t>(slam.candidate_features);
  summary.points = slam.points.size();
  summary.observations = slam.observations.rows.size();
  const nlohmann::json description = {{"generator", "nbv_sim"},
                                      {"version", kGeneratorVersion},
                                      {"seed", seed},
                                      {"scene_id", summary.scene_id},
                                      {"parameters", OptionsJson(options)},
                                      {"counts",
                                       {{"rooms", scene.plan.rooms.size()},
                                        {"doors", scene.plan.doors.size()},
                                        {"mesh_vertices", summary.mesh_vertices},
                                        {"mesh_faces", summary.mesh_faces},
                                        {"objects", summary.objects},
                                        {"frames", summary.frames},
                                        {"candidate_features", summary.candidate_features},
                                        {"points", summary.points},
                                        {"observations", summary.observations}}}};
  WriteFileAtomically(out + "/scene.json", description.dump(2) + "\n");

  fs::rename(temporary.path(), target);
  temporary.Release();
  return summary;
}

}  // namespace nbv::scene_gen
