// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "aria/semidense.h"
#include "aria/snippet.h"
#include "aria/trajectory.h"
#include "geometry/camera_model.h"
#include "util/parameters.h"

namespace nbv::aria {

// An Aria scene as read from disk: an ASE scene directory (trajectory.csv, semidense_*.csv.gz,
// scene_ply_<id>.ply) or an MPS output folder (closed_loop_trajectory.csv, semidense_points /
// global_points, semidense_observations, online_calibration.jsonl; directly or under slam/ or
// trajectory/). Scenes written by this project's generator are ASE scenes plus calibration.json.
struct AriaScene {
  std::string scene_id;  // the directory name
  std::string directory;
  std::string layout;  // "ase", "mps" or "atek"
  Trajectory trajectory;
  std::vector<SemidensePoint> points;
  Observations observations;  // empty when the scene has no observations file
  std::vector<geometry::CameraCalibration> cameras;
  // Where the cameras came from: "calibration.json", "online_calibration.jsonl" or "ase-fixed-rgb".
  std::string calibration_source;
  std::optional<std::string> mesh_path;                   // GT mesh, when given or found
  double world_bound_m = geometry::kMaxWorldCoordinateM;  // read with; for the mesh too
  std::vector<std::string> warnings;  // what was missing or assumed, for the user
  // ATEK-EFM shards hold snippets, not a recording: they are read whole (aria/atek.h), the
  // Snippetizer serves them as they are, and `trajectory` and `points` are their union (for
  // summaries and plan views).
  std::vector<Snippet> recorded_snippets;

  // The camera candidates are rendered with: the first camera labelled "camera-rgb", else the first
  // camera. Throws ParseError naming the directory when the scene has no camera.
  const geometry::CameraCalibration& RgbCamera() const;
};

struct SceneLoadOptions {
  // GT mesh to use instead of looking for scene_ply_<id>.ply in the directory.
  std::optional<std::string> mesh_path;
  // Without a points file: throw (labeling needs P_t), or load the rest with a warning (what
  // `nbv_scene info` does: it is for finding out what a directory holds).
  bool require_points = true;
  // |x|, |y|, |z| of every trajectory position and point at most this (m); beyond it the file is
  // refused as corrupt, naming the line and column. The parameter scene.world_bound_m.
  double world_bound_m = geometry::kMaxWorldCoordinateM;
};

// Registers scene.world_bound_m (the one load option a user sets; mesh_path and require_points
// are the tools' own).
void RegisterParameters(SceneLoadOptions* options, ParameterSet* parameters);

// The id of the scene in `directory`: the directory's name (`a/3/` and `a/3` both give "3").
std::string SceneIdOf(const std::string& directory);
// For each directory whose scene id an earlier directory of the list already has (two MPS output
// folders named alike), its position and a message naming both: such scenes would share labels,
// messages and store keys.
std::map<size_t, std::string> DuplicateSceneIds(const std::vector<std::string>& directories);

// Loads a scene directory. Throws ParseError naming the file (and line, field) on bad input and
// when no trajectory or (with options.require_points) no points file can be found.
AriaScene LoadAriaScene(const std::string& directory, const SceneLoadOptions& options = {});

}  // namespace nbv::aria
