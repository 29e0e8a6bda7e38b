// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "geometry/rigid3d.h"
#include "geometry/triangle_mesh.h"

namespace nbv::viz {

// What the browser viewer (docs/viewer.md) shows, in plain types: the builders in oracle/ and
// planner/ fill it from labels, scores and episodes, and WriteViewerPage turns it into a page.
// World frame, metres, z up.

// One candidate of the shell. Kept candidates carry their labels; rejected ones only the pose and
// the reason the generator gave.
struct ViewerCandidate {
  int shell_index = 0;
  geometry::Rigid3d T_world_cam;  // RDF camera frame (x right, y down, z forward)
  bool kept = false;
  std::string rejection;  // kept: "none"
  // Kept candidates (kept_index into the labels' candidates):
  int kept_index = -1;
  bool valid = false;
  std::string status;  // the label's reason ("ok", "no_hits", ...)
  double rri = 0;
  double accuracy = 0, completeness = 0, chamfer = 0;  // CD terms of P_t u P_q
  int num_points = 0;
  double hit_ratio = 0;
  // The VIN's scores, when a model scored the snippet.
  std::optional<double> vin_expected_score;
  std::optional<double> vin_rri;
  std::vector<double> vin_probabilities;  // per ordinal class
  // The rendered depth (width x height, row-major, metres, 0 = invalid), when the labels kept it.
  std::vector<float> depth;
  // Per ViewerData::entities, the candidate's RRI_e (nullopt where that entity has no labels).
  std::vector<std::optional<double>> entity_rri;
};

// An object's box (docs/entities.md): drawn, and clicked to colour the candidates by its RRI_e.
struct ViewerEntity {
  int64_t uid = 0;
  std::string class_name;
  std::string status;  // the entity label's status ("ok", "no_region_points", ...), "" unlabeled
  geometry::Rigid3d T_world_object;
  Eigen::Vector3d box_min = Eigen::Vector3d::Zero(), box_max = Eigen::Vector3d::Zero();
};

// One step of a policy's episode: step 0 is the start (no chosen view).
struct ViewerStep {
  int step = 0;
  geometry::Rigid3d T_world_rig;
  std::optional<geometry::Rigid3d> T_world_cam;  // the view taken
  // The positions the rig walked back through before this step, newest first (a step that
  // backed out of a dead end; StepRecord::way_back): the rig's line runs through them.
  std::vector<Eigen::Vector3d> way_back;
  double rri = 0, accuracy = 0, completeness = 0, chamfer = 0, fscore = 0;
  int64_t reconstruction_points = 0;
  // The points this step added (step 0: none, the start's P_t is ViewerData::points), already
  // thinned for display by the builder.
  std::vector<Eigen::Vector3f> added_points;
};

struct ViewerEpisode {
  std::string policy;
  std::string ended_early;
  std::vector<ViewerStep> steps;
};

struct ViewerData {
  std::string title;
  std::string scene_id;
  int snippet_index = 0;
  geometry::TriangleMesh mesh;                 // for display (the builder decimates it)
  std::vector<Eigen::Vector3f> points;         // P_t
  std::vector<float> inv_dist_std;             // per point, same order
  std::vector<geometry::Rigid3d> T_world_rig;  // the snippet's rig poses, oldest first
  // The candidate camera, for frustum shapes and the depth images.
  int image_width = 0, image_height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  // CD terms of P_t alone (the labels' "before"), when labeled.
  std::optional<double> accuracy_before, completeness_before, chamfer_before;
  std::vector<ViewerCandidate> candidates;  // shell order; empty for a page of episodes only
  std::string vin_model;                    // model id, when VIN scores are present
  int vin_pick = -1;                    // shell index of the VIN's best valid candidate (-1: none)
  std::vector<ViewerEpisode> episodes;  // one per policy, from the same start
  std::vector<ViewerEntity> entities;   // labeled entities, or an episode's focus
};

// The three.js folder this build found (CMake's NBV_THREE_JS_DIR).
std::string DefaultThreeDir();

struct ViewerPageOptions {
  // Where libjs-three's build/three.min.js and examples/js/controls/OrbitControls.js are
  // (Debian: /usr/share/javascript/three); copied beside the page, never linked from a network.
  std::string three_dir = DefaultThreeDir();
  // One .html with scripts and data inlined, instead of the page plus nbv_viewer/ and its data.
  bool single_file = false;

  bool Check(std::string* error) const;
};

// Writes the page `html_path` (docs/viewer.md): without single_file, the page, its data as
// <stem>.data.js and the shared scripts in nbv_viewer/ beside it, so that pages in one folder
// share them. Every file is written atomically, the page last. Throws ConfigError for bad data
// (a non-finite value, sizes that disagree) or a missing three.js, SystemError on I/O failure.
void WriteViewerPage(const std::string& html_path,
                     const ViewerData& data,
                     const ViewerPageOptions& options);

// The data as the page's script reads it (window.NBV_DATA = {...}); arrays are base64 of
// little-endian float32 / uint32. Exposed for tests.
std::string ViewerDataScript(const ViewerData& data);

// About every stride-th point (one per window of that many, deterministic) so that at most
// max_points remain; all of them when fewer.
std::vector<Eigen::Vector3f> ThinPoints(const std::vector<Eigen::Vector3f>& points,
                                        size_t max_points);

}  // namespace nbv::viz
