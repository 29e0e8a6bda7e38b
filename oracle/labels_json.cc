// SPDX-License-Identifier: Apache-2.0
#include "oracle/labels_json.h"

#include <nlohmann/json.hpp>

namespace nbv::oracle {
namespace {

using nlohmann::json;

json MatrixJson(const geometry::Rigid3d& pose) { return json(pose.ToRowMajor4x4()); }

json TermsJson(const ChamferTerms& terms) {
  return {{"chamfer", terms.chamfer()},
          {"accuracy", terms.accuracy},
          {"completeness", terms.completeness},
          {"num_points", terms.num_points}};
}

json CameraObject(const geometry::CameraModel& camera) {
  return {
      {"model", geometry::ToString(camera.type())},
      {"width", camera.width()},
      {"height", camera.height()},
      {"params",
       std::vector<double>(camera.params().begin(), camera.params().begin() + camera.num_params())},
      {"valid_radius_px", camera.valid_radius_px()},
      {"max_solid_angle_rad", camera.max_solid_angle_rad()},
      {"frame", "RDF: x right, y down, z forward; pixel (0,0) is the centre of the top-left pixel"},
      {"depth", "metres along the optical axis (z), 0 = invalid"}};
}

}  // namespace

std::string SnippetLabelsJsonLine(const SnippetLabels& labels,
                                  const aria::Snippet& snippet,
                                  const geometry::CameraModel& camera) {
  json line;
  line["scene_id"] = labels.scene_id;
  line["snippet_id"] = labels.snippet_index;
  line["mesh_sha256"] = labels.mesh_sha256;
  line["valid"] = labels.valid;
  line["reason"] = ToString(labels.reason);
  line["num_semidense_points"] = labels.num_semidense_points;
  // Only with the point filters on, so default labels stay those of the paper's pipeline.
  if (snippet.point_filter.input > 0)
    line["point_filter"] = aria::PointFilterReportJson(snippet.point_filter);
  if (!snippet.T_world_rig.empty()) {
    line["reference_pose"] = {
        {"timestamp_us", snippet.timestamps_us.back()},
        {"T_world_rig", MatrixJson(snippet.last_T_world_rig())},
        {"T_world_reference", MatrixJson(labels.candidate_set.T_world_reference)},
        {"T_world_sampling", MatrixJson(labels.candidate_set.T_world_sampling)}};
  }
  line["camera"] = CameraObject(camera);
  const CandidateSet& set = labels.candidate_set;
  json rejected = json::object();
  for (const RejectionReason reason : {RejectionReason::kOutsideOccupancy,
                                       RejectionReason::kTooCloseToMesh,
                                       RejectionReason::kPathCollision,
                                       RejectionReason::kOverCap}) {
    rejected[ToString(reason)] = set.count(reason);
  }
  // The point rules' own reasons only where they rejected something: mesh-pruned labels keep the
  // bytes they always had.
  for (const RejectionReason reason : {RejectionReason::kUnobservedSpace,
                                       RejectionReason::kOutsideFloorCeiling,
                                       RejectionReason::kTooCloseToPoints,
                                       RejectionReason::kFacingSurface}) {
    if (set.count(reason) > 0) rejected[ToString(reason)] = set.count(reason);
  }
  line["shell"] = {{"draws", set.shell.size()}, {"kept", set.kept.size()}, {"rejected", rejected}};
  if (labels.valid) {
    line["crop_faces"] = labels.crop_faces;
    line["scoring_box"] = {{"min",
                            {labels.scoring_box.min().x(),
                             labels.scoring_box.min().y(),
                             labels.scoring_box.min().z()}},
                           {"max",
                            {labels.scoring_box.max().x(),
                             labels.scoring_box.max().y(),
                             labels.scoring_box.max().z()}}};
    line["before"] = TermsJson(labels.before);
  }
  // Only with entity labels on, so scene labels keep the bytes they always had.
  if (labels.entities_labeled) {
    json entities = json::array();
    for (const EntityLabel& entity : labels.entities) {
      const Eigen::AlignedBox3d& box = entity.entity.box_in_object;
      entities.push_back({{"uid", entity.entity.uid},
                          {"class", entity.entity.class_name},
                          {"T_world_object", MatrixJson(entity.entity.T_world_object)},
                          {"box_in_object",
                           {{"min", {box.min().x(), box.min().y(), box.min().z()}},
                            {"max", {box.max().x(), box.max().y(), box.max().z()}}}},
                          {"status", ToString(entity.status)},
                          {"distance_m", entity.distance_m},
                          {"crop_faces", entity.crop_faces},
                          {"before", TermsJson(entity.before)}});
    }
    line["entities"] = entities;
  }
  json candidates = json::array();
  for (const CandidateLabel& candidate : labels.candidates) {
    candidates.push_back({{"shell_index", candidate.shell_index},
                          {"T_world_cam", MatrixJson(candidate.T_world_cam)},
                          {"valid", candidate.valid},
                          {"reason", ToString(candidate.reason)},
                          {"rri", candidate.rri},
                          {"after", TermsJson(candidate.after)},
                          {"num_points", candidate.num_points},
                          {"hit_ratio", candidate.hit_ratio}});
    if (labels.entities_labeled) {
      const size_t c = candidates.size() - 1;
      json per_entity = json::array();
      for (const EntityLabel& entity : labels.entities) {
        if (entity.status != EntityLabelStatus::kOk) {
          per_entity.push_back({{"status", ToString(entity.status)}});
          continue;
        }
        const EntityCandidateLabel& label = entity.candidates[c];
        per_entity.push_back({{"status", ToString(label.status)},
                              {"rri", label.rri},
                              {"after", TermsJson(label.after)},
                              {"num_points", label.num_points}});
      }
      candidates.back()["entities"] = per_entity;
      candidates.back()["rri_total"] = candidate.rri_total;
    }
  }
  line["candidates"] = candidates;
  return line.dump();
}

std::string SnippetTimesJsonLine(const SnippetLabels& labels) {
  const StageTimes& t = labels.times;
  return json{{"scene_id", labels.scene_id},
              {"snippet_id", labels.snippet_index},
              {"timings_ms",
               {{"candidates", t.candidates_ms},
                {"render", t.render_ms},
                {"point_to_mesh", t.point_to_mesh_ms},
                {"mesh_to_points", t.mesh_to_points_ms},
                {"entities", t.entities_ms},
                {"total", t.total_ms}}}}
      .dump();
}

}  // namespace nbv::oracle
