// SPDX-License-Identifier: Apache-2.0
#include "aria/scene.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "aria/atek.h"
#include "aria/calibration.h"
#include "util/errors.h"

namespace nbv::aria {
namespace {

namespace fs = std::filesystem;

// The first existing file among names, searched in each folder in turn.
std::optional<std::string> FindFile(const std::vector<fs::path>& folders,
                                    const std::vector<std::string>& names) {
  for (const fs::path& folder : folders) {
    for (const std::string& name : names) {
      const fs::path candidate = folder / name;
      if (fs::is_regular_file(candidate)) return candidate.string();
    }
  }
  return std::nullopt;
}

// The GT mesh: --mesh, else scene_ply_<id>.ply, else the first scene_ply_*.ply by name.
std::optional<std::string> FindMesh(const fs::path& root,
                                    const std::string& scene_id,
                                    const SceneLoadOptions& options) {
  if (options.mesh_path) {
    if (!fs::is_regular_file(*options.mesh_path))
      throw ParseError(*options.mesh_path, "mesh file not found");
    return options.mesh_path;
  }
  if (const auto mesh = FindFile({root}, {"scene_ply_" + scene_id + ".ply"})) return mesh;
  std::vector<std::string> meshes;  // sorted, so the choice does not depend on the file system
  for (const fs::directory_entry& entry : fs::directory_iterator(root)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && name.rfind("scene_ply_", 0) == 0 &&
        entry.path().extension() == ".ply") {
      meshes.push_back(entry.path().string());
    }
  }
  std::sort(meshes.begin(), meshes.end());
  if (meshes.empty()) return std::nullopt;
  return meshes.front();
}

}  // namespace

std::string SceneIdOf(const std::string& directory) {
  const fs::path normal = fs::absolute(directory).lexically_normal();
  return normal.has_filename() ? normal.filename().string()
                               : normal.parent_path().filename().string();
}

std::map<size_t, std::string> DuplicateSceneIds(const std::vector<std::string>& directories) {
  std::map<std::string, std::string> first_of_id;
  std::map<size_t, std::string> problems;
  for (size_t i = 0; i < directories.size(); ++i) {
    const std::string& directory = directories[i];
    const std::string id = SceneIdOf(directory);
    const auto [it, inserted] = first_of_id.emplace(id, directory);
    if (!inserted) {
      problems.emplace(i,
                       directory + ": its scene id '" + id + "' (the directory name) is taken by " +
                           it->second +
                           "; ids key labels, messages and store samples, so rename one");
    }
  }
  return problems;
}

void RegisterParameters(SceneLoadOptions* options, ParameterSet* parameters) {
  parameters->Add("scene.world_bound_m",
                  &options->world_bound_m,
                  "trajectory positions, points and mesh vertices beyond this |x|, |y| or |z| "
                  "(m) are refused as corrupt");
}

AriaScene LoadAriaScene(const std::string& directory, const SceneLoadOptions& options) {
  if (!(options.world_bound_m > 0 && std::isfinite(options.world_bound_m))) {
    throw ConfigError("scene.world_bound_m = " + std::to_string(options.world_bound_m) +
                      "; violated: a finite bound > 0 m");
  }
  const fs::path root(directory);
  if (!fs::is_directory(root)) throw ParseError(directory, "not a directory");
  AriaScene scene;
  scene.directory = directory;
  scene.world_bound_m = options.world_bound_m;
  scene.scene_id = SceneIdOf(directory);
  if (IsAtekDirectory(directory)) {
    scene.layout = "atek";
    AtekShards shards = ReadAtekShards(directory, options.world_bound_m);
    scene.cameras = {shards.rgb};
    scene.calibration_source = "atek mfcd#camera-rgb";
    scene.trajectory.path = directory;
    scene.trajectory.poses = std::move(shards.poses);
    scene.points = std::move(shards.points);
    scene.recorded_snippets = std::move(shards.snippets);
    scene.mesh_path = FindMesh(root, scene.scene_id, options);
    return scene;
  }
  const std::vector<fs::path> folders = {root, root / "slam", root / "trajectory"};

  if (const auto ase = FindFile({root}, {"trajectory.csv"})) {
    scene.layout = "ase";
    scene.trajectory = ReadTrajectoryCsv(*ase, options.world_bound_m);
  } else if (const auto mps = FindFile(folders, {"closed_loop_trajectory.csv"})) {
    scene.layout = "mps";
    scene.trajectory = ReadTrajectoryCsv(*mps, options.world_bound_m);
  } else {
    throw ParseError(directory,
                     "no trajectory.csv (ASE) or closed_loop_trajectory.csv (MPS) found");
  }

  const auto points_path = FindFile(folders,
                                    {"semidense_points.csv.gz",
                                     "global_points.csv.gz",
                                     "semidense_points.csv",
                                     "global_points.csv"});
  if (points_path) {
    scene.points = ReadSemidensePoints(*points_path, options.world_bound_m);
    if (scene.points.empty()) scene.warnings.push_back(*points_path + " has no points");
  } else {
    const std::string missing = "no semidense_points.csv.gz or global_points.csv.gz found";
    if (options.require_points) throw ParseError(directory, missing);
    scene.warnings.push_back(missing + ": the scene has no semi-dense points to label");
  }

  if (const auto own = FindFile({root}, {"calibration.json"})) {
    scene.cameras = ReadCalibrationJson(*own);
    scene.calibration_source = "calibration.json";
  } else if (const auto online = FindFile(folders, {"online_calibration.jsonl"})) {
    scene.cameras = ReadOnlineCalibrationJsonl(*online);
    scene.calibration_source = "online_calibration.jsonl";
  } else if (scene.layout == "mps") {
    // A real device's cameras differ from the simulator's: guessing would score views that camera
    // never takes.
    throw ParseError(directory,
                     "no online_calibration.jsonl (in the folder, slam/ or trajectory/): an MPS "
                     "recording needs its own calibration");
  } else {
    scene.cameras = {AseRgbCalibration()};
    scene.calibration_source = "ase-fixed-rgb";
  }

  const auto observations_path =
      FindFile(folders, {"semidense_observations.csv.gz", "semidense_observations.csv"});
  if (observations_path) {
    scene.observations = ReadSemidenseObservations(*observations_path, scene.cameras);
  } else {
    scene.warnings.push_back(
        "no semidense_observations file: snippet points are those inside the snippet cameras' "
        "frusta");
  }

  scene.mesh_path = FindMesh(root, scene.scene_id, options);
  return scene;
}

const geometry::CameraCalibration& AriaScene::RgbCamera() const {
  std::string labels;
  for (const geometry::CameraCalibration& camera : cameras) {
    if (camera.label == "camera-rgb") return camera;
    labels += (labels.empty() ? "" : ", ") + camera.label;
  }
  if (cameras.empty()) throw ParseError(directory, "the scene has no camera calibration");
  // Another camera would label and score views the RGB camera never takes.
  throw ParseError(directory,
                   "calibration " + calibration_source +
                       " has no camera labelled camera-rgb (labels: " + labels + ")");
}

}  // namespace nbv::aria
