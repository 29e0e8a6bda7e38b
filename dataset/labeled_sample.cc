// SPDX-License-Identifier: Apache-2.0
#include "dataset/labeled_sample.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "geometry/rig_frames.h"
#include "oracle/labels_json.h"
#include "util/errors.h"
#include "util/npy.h"
#include "vin/features/vin_features.h"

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
  auto put_qt = [&](const std::string& field, const std::vector<geometry::Rigid3d>& poses) {
    std::vector<double> values;
    for (const geometry::Rigid3d& pose : poses) {
      const std::array<double, 7> qt = pose.ToQt();
      values.insert(values.end(), qt.begin(), qt.end());
    }
    put(field, NpyBytes<double>({static_cast<int64_t>(poses.size()), 7}, values));
  };

  const int64_t n = static_cast<int64_t>(snippet.num_points());
  if (snippet.point_uids.size() != snippet.num_points()) {
    throw ConfigError("snippet " + snippet.scene_id + "/" + std::to_string(snippet.index) + ": " +
                      std::to_string(snippet.point_uids.size()) + " point uids for " +
                      std::to_string(n) + " points");
  }
  std::vector<float> xyz;
  xyz.reserve(3 * n);
  for (const Eigen::Vector3f& p : snippet.points_world)
    xyz.insert(xyz.end(), {p.x(), p.y(), p.z()});
  put("points_world", NpyBytes<float>({n, 3}, xyz));
  put("points_uid", NpyBytes<uint64_t>({n}, snippet.point_uids));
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
  put_qt("frames_T_world_rig_qt", snippet.T_world_rig);
  put_qt("T_rig_rgb_qt", {snippet.T_rig_rgb});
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
  const oracle::CandidateSet& set = labels.candidate_set;
  put_pose("T_world_reference", set.T_world_reference);
  put_qt("reference_qt", {set.T_world_reference, set.T_world_sampling});
  std::vector<geometry::Rigid3d> shell_poses;
  std::vector<uint8_t> rejections;
  for (const oracle::Candidate& draw : set.shell) {
    shell_poses.push_back(draw.T_world_cam);
    rejections.push_back(static_cast<uint8_t>(draw.rejection));
  }
  put_qt("shell_T_world_cam_qt", shell_poses);
  put("shell_rejection", NpyBytes<uint8_t>({static_cast<int64_t>(rejections.size())}, rejections));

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
      put("vin_voxel_valid", NpyBytes<float>({count}, features.voxel_evidence));
      put("vin_voxel_stats", NpyBytes<float>({count, 5}, voxel_stats));
    } else if (block == "entities") {
      if (!labels.entities_labeled) {
        throw ConfigError(
            "store block entities: snippet " + sample.key +
            " has no entity labels (set entities.max_per_snippet, .uids or .classes)");
      }
      const int64_t e = static_cast<int64_t>(labels.entities.size());
      std::vector<int64_t> uids;
      std::vector<geometry::Rigid3d> object_poses;
      std::vector<double> boxes, entity_rri(static_cast<size_t>(count * e), 0.0), total;
      for (int64_t k = 0; k < e; ++k) {
        const oracle::EntityLabel& entity = labels.entities[static_cast<size_t>(k)];
        uids.push_back(entity.entity.uid);
        object_poses.push_back(entity.entity.T_world_object);
        const Eigen::AlignedBox3d& box = entity.entity.box_in_object;
        boxes.insert(boxes.end(),
                     {box.min().x(),
                      box.min().y(),
                      box.min().z(),
                      box.max().x(),
                      box.max().y(),
                      box.max().z()});
        if (entity.status != oracle::EntityLabelStatus::kOk) continue;
        for (int64_t c = 0; c < count; ++c)
          entity_rri[static_cast<size_t>(c * e + k)] =
              entity.candidates[static_cast<size_t>(c)].rri;
      }
      for (const oracle::CandidateLabel& c : labels.candidates) total.push_back(c.rri_total);
      put("entity_uid", NpyBytes<int64_t>({e}, uids));
      put_qt("entity_T_world_object_qt", object_poses);
      put("entity_box_in_object", NpyBytes<double>({e, 2, 3}, boxes));
      put("entity_rri", NpyBytes<double>({count, e}, entity_rri));
      put("rri_total", NpyBytes<double>({count}, total));
    } else {
      throw ConfigError("unknown optional store block '" + block +
                        "'; known: depths, vin_features, entities");
    }
  }
  const bool entity_block = std::find(blocks.begin(), blocks.end(), "entities") != blocks.end();

  // meta.json: the labels line (ids, camera, shell counts, CD before, per-candidate reasons).
  nlohmann::json meta =
      nlohmann::json::parse(oracle::SnippetLabelsJsonLine(labels, snippet, camera));
  meta["key"] = sample.key;
  for (nlohmann::json& candidate : meta["candidates"]) {
    candidate.erase("T_world_cam");  // in candidates_T_world_cam.npy
    if (!entity_block) {
      candidate.erase("entities");
      candidate.erase("rri_total");
    }
  }
  // Entity labels travel with their block only (the object poses exactly, in its .npy members).
  if (!entity_block) {
    meta.erase("entities");
  } else {
    for (nlohmann::json& entity : meta["entities"]) entity.erase("T_world_object");
  }
  sample.members[sample.key + ".meta.json"] = meta.dump() + "\n";
  return sample;
}

