// SPDX-License-Identifier: Apache-2.0
#include "aria/scene_info.h"

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>
#include <unordered_map>

#include "geometry/ply_io.h"

namespace nbv::aria {
namespace {

// {"p10", "p50", "p90", "p95", "max", "mean"} of `values` (nearest rank); null when empty. The
// references quote real ASE figures as mean, p95 and max.
nlohmann::json Percentiles(std::vector<double> values) {
  if (values.empty()) return nullptr;
  std::sort(values.begin(), values.end());
  const auto at = [&](double q) {
    return values[std::min(values.size() - 1, static_cast<size_t>(q * values.size()))];
  };
  double sum = 0;
  for (const double v : values) sum += v;
  return {{"p10", at(0.1)},
          {"p50", at(0.5)},
          {"p90", at(0.9)},
          {"p95", at(0.95)},
          {"max", values.back()},
          {"mean", sum / values.size()}};
}

// The figures to compare synthetic SLAM output with real MPS output (docs/synthetic_scenes.md):
// observations per point, points per image, uncertainty, and the distance of each observation
// from the device.
nlohmann::json SemidenseStatistics(const AriaScene& scene) {
  std::vector<double> inv_dist_std, dist_std;
  std::unordered_map<uint64_t, size_t> index_of;
  size_t nominal = 0;
  for (size_t i = 0; i < scene.points.size(); ++i) {
    const SemidensePoint& p = scene.points[i];
    index_of.emplace(p.uid, i);
    inv_dist_std.push_back(p.inv_dist_std);
    dist_std.push_back(p.dist_std);
    if (p.inv_dist_std <= 0.005f && p.dist_std <= 0.01f) ++nominal;
  }
  std::vector<double> observations_per_point(scene.points.size(), 0.0), per_image, distances;
  std::map<std::pair<int64_t, uint16_t>, double> images;
  const std::vector<TrajectoryPose>& poses = scene.trajectory.poses;
  for (const Observations::Row& row : scene.observations.rows) {
    const auto point = index_of.find(row.uid);
    if (point == index_of.end()) continue;
    observations_per_point[point->second] += 1;
    images[{row.timestamp_us, row.camera}] += 1;
    const auto pose = std::lower_bound(
        poses.begin(), poses.end(), row.timestamp_us, [](const TrajectoryPose& p, int64_t t) {
          return p.timestamp_us < t;
        });
    if (pose != poses.end())
      distances.push_back(
          (scene.points[point->second].p_world - pose->T_world_device.translation).norm());
  }
  for (const auto& [image, count] : images) per_image.push_back(count);
  nlohmann::json stats = {{"inv_dist_std_per_m", Percentiles(inv_dist_std)},
                          {"dist_std_m", Percentiles(dist_std)},
                          {"nominal_quality_fraction",
                           scene.points.empty() ? 0.0 : double(nominal) / scene.points.size()}};
  if (!scene.observations.empty()) {
    stats["observations_per_point"] = Percentiles(observations_per_point);
    stats["points_per_image"] = Percentiles(per_image);
    stats["observation_distance_m"] = Percentiles(distances);
  }
  return stats;
}

}  // namespace

std::string SceneInfoJson(const AriaScene& scene,
                          const Snippetizer& snippetizer,
                          const std::vector<Entity>& entities) {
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
  info["semidense_statistics"] = SemidenseStatistics(scene);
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
  info["entities"] = {{"count", entities.size()}, {"per_class", CountByClass(entities)}};
  return info.dump(2);
}

std::vector<geometry::PointAttribute> SnippetPointAttributes(const Snippet& snippet) {
  return {{"inv_dist_std", snippet.inv_dist_std},
          {"dist_std", snippet.dist_std},
          {"num_observations",
           std::vector<float>(snippet.num_observations.begin(), snippet.num_observations.end())}};
}

}  // namespace nbv::aria
