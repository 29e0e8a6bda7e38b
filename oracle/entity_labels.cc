// SPDX-License-Identifier: Apache-2.0
#include "oracle/entity_labels.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>

#include "oracle/mesh_crop.h"
#include "oracle/point_cloud_tree.h"
#include "util/check.h"
#include "util/csv_reader.h"
#include "util/errors.h"
#include "util/options_check.h"
#include "util/parallel.h"

namespace nbv::oracle {

EntityRegion EntityRegion::Of(const aria::Entity& entity, double margin_m) {
  EntityRegion region;
  region.T_world_region = entity.T_world_object;
  region.T_region_world = entity.T_world_object.Inverse();
  region.box = entity.box_in_object;
  region.box.min().array() -= margin_m;
  region.box.max().array() += margin_m;
  return region;
}

bool EntityRegion::Contains(const Eigen::Vector3f& point_world) const {
  return box.contains(T_region_world * point_world.cast<double>());
}

double EntityRegion::Distance(const Eigen::Vector3d& point_world) const {
  return box.exteriorDistance(T_region_world * point_world);
}

bool EntityOptions::Check(std::string* error) const {
  bool uids_parse = true;
  for (const std::string& uid : SplitList(uids)) uids_parse = uids_parse && ParseInt64(uid);
  return OptionsCheck("EntityOptions", error)
      .Require(max_per_snippet >= 0, "max_per_snippet", ">= 0", max_per_snippet)
      .Require(std::isfinite(radius_m) && radius_m >= 0, "radius_m", "finite, >= 0", radius_m)
      .Require(std::isfinite(margin_m) && margin_m >= 0, "margin_m", "finite, >= 0", margin_m)
      .Require(std::isfinite(entity_weight) && std::isfinite(scene_weight),
               "entity_weight, scene_weight",
               "finite",
               entity_weight,
               scene_weight)
      .Require(uids_parse, "uids", "comma-separated integers", uids)
      .ok();
}

std::vector<const aria::Entity*> SelectEntities(const std::vector<aria::Entity>& entities,
                                                const Eigen::Vector3d& rig_position,
                                                const EntityOptions& options) {
  std::set<int64_t> named_uids;
  for (const std::string& uid : SplitList(options.uids)) {
    const std::optional<int64_t> value = ParseInt64(uid);
    if (!value) throw ConfigError("entities.uids: '" + uid + "' is not an object uid");
    const bool known = std::any_of(
        entities.begin(), entities.end(), [&](const aria::Entity& e) { return e.uid == *value; });
    if (!known) throw ConfigError("entities.uids: the scene has no object " + uid);
    named_uids.insert(*value);
  }
  const std::vector<std::string> named_classes = SplitList(options.classes);
  std::vector<std::pair<double, const aria::Entity*>> near;
  std::vector<const aria::Entity*> selected;
  for (const aria::Entity& entity : entities) {
    const bool named = named_uids.count(entity.uid) > 0 ||
                       std::find(named_classes.begin(), named_classes.end(), entity.class_name) !=
                           named_classes.end();
    if (named) {
      selected.push_back(&entity);
      continue;
    }
    const double distance = EntityRegion::Of(entity, options.margin_m).Distance(rig_position);
    if (distance <= options.radius_m) near.emplace_back(distance, &entity);
  }
  // Ties broken by uid (the entities are in uid order), so the selection is deterministic.
  std::stable_sort(
      near.begin(), near.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (size_t i = 0; i < near.size() && static_cast<int>(i) < options.max_per_snippet; ++i)
    selected.push_back(near[i].second);
  std::sort(selected.begin(), selected.end(), [](const aria::Entity* a, const aria::Entity* b) {
    return a->uid < b->uid;
  });
  return selected;
}

const EnumNames<EntityLabelStatus>& EntityLabelStatusNames() {
  static const EnumNames<EntityLabelStatus> kNames(
      "entity label status",
      {{EntityLabelStatus::kOk, "ok"},
       {EntityLabelStatus::kEmptyCrop, "empty_crop"},
       {EntityLabelStatus::kNoRegionPoints, "no_region_points"},
       {EntityLabelStatus::kMissesRegion, "misses_region"},
       {EntityLabelStatus::kCandidateInvalid, "candidate_invalid"}});
  return kNames;
}

std::string ToString(EntityLabelStatus status) { return EntityLabelStatusNames().Name(status); }

EntityLabel LabelEntity(const aria::Entity& entity,
                        const EntityRegion& region,
                        const geometry::TriangleMesh& mesh,
                        const geometry::MeshRaycaster& raycaster,
                        const std::vector<Eigen::Vector3f>& base_points,
                        const std::vector<CandidateRender>& renders,
                        const std::vector<bool>& candidate_valid,
                        int num_threads) {
  NBV_CHECK(renders.size() == candidate_valid.size()) << "one validity per render";
  EntityLabel label;
  label.entity = entity;
  const CroppedMesh crop = CropMesh(mesh, region.T_world_region, region.box);
  label.crop_faces = static_cast<int>(crop.mesh.num_faces());
  std::vector<Eigen::Vector3f> base;
  for (const Eigen::Vector3f& p : base_points) {
    if (region.Contains(p)) base.push_back(p);
  }
  label.before.num_points = static_cast<int64_t>(base.size());
  if (crop.mesh.num_faces() == 0) {
    label.status = EntityLabelStatus::kEmptyCrop;
    return label;
  }
  if (base.empty()) {
    label.status = EntityLabelStatus::kNoRegionPoints;
    return label;
  }
  const RriScorer scorer(crop, base, num_threads, &raycaster);
  label.before = scorer.before();
  label.candidates.resize(renders.size());
  ParallelFor(renders.size(), num_threads, [&](size_t c) {
    EntityCandidateLabel& candidate = label.candidates[c];
    candidate.after = label.before;
    if (!candidate_valid[c]) {
      candidate.status = EntityLabelStatus::kCandidateInvalid;
      return;
    }
    std::vector<Eigen::Vector3f> points;
    std::vector<uint32_t> faces;
    const CandidateRender& render = renders[c];
    for (size_t i = 0; i < render.points_world.size(); ++i) {
      if (!region.Contains(render.points_world[i])) continue;
      points.push_back(render.points_world[i]);
      faces.push_back(render.point_faces[i]);
    }
    candidate.num_points = static_cast<int>(points.size());
    if (points.empty()) {
      candidate.status = EntityLabelStatus::kMissesRegion;
      return;
    }
    candidate.after = scorer.After(points, &faces);
    candidate.rri =
        RelativeReconstructionImprovement(label.before.chamfer(), candidate.after.chamfer());
  });
  return label;
}

std::vector<Eigen::Vector3d> BoxSurfaceSamples(const aria::Entity& entity, double spacing_m) {
  const Eigen::AlignedBox3d& box = entity.box_in_object;
  const Eigen::Vector3d size = box.sizes();
  std::vector<Eigen::Vector3d> samples;
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    const int nu = std::max(1, static_cast<int>(std::ceil(size[u] / spacing_m)));
    const int nv = std::max(1, static_cast<int>(std::ceil(size[v] / spacing_m)));
    for (const double side : {box.min()[axis], box.max()[axis]}) {
      for (int i = 0; i < nu; ++i) {
        for (int j = 0; j < nv; ++j) {
          Eigen::Vector3d local;
          local[axis] = side;
          local[u] = box.min()[u] + (i + 0.5) * size[u] / nu;
          local[v] = box.min()[v] + (j + 0.5) * size[v] / nv;
          samples.push_back(entity.T_world_object * local);
        }
      }
    }
  }
  return samples;
}

EntityView ViewOfEntity(const aria::Entity& entity,
                        const std::vector<Eigen::Vector3f>& points,
                        const std::vector<geometry::Rigid3d>& T_world_cams,
                        const geometry::CameraModel& camera,
                        double z_near_m,
                        double z_far_m,
                        int num_threads) {
  constexpr double kSampleSpacingM = 0.05, kObservedRadiusM = 0.1;
  const std::vector<Eigen::Vector3d> samples = BoxSurfaceSamples(entity, kSampleSpacingM);
  const double radius_squared = kObservedRadiusM * kObservedRadiusM;
  std::vector<uint8_t> unobserved(samples.size(), 1);
  if (!points.empty()) {
    const PointCloudTree tree(points);
    for (size_t i = 0; i < samples.size(); ++i) {
      const Eigen::Vector3d& s = samples[i];
      unobserved[i] = tree.NearestSquaredDistance(s, s, s, radius_squared) >= radius_squared;
    }
  }
  const double total = static_cast<double>(samples.size());
  EntityView view;
  view.observed_share = 1.0 - std::accumulate(unobserved.begin(), unobserved.end(), 0.0) / total;
  view.in_view.resize(T_world_cams.size());
  view.unobserved_in_view.resize(T_world_cams.size());
  ParallelFor(T_world_cams.size(), num_threads, [&](size_t c) {
    const geometry::Rigid3d T_cam_world = T_world_cams[c].Inverse();
    int in_view = 0, unobserved_in_view = 0;
    for (size_t i = 0; i < samples.size(); ++i) {
      const Eigen::Vector3d p = T_cam_world * samples[i];
      if (!(p.z() > z_near_m && p.z() < z_far_m && camera.Project(p))) continue;
      ++in_view;
      unobserved_in_view += unobserved[i];
    }
    view.in_view[c] = in_view / total;
    view.unobserved_in_view[c] = unobserved_in_view / total;
  });
  return view;
}

std::vector<double> EntityCoverageScores(const aria::Entity& entity,
                                         const std::vector<Eigen::Vector3f>& points,
                                         const std::vector<geometry::Rigid3d>& T_world_cams,
                                         const geometry::CameraModel& camera,
                                         double z_near_m,
                                         double z_far_m,
                                         int num_threads) {
  return ViewOfEntity(entity, points, T_world_cams, camera, z_near_m, z_far_m, num_threads)
      .unobserved_in_view;
}

double TotalRri(const std::vector<EntityLabel>& entities,
                size_t candidate,
                double scene_rri,
                const EntityOptions& options) {
  double entity_sum = 0.0;
  for (const EntityLabel& entity : entities) {
    if (entity.status == EntityLabelStatus::kOk) entity_sum += entity.candidates.at(candidate).rri;
  }
  return options.entity_weight * entity_sum + options.scene_weight * scene_rri;
}

}  // namespace nbv::oracle