namespace {

// The poses of a `[K, 7]` qt member, K checked against `expected` (-1: any).
std::vector<geometry::Rigid3d> ReadQt(const store::LoadedSample& sample,
                                      const std::string& field,
                                      int64_t expected) {
  const NpyArray array = sample.Array(field);
  const std::string where = sample.record.shard + ":" + sample.record.key;
  if (array.shape.size() != 2 || array.shape[1] != 7 ||
      (expected >= 0 && array.shape[0] != expected)) {
    throw ParseError(where,
                     0,
                     field,
                     "expected shape [" + (expected >= 0 ? std::to_string(expected) : "K") +
                         ", 7] (qw qx qy qz tx ty tz)");
  }
  const std::vector<double> values = NpyValues<double>(array, where + "." + field + ".npy");
  std::vector<geometry::Rigid3d> poses;
  for (size_t i = 0; i < values.size(); i += 7) {
    if (!geometry::Rigid3d::IsValidQt(values.data() + i))
      throw ParseError(where, 0, field, "pose not finite with a unit quaternion");
    poses.push_back(geometry::Rigid3d::FromQt(values.data() + i));
  }
  return poses;
}

oracle::ChamferTerms TermsFrom(const nlohmann::json& terms) {
  return {terms.at("accuracy").get<double>(),
          terms.at("completeness").get<double>(),
          terms.at("num_points").get<int64_t>()};
}

geometry::CameraModel CameraFrom(const nlohmann::json& camera) {
  return geometry::CameraModel::FromParams(
      geometry::CameraModelTypeFromString(camera.at("model").get<std::string>()),
      camera.at("params").get<std::vector<double>>(),
      camera.at("width").get<int>(),
      camera.at("height").get<int>(),
      camera.at("valid_radius_px").get<double>(),
      camera.at("max_solid_angle_rad").get<double>());
}

// The entities block and meta.json's entity labels into `labels` (the candidates already read).
void ReadEntityLabels(const store::LoadedSample& sample,
                      const nlohmann::json& meta,
                      oracle::SnippetLabels* labels) {
  const std::string where = sample.record.shard + ":" + sample.record.key;
  const std::vector<int64_t> uids = sample.Values<int64_t>("entity_uid");
  const std::vector<geometry::Rigid3d> poses =
      ReadQt(sample, "entity_T_world_object_qt", static_cast<int64_t>(uids.size()));
  const std::vector<double> boxes = sample.Values<double>("entity_box_in_object");
  const std::vector<double> totals = sample.Values<double>("rri_total");
  const size_t count = labels->candidates.size();
  if (boxes.size() != 6 * uids.size() || totals.size() != count)
    throw ParseError(
        where, 0, "entity_*", "entity arrays do not match the entities and candidates");
  for (const double value : boxes) {
    if (!std::isfinite(value)) throw ParseError(where, 0, "entity_box_in_object", "not finite");
  }
  labels->entities_labeled = true;
  try {
    const nlohmann::json& entities = meta.at("entities");
    if (entities.size() != uids.size())
      throw ConfigError(std::to_string(entities.size()) + " entities for " +
                        std::to_string(uids.size()) + " in entity_uid");
    for (size_t k = 0; k < uids.size(); ++k) {
      const nlohmann::json& entry = entities[k];
      oracle::EntityLabel entity;
      entity.entity.uid = entry.at("uid").get<int64_t>();
      if (entity.entity.uid != uids[k])
        throw ConfigError("entity " + std::to_string(k) + " is not object " +
                          std::to_string(uids[k]));
      entity.entity.class_name = entry.at("class").get<std::string>();
      entity.entity.T_world_object = poses[k];
      entity.entity.box_in_object = Eigen::AlignedBox3d(
          Eigen::Vector3d(boxes[6 * k], boxes[6 * k + 1], boxes[6 * k + 2]),
          Eigen::Vector3d(boxes[6 * k + 3], boxes[6 * k + 4], boxes[6 * k + 5]));
      entity.status = oracle::EntityLabelStatusNames().Parse(entry.at("status").get<std::string>());
      entity.distance_m = entry.at("distance_m").get<double>();
      entity.crop_faces = entry.at("crop_faces").get<int>();
      entity.before = TermsFrom(entry.at("before"));
      if (entity.status == oracle::EntityLabelStatus::kOk) {
        for (size_t c = 0; c < count; ++c) {
          const nlohmann::json& term = meta.at("candidates")[c].at("entities").at(k);
          oracle::EntityCandidateLabel candidate;
          candidate.status =
              oracle::EntityLabelStatusNames().Parse(term.at("status").get<std::string>());
          candidate.rri = term.at("rri").get<double>();
          candidate.after = TermsFrom(term.at("after"));
          candidate.num_points = term.at("num_points").get<int>();
          entity.candidates.push_back(candidate);
        }
      }
      labels->entities.push_back(std::move(entity));
    }
    for (size_t c = 0; c < count; ++c) labels->candidates[c].rri_total = totals[c];
  } catch (const nlohmann::json::exception& error) {
    throw ParseError(where, 0, "meta.json entities", error.what());
  } catch (const ConfigError& error) {
    throw ParseError(where, 0, "meta.json entities", error.what());
  }
}

}  // namespace

