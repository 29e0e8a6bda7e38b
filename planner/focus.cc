// SPDX-License-Identifier: Apache-2.0
#include "planner/focus.h"

#include <algorithm>
#include <set>

#include "oracle/entity_labels.h"
#include "oracle/mesh_crop.h"
#include "util/csv_reader.h"
#include "util/errors.h"

namespace nbv::planner {
namespace {

// Why the start cannot focus on `entity` ("" when it can).
std::string Unfocusable(const aria::Entity& entity,
                        const aria::Snippet& start,
                        const geometry::TriangleMesh& mesh,
                        double margin_m) {
  const oracle::EntityRegion region = oracle::EntityRegion::Of(entity, margin_m);
  const bool seen = std::any_of(start.points_world.begin(),
                                start.points_world.end(),
                                [&](const Eigen::Vector3f& p) { return region.Contains(p); });
  if (!seen) return "no point of the start's reconstruction in its region";
  if (oracle::CropMesh(mesh, region.T_world_region, region.box).mesh.num_faces() == 0)
    return "no mesh face in its region";
  return "";
}

}  // namespace

std::string FocusName(const aria::Entity& entity) {
  return (entity.uid < 0 ? "box " : "uid ") + std::to_string(entity.uid) +
         (entity.class_name.empty() ? "" : " (" + entity.class_name + ")");
}

std::vector<aria::Entity> ResolveFocus(const std::vector<std::string>& specs,
                                       const std::vector<aria::Entity>& scene_entities,
                                       const std::vector<aria::Entity>& user_boxes,
                                       const aria::Snippet& start,
                                       const geometry::TriangleMesh& mesh,
                                       double margin_m,
                                       double world_bound_m,
                                       std::vector<std::string>* skipped) {
  const Eigen::Vector3d rig = start.last_T_world_rig().translation;
  // The scene's entities nearest first (ties by uid).
  std::vector<std::pair<double, const aria::Entity*>> near;
  for (const aria::Entity& entity : scene_entities)
    near.emplace_back(oracle::EntityRegion::Of(entity, margin_m).Distance(rig), &entity);
  std::stable_sort(
      near.begin(), near.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<const aria::Entity*> by_distance;
  for (const auto& [distance, entity] : near) by_distance.push_back(entity);
  std::vector<aria::Entity> focus;
  std::set<int64_t> taken;
  const std::string at = "start snippet " + std::to_string(start.index) + " of " + start.scene_id;
  auto add = [&](const aria::Entity& entity) {
    if (!taken.insert(entity.uid).second) return;
    const std::string why = Unfocusable(entity, start, mesh, margin_m);
    if (why.empty()) {
      focus.push_back(entity);
    } else {
      skipped->push_back(at + ": focus " + FocusName(entity) + " left out: " + why);
    }
  };
  int64_t box_uid = -1 - static_cast<int64_t>(user_boxes.size());
  for (const std::string& spec : specs) {
    if (spec.rfind("box:", 0) == 0) {
      add(aria::ParseEntityBox(spec.substr(4), box_uid--, "--focus", world_bound_m));
    } else if (spec.rfind("near:", 0) == 0) {
      const std::optional<int64_t> count = ParseInt64(spec.substr(5));
      if (!count || *count < 1)
        throw ConfigError("--focus " + spec + ": near:N needs a count N >= 1");
      std::set<std::string> classes;
      int found = 0;
      for (const aria::Entity* entity : by_distance) {
        if (found == *count) break;
        if (classes.count(entity->class_name) > 0 || taken.count(entity->uid) > 0) continue;
        if (!Unfocusable(*entity, start, mesh, margin_m).empty()) continue;
        classes.insert(entity->class_name);
        taken.insert(entity->uid);
        focus.push_back(*entity);  // checked just above: not through add(), which checks again
        ++found;
      }
      if (found < *count)
        skipped->push_back(at + ": --focus " + spec + " found " + std::to_string(found) +
                           " entities of different classes to focus on");
    } else if (const std::optional<int64_t> uid = ParseInt64(spec)) {
      const auto it = std::find_if(scene_entities.begin(),
                                   scene_entities.end(),
                                   [&](const aria::Entity& entity) { return entity.uid == *uid; });
      if (it == scene_entities.end())
        throw ConfigError("--focus " + spec + ": scene " + start.scene_id + " has no object " +
                          spec);
      add(*it);
    } else {
      const auto it = std::find_if(by_distance.begin(),
                                   by_distance.end(),
                                   [&](const aria::Entity* e) { return e->class_name == spec; });
      if (it == by_distance.end()) {
        skipped->push_back(at + ": --focus " + spec + ": no object of that class in the scene");
      } else {
        add(**it);
      }
    }
  }
  for (const aria::Entity& box : user_boxes) add(box);
  return focus;
}

Focus MakeFocus(const aria::Entity& entity,
                const geometry::TriangleMesh& mesh,
                double margin_m,
                const MetricsOptions& options,
                uint64_t seed) {
  Focus focus;
  focus.entity = entity;
  focus.region = std::make_unique<EvaluationRegion>(
      mesh, oracle::EntityRegion::Of(entity, margin_m), options, seed);
  return focus;
}

}  // namespace nbv::planner
