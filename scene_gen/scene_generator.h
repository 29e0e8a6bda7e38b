// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <string>

#include "scene_gen/scene_layout.h"
#include "scene_gen/slam_simulator.h"
#include "scene_gen/walk_planner.h"
#include "util/enum_names.h"
#include "util/parameters.h"

namespace nbv::scene_gen {

// Everything that defines a generated scene besides its seed. Same options and seed give
// byte-identical files.
struct SceneGeneratorOptions {
  SceneLayoutOptions layout;
  WalkOptions walk;
  SlamOptions slam;
  // Also render per-frame RGB-camera depth PNGs (uint16, mm along the ray, as ASE's depth/).
  bool depth_images = false;

  bool Check(std::string* error) const;
};

// Registers every field under its dotted name (layout.floor_plan.num_rooms, walk.duration_s,
// slam.*, depth_images, ...), the only list of them: nbv_sim's --config / --set and scene.json's
// "parameters" both come from it.
void RegisterParameters(SceneGeneratorOptions* options, ParameterSet* parameters);

// The clutter presets of nbv_sim --clutter: furniture.clutter 0.5, 1.0 or 1.6.
enum class ClutterLevel { kLow, kMedium, kHigh };
const EnumNames<ClutterLevel>& ClutterLevelNames();  // low, medium, high
void ApplyClutterPreset(ClutterLevel level, SceneGeneratorOptions* options);

// The kinds of scene the benches run on, so that a slow path only some scenes trigger is seen:
// "bench" (defaults, seed 3), "four_rooms" (4 rooms, a 20 s walk, seed 4) and "dense" (4x the
// semi-dense point densities, seed 3).
struct BenchmarkScene {
  std::string name;
  SceneGeneratorOptions options;
  uint64_t seed = 0;
};
std::vector<BenchmarkScene> BenchmarkScenes();

// The room count a seed gets when none is asked for: 2-5, drawn from the seed alone.
int DrawnRoomCount(uint64_t seed);

// Figures of a generated scene, also recorded in its scene.json.
struct GeneratedScene {
  std::string scene_id;
  std::string directory;
  size_t mesh_vertices = 0, mesh_faces = 0, objects = 0, frames = 0;
  size_t candidate_features = 0, points = 0, observations = 0;
  size_t rooms = 0;  // on the floor plan: at most the layout's num_rooms (GenerateFloorPlan)
};

// The cameras of the synthetic rig: the fixed ASE RGB camera and two Gen1-like SLAM cameras
// (Fisheye624, 640x480) looking about 38 deg to either side of the RGB axis; camera-slam-left
// defines the device frame.
std::vector<geometry::CameraCalibration> SyntheticRigCameras();

// Writes one scene in ASE layout into `directory` (whose last component is the scene id):
// trajectory.csv, semidense_points.csv.gz, semidense_observations.csv.gz, scene_ply_<id>.ply,
// calibration.json, scene_objects.csv, 3d_bounding_box.csv, object_instances_to_classes.json,
// ase_scene_language.txt, scene.json and optionally depth/. The scene is built in a temporary
// sibling directory and renamed into place when complete, so `directory` either holds a
// complete scene or does not exist. Throws if `directory` exists.
GeneratedScene GenerateScene(const SceneGeneratorOptions& options,
                             uint64_t seed,
                             const std::string& directory);

}  // namespace nbv::scene_gen