LabeledSnippet ReadLabeledSample(const store::LoadedSample& sample) {
  const std::string where = sample.record.shard + ":" + sample.record.key;
  LabeledSnippet out;
  aria::Snippet& snippet = out.snippet;
  oracle::SnippetLabels& labels = out.labels;

  const std::vector<float> xyz = sample.Values<float>("points_world");
  snippet.point_uids = sample.Values<uint64_t>("points_uid");
  snippet.inv_dist_std = sample.Values<float>("points_inv_dist_std");
  snippet.dist_std = sample.Values<float>("points_dist_std");
  snippet.num_observations = sample.Values<int32_t>("points_num_obs");
  const size_t n = snippet.point_uids.size();
  if (xyz.size() != 3 * n || snippet.inv_dist_std.size() != n || snippet.dist_std.size() != n ||
      snippet.num_observations.size() != n) {
    throw ParseError(where, 0, "points_*", "point arrays of different lengths");
  }
  for (size_t i = 0; i < xyz.size(); i += 3) {
    if (!std::isfinite(xyz[i]) || !std::isfinite(xyz[i + 1]) || !std::isfinite(xyz[i + 2]))
      throw ParseError(where, 0, "points_world", "non-finite point");
    snippet.points_world.emplace_back(xyz[i], xyz[i + 1], xyz[i + 2]);
  }
  snippet.timestamps_us = sample.Values<int64_t>("frames_timestamp_us");
  snippet.T_world_rig =
      ReadQt(sample, "frames_T_world_rig_qt", static_cast<int64_t>(snippet.timestamps_us.size()));
  if (snippet.T_world_rig.empty()) throw ParseError(where, 0, "frames_T_world_rig_qt", "no frames");
  snippet.T_rig_rgb = ReadQt(sample, "T_rig_rgb_qt", 1).front();
  const std::vector<double> gravity = sample.Values<double>("gravity_world");
  const std::vector<double> bounds = sample.Values<double>("occupancy_bounds");
  if (gravity.size() != 3 || bounds.size() != 6)
    throw ParseError(where, 0, "gravity_world, occupancy_bounds", "expected 3 and 6 values");
  snippet.gravity_world = Eigen::Vector3d(gravity[0], gravity[1], gravity[2]);
  if (!geometry::IsPlausibleGravity(snippet.gravity_world))
    throw ParseError(where, 0, "gravity_world", "norm outside [4.9, 19.6] m/s^2");
  if (n > 0) {  // MakeSample writes zeros for the empty box of an empty P_t
    snippet.occupancy_bounds =
        Eigen::AlignedBox3d(Eigen::Vector3d(bounds[0], bounds[1], bounds[2]),
                            Eigen::Vector3d(bounds[3], bounds[4], bounds[5]));
  }

  nlohmann::json meta;
  try {
    meta = nlohmann::json::parse(sample.Meta());
    snippet.scene_id = meta.at("scene_id").get<std::string>();
    snippet.index = meta.at("snippet_id").get<int>();
    if (snippet.scene_id != sample.record.scene_id || snippet.index != sample.record.snippet_id)
      throw ConfigError("ids differ from the index's");
    if (snippet.index >= aria::kEpisodeIndexStride) {
      snippet.episode_step = snippet.index / aria::kEpisodeIndexStride;
      snippet.episode_start = snippet.index % aria::kEpisodeIndexStride;
    }
    labels.scene_id = snippet.scene_id;
    labels.snippet_index = snippet.index;
    labels.mesh_sha256 = meta.at("mesh_sha256").get<std::string>();
    labels.valid = meta.at("valid").get<bool>();
    labels.reason = oracle::LabelStatusNames().Parse(meta.at("reason").get<std::string>());
    labels.num_semidense_points = meta.at("num_semidense_points").get<int>();
    if (meta.contains("point_filter"))
      snippet.point_filter = aria::PointFilterReportFromJson(meta.at("point_filter"));
    out.camera = CameraFrom(meta.at("camera"));
    if (labels.valid) {
      labels.crop_faces = meta.at("crop_faces").get<int>();
      const auto low = meta.at("scoring_box").at("min").get<std::array<double, 3>>();
      const auto high = meta.at("scoring_box").at("max").get<std::array<double, 3>>();
      labels.scoring_box = Eigen::AlignedBox3d(Eigen::Vector3d(low[0], low[1], low[2]),
                                               Eigen::Vector3d(high[0], high[1], high[2]));
      labels.before = TermsFrom(meta.at("before"));
    }
  } catch (const nlohmann::json::exception& error) {
    throw ParseError(where, 0, "meta.json", error.what());
  } catch (const ConfigError& error) {
    throw ParseError(where, 0, "meta.json", error.what());
  }

  oracle::CandidateSet& set = labels.candidate_set;
  const std::vector<geometry::Rigid3d> reference = ReadQt(sample, "reference_qt", 2);
  set.T_world_reference = reference[0];
  set.T_world_sampling = reference[1];
  const std::vector<uint8_t> rejections = sample.Values<uint8_t>("shell_rejection");
  const std::vector<geometry::Rigid3d> shell =
      ReadQt(sample, "shell_T_world_cam_qt", static_cast<int64_t>(rejections.size()));
  for (size_t i = 0; i < shell.size(); ++i) {
    oracle::Candidate draw;
    draw.shell_index = static_cast<int>(i);
    draw.T_world_cam = shell[i];
    try {
      draw.rejection = oracle::RejectionReasonFromCode(rejections[i]);
    } catch (const ConfigError& error) {
      throw ParseError(where, 0, "shell_rejection", error.what());
    }
    if (draw.rejection == oracle::RejectionReason::kNone) set.kept.push_back(draw.shell_index);
    set.shell.push_back(draw);
  }

  const std::vector<int32_t> shell_index = sample.Values<int32_t>("candidates_shell_index");
  const nlohmann::json& candidates = meta.at("candidates");
  if (shell_index.size() != set.kept.size() || candidates.size() != set.kept.size()) {
    throw ParseError(where,
                     0,
                     "candidates_shell_index",
                     std::to_string(shell_index.size()) + " candidates, " +
                         std::to_string(set.kept.size()) + " kept shell draws, " +
                         std::to_string(candidates.size()) + " in meta.json");
  }
  try {
    for (size_t c = 0; c < set.kept.size(); ++c) {
      const nlohmann::json& entry = candidates[c];
      oracle::CandidateLabel label;
      label.shell_index = set.kept[c];
      if (shell_index[c] != label.shell_index ||
          entry.at("shell_index").get<int>() != label.shell_index)
        throw ConfigError("candidate " + std::to_string(c) + " is not kept draw " +
                          std::to_string(label.shell_index));
      label.T_world_cam = set.shell[static_cast<size_t>(label.shell_index)].T_world_cam;
      label.valid = entry.at("valid").get<bool>();
      label.reason = oracle::LabelStatusNames().Parse(entry.at("reason").get<std::string>());
      label.rri = entry.at("rri").get<double>();
      label.after = TermsFrom(entry.at("after"));
      label.num_points = entry.at("num_points").get<int>();
      label.hit_ratio = entry.at("hit_ratio").get<double>();
      labels.candidates.push_back(label);
    }
  } catch (const nlohmann::json::exception& error) {
    throw ParseError(where, 0, "meta.json", error.what());
  } catch (const ConfigError& error) {
    throw ParseError(where, 0, "meta.json candidates", error.what());
  }
  if (meta.contains("entities")) ReadEntityLabels(sample, meta, &labels);
  return out;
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
  stored.T_world_frames = ReadQt(sample, "frames_T_world_rig_qt", -1);
  const std::vector<double> cams = sample.Values<double>("candidates_T_world_cam");
  for (size_t c = 0; c + 11 < cams.size(); c += 12) {
    stored.T_world_cams.push_back(geometry::Rigid3d::FromRowMajor3x4(cams.data() + c));
  }
  const size_t count = stored.T_world_cams.size();
  const std::vector<float> stats = sample.Values<float>("vin_semidense_stats");
  const std::vector<float> voxel_stats = sample.Values<float>("vin_voxel_stats");
  features.semidense_grids = sample.Values<float>("vin_semidense_grid");
  features.voxel_evidence = sample.Values<float>("vin_voxel_valid");
  if (stats.size() != 5 * count || voxel_stats.size() != 5 * count ||
      features.voxel_evidence.size() != count ||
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
