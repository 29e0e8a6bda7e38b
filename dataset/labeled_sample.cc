// SPDX-License-Identifier: Apache-2.0
#include "dataset/labeled_sample.h"

#include <cstdio>
#include <nlohmann/json.hpp>

#include "oracle/labels_json.h"
#include "util/errors.h"
#include "util/npy.h"
#include "vin/vin_features.h"

namespace nbv::dataset {
store::Sample MakeSample(const aria::Snippet& snippet,
                         const oracle::SnippetLabels& labels,
                         const geometry::CameraModel& camera,
                         const std::vector<std::string>& blocks,
                         const vin::FeatureOptions& feature_options) {
  store::Sample sample;
  sample.scene_id = snippet.scene_id;
  sample.snippet_id = snippet.index;
  sample.key = store::SampleKey(snippet.scene_id, snippet.index);
  auto put = [&](const std::string& field, const std::string& bytes) {
    sample.members[sample.key + "." + field + ".npy"] = bytes;
  };
  auto put_pose = [&](const std::string& field, const geometry::Rigid3d& pose) {
    const std::array<double, 12> m = pose.ToRowMajor3x4();
    put(field, NpyBytes<double>({3, 4}, std::vector<double>(m.begin(), m.end())));
  };

  const int64_t n = static_cast<int64_t>(snippet.num_points());
  std::vector<float> xyz;
  xyz.reserve(3 * n);
  for (const Eigen::Vector3f& p : snippet.points_world)
    xyz.insert(xyz.end(), {p.x(), p.y(), p.z()});
  put("points_world", NpyBytes<float>({n, 3}, xyz));
  put("points_inv_dist_std", NpyBytes<float>({n}, snippet.inv_dist_std));
  put("points_dist_std", NpyBytes<float>({n}, snippet.dist_std));
  put("points_num_obs", NpyBytes<int32_t>({n}, snippet.num_observations));
  const int64_t frames = static_cast<int64_t>(snippet.T_world_rig.size());
  std::vector<int64_t> timestamps(snippet.timestamps_us.begin(), snippet.timestamps_us.end());
  put("frames_timestamp_us", NpyBytes<int64_t>({frames}, timestamps));
  std::vector<double> rig;
  for (const geometry::Rigid3d& pose : snippet.T_world_rig) {
    const std::array<double, 12> m = pose.ToRowMajor3x4();
    rig.insert(rig.end(), m.begin(), m.end());
  }
  put("frames_T_world_rig", NpyBytes<double>({frames, 3, 4}, rig));
  put("gravity_world",
      NpyBytes<double>(
          {3},
          std::vector<double>{
              snippet.gravity_world.x(), snippet.gravity_world.y(), snippet.gravity_world.z()}));
  const Eigen::AlignedBox3d& b = snippet.occupancy_bounds;
  put("occupancy_bounds",
      NpyBytes<double>(
          {2, 3},
          b.isEmpty()
              ? std::vector<double>(6, 0.0)
              : std::vector<double>{
                    b.min().x(), b.min().y(), b.min().z(), b.max().x(), b.max().y(), b.max().z()}));
  put_pose("T_world_reference", labels.candidate_set.T_world_reference);

  const int64_t count = static_cast<int64_t>(labels.candidates.size());
  std::vector<double> poses, rri, chamfer, accuracy, completeness;
  std::vector<int32_t> shell, points;
  std::vector<uint8_t> valid;
  std::vector<float> hit_ratio;
  for (const oracle::CandidateLabel& c : labels.candidates) {
    const std::array<double, 12> m = c.T_world_cam.ToRowMajor3x4();
    poses.insert(poses.end(), m.begin(), m.end());
    shell.push_back(c.shell_index);
    valid.push_back(c.valid ? 1 : 0);
    rri.push_back(c.rri);
    chamfer.push_back(c.after.chamfer());
    accuracy.push_back(c.after.accuracy);
    completeness.push_back(c.after.completeness);
    points.push_back(c.num_points);
    hit_ratio.push_back(static_cast<float>(c.hit_ratio));
  }
  put("candidates_T_world_cam", NpyBytes<double>({count, 3, 4}, poses));
  put("candidates_shell_index", NpyBytes<int32_t>({count}, shell));
  put("candidates_valid", NpyBytes<uint8_t>({count}, valid));
  put("rri", NpyBytes<double>({count}, rri));
  put("chamfer_after", NpyBytes<double>({count}, chamfer));
  put("accuracy_after", NpyBytes<double>({count}, accuracy));
  put("completeness_after", NpyBytes<double>({count}, completeness));
  put("candidates_num_points", NpyBytes<int32_t>({count}, points));
  put("candidates_hit_ratio", NpyBytes<float>({count}, hit_ratio));
  for (const std::string& block : blocks) {
    if (block == "depths") {
      std::vector<float> depths;
      for (const oracle::CandidateRender& render : labels.renders) {
        depths.insert(depths.end(), render.depth_m.begin(), render.depth_m.end());
      }
      put("depths", NpyBytes<float>({count, camera.height(), camera.width()}, depths));
    } else if (block == "vin_features") {
      std::vector<geometry::Rigid3d> cameras;
      for (const oracle::CandidateLabel& c : labels.candidates) cameras.push_back(c.T_world_cam);
      const vin::SnippetFeatures features =
          vin::ComputeSnippetFeatures(snippet, cameras, camera, feature_options);
      const int64_t v = features.field.size, g = feature_options.semidense_grid;
      put_pose("vin_T_world_voxel", features.field.T_world_voxel);
      put("vin_scene_field",
          NpyBytes<float>({vin::kNumSceneChannels, v, v, v}, features.field.channels));
      std::vector<float> stats, voxel_stats;
      for (size_t c = 0; c < cameras.size(); ++c) {
        stats.insert(
            stats.end(), features.semidense_stats[c].begin(), features.semidense_stats[c].end());
        voxel_stats.insert(
            voxel_stats.end(), features.voxel_stats[c].begin(), features.voxel_stats[c].end());
      }
      put("vin_semidense_stats", NpyBytes<float>({count, 5}, stats));
      put("vin_semidense_grid", NpyBytes<float>({count, 3, g, g}, features.semidense_grids));
      put("vin_voxel_valid", NpyBytes<float>({count}, features.voxel_valid));
      put("vin_voxel_stats", NpyBytes<float>({count, 5}, voxel_stats));
    } else {
      throw ConfigError("unknown optional store block '" + block +
                        "'; known: depths, vin_features");
    }
  }

  // meta.json: the labels line (ids, camera, shell counts, CD before, per-candidate reasons).
  nlohmann::json meta =
      nlohmann::json::parse(oracle::SnippetLabelsJsonLine(labels, snippet, camera));
  meta["key"] = sample.key;
  for (nlohmann::json& candidate : meta["candidates"]) {
    candidate.erase("T_world_cam");  // in candidates_T_world_cam.npy
  }
  sample.members[sample.key + ".meta.json"] = meta.dump() + "\n";
  return sample;
}

StoredVinFeatures ReadVinFeatures(const store::LoadedSample& sample, double half_extent_m) {
  StoredVinFeatures stored;
  vin::SnippetFeatures& features = stored.features;
  const std::string where = sample.record.shard + ":" + sample.record.key;
  const NpyArray field = sample.Array("vin_scene_field");
  if (field.shape.size() != 4 || field.shape[0] != vin::kNumSceneChannels ||
      field.shape[1] != field.shape[2] || field.shape[1] != field.shape[3]) {
    throw ParseError(where, 0, "vin_scene_field", "expected shape [6, V, V, V]");
  }
  features.field.size = static_cast<int>(field.shape[1]);
  features.field.half_extent_m = half_extent_m;
  features.field.channels = NpyValues<float>(field, where + ".vin_scene_field.npy");
  features.field.T_world_voxel =
      geometry::Rigid3d::FromRowMajor3x4(sample.Values<double>("vin_T_world_voxel").data());
  const std::vector<double> cams = sample.Values<double>("candidates_T_world_cam");
  for (size_t c = 0; c + 11 < cams.size(); c += 12) {
    stored.T_world_cams.push_back(geometry::Rigid3d::FromRowMajor3x4(cams.data() + c));
  }
  const size_t count = stored.T_world_cams.size();
  const std::vector<float> stats = sample.Values<float>("vin_semidense_stats");
  const std::vector<float> voxel_stats = sample.Values<float>("vin_voxel_stats");
  features.semidense_grids = sample.Values<float>("vin_semidense_grid");
  features.voxel_valid = sample.Values<float>("vin_voxel_valid");
  if (stats.size() != 5 * count || voxel_stats.size() != 5 * count ||
      features.voxel_valid.size() != count ||
      features.semidense_grids.size() % (3 * std::max<size_t>(1, count)) != 0) {
    throw ParseError(
        where,
        0,
        "vin_*",
        "vin_features arrays do not match the " + std::to_string(count) + " candidates");
  }
  for (size_t c = 0; c < count; ++c) {
    features.semidense_stats.push_back(
        {stats[5 * c], stats[5 * c + 1], stats[5 * c + 2], stats[5 * c + 3], stats[5 * c + 4]});
    features.voxel_stats.push_back({voxel_stats[5 * c],
                                    voxel_stats[5 * c + 1],
                                    voxel_stats[5 * c + 2],
                                    voxel_stats[5 * c + 3],
                                    voxel_stats[5 * c + 4]});
  }
  stored.T_world_reference =
      geometry::Rigid3d::FromRowMajor3x4(sample.Values<double>("T_world_reference").data());
  return stored;
}

}  // namespace nbv::dataset
