// SPDX-License-Identifier: Apache-2.0
#include "oracle/job/label_viewer.h"

#include <algorithm>

#include "oracle/candidate_rules.h"
#include "oracle/mesh_preparation.h"

namespace nbv::oracle {

geometry::TriangleMesh DisplayMesh(const geometry::TriangleMesh& mesh, size_t max_faces) {
  if (mesh.num_faces() <= max_faces) return mesh;
  return DecimateMesh(mesh, static_cast<double>(max_faces) / static_cast<double>(mesh.num_faces()));
}

viz::ViewerEntity ViewerEntityOf(const aria::Entity& entity, const std::string& status) {
  viz::ViewerEntity out;
  out.uid = entity.uid;
  out.class_name = entity.class_name;
  out.status = status;
  out.T_world_object = entity.T_world_object;
  out.box_min = entity.box_in_object.min();
  out.box_max = entity.box_in_object.max();
  return out;
}

viz::ViewerData SnippetViewerData(const aria::Snippet& snippet,
                                  const SnippetLabels* labels_or_null,
                                  const geometry::TriangleMesh& display_mesh,
                                  const geometry::CameraModel& camera) {
  viz::ViewerData data;
  data.title = "scene " + snippet.scene_id + ", snippet " + std::to_string(snippet.index);
  data.scene_id = snippet.scene_id;
  data.snippet_index = snippet.index;
  data.mesh = display_mesh;
  data.points = snippet.points_world;
  data.inv_dist_std = snippet.inv_dist_std;
  data.T_world_rig = snippet.T_world_rig;
  data.image_width = camera.width();
  data.image_height = camera.height();
  data.fx = camera.fx();
  data.fy = camera.fy();
  data.cx = camera.cx();
  data.cy = camera.cy();
  if (labels_or_null == nullptr) return data;
  const SnippetLabels& labels = *labels_or_null;
  if (labels.reason == LabelStatus::kOk) {
    data.accuracy_before = labels.before.accuracy;
    data.completeness_before = labels.before.completeness;
    data.chamfer_before = labels.before.chamfer();
  }
  for (const EntityLabel& label : labels.entities)
    data.entities.push_back(ViewerEntityOf(label.entity, ToString(label.status)));
  const CandidateSet& set = labels.candidate_set;
  std::vector<int> kept_of_shell(set.shell.size(), -1);
  for (size_t k = 0; k < labels.candidates.size(); ++k) {
    const int shell_index = labels.candidates[k].shell_index;
    if (shell_index >= 0 && static_cast<size_t>(shell_index) < kept_of_shell.size())
      kept_of_shell[shell_index] = static_cast<int>(k);
  }
  for (size_t s = 0; s < set.shell.size(); ++s) {
    viz::ViewerCandidate c;
    c.shell_index = set.shell[s].shell_index;
    c.T_world_cam = set.shell[s].T_world_cam;
    c.rejection = ToString(set.shell[s].rejection);
    const int k = kept_of_shell[s];
    c.kept = k >= 0;
    if (c.kept) {
      const CandidateLabel& label = labels.candidates[k];
      c.kept_index = k;
      c.valid = label.valid;
      c.status = ToString(label.reason);
      c.rri = label.rri;
      c.accuracy = label.after.accuracy;
      c.completeness = label.after.completeness;
      c.chamfer = label.after.chamfer();
      c.num_points = label.num_points;
      c.hit_ratio = label.hit_ratio;
      if (static_cast<size_t>(k) < labels.renders.size()) c.depth = labels.renders[k].depth_m;
      for (const EntityLabel& entity : labels.entities) {
        c.entity_rri.push_back(entity.status == EntityLabelStatus::kOk
                                   ? std::optional<double>(entity.candidates[k].rri)
                                   : std::nullopt);
      }
    }
    data.candidates.push_back(std::move(c));
  }
  return data;
}

}  // namespace nbv::oracle
