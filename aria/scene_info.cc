// SPDX-License-Identifier: Apache-2.0
#include "aria/scene_info.h"

#include <nlohmann/json.hpp>

#include "geometry/ply_io.h"

namespace nbv::aria {

std::string SceneInfoJson(const AriaScene& scene, const Snippetizer& snippetizer) {
  nlohmann::json info;
  std::vector<std::string> warnings = scene.warnings;
  info["scene_id"] = scene.scene_id;
  info["layout"] = scene.layout;
  info["trajectory_rows"] = scene.trajectory.poses.size();
  info["duration_s"] = scene.trajectory.duration_s();
  info["trajectory_rate_hz"] = scene.trajectory.median_rate_hz();
  info["frames"] = snippetizer.num_frames();
  info["resampled"] = snippetizer.resampled();
  info["points"] = scene.points.size();
  info["observations"] = scene.observations.rows.size();
  info["snippets"] = snippetizer.num_snippets();
  const PointFilterReport& filtered = snippetizer.point_filter_report();
  info["point_filter"] = nullptr;  // off
  if (filtered.input > 0) {
    info["point_filter"] = PointFilterReportJson(filtered);
    if (filtered.kept() < filtered.input) {
      warnings.push_back("point filters removed " +
                         std::to_string(filtered.input - filtered.kept()) + " of " +
                         std::to_string(filtered.input) + " semi-dense points");
    }
  }
  info["point_source"] =
      scene.observations.empty() && scene.layout != "atek" ? "frustum" : "observations";
  info["calibration_source"] = scene.calibration_source;
  nlohmann::json cameras = nlohmann::json::array();
  for (const geometry::CameraCalibration& camera : scene.cameras) {
    cameras.push_back({{"label", camera.label},
                       {"model", geometry::ToString(camera.model.type())},
                       {"width", camera.model.width()},
                       {"height", camera.model.height()}});
  }
  info["cameras"] = cameras;
  if (snippetizer.num_snippets() == 0) {
    warnings.push_back("scene is shorter than one snippet (" +
                       std::to_string(snippetizer.num_frames()) + " frames)");
  }
  if (snippetizer.unmatched_observations() > 0) {
    warnings.push_back(std::to_string(snippetizer.unmatched_observations()) +
                       " observations name a uid missing from the points file; skipped");
  }
  if (scene.mesh_path) {
    geometry::PlyReadSummary summary;
    const geometry::TriangleMesh mesh =
        geometry::ReadPly(*scene.mesh_path, &summary, scene.world_bound_m);
    info["mesh"] = {{"path", *scene.mesh_path},
                    {"vertices", mesh.num_vertices()},
                    {"faces", mesh.num_faces()},
                    {"degenerate_faces_dropped", summary.degenerate_faces_dropped}};
  } else {
    info["mesh"] = nullptr;
    warnings.push_back("no GT mesh (scene_ply_<id>.ply) found");
  }
  info["warnings"] = warnings;
  return info.dump(2);
}

std::vector<geometry::PointAttribute> SnippetPointAttributes(const Snippet& snippet) {
  return {{"inv_dist_std", snippet.inv_dist_std},
          {"dist_std", snippet.dist_std},
          {"num_observations",
           std::vector<float>(snippet.num_observations.begin(), snippet.num_observations.end())}};
}

}  // namespace nbv::aria
