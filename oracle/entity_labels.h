// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "aria/entities.h"
#include "geometry/camera_model.h"
#include "geometry/mesh_raycaster.h"
#include "geometry/rigid3d.h"
#include "oracle/depth_renderer.h"
#include "oracle/rri_scorer.h"
#include "util/enum_names.h"

namespace nbv::oracle {

// Entity-aware labels (paper XIII.A, eq. 51): the RRI of one object's reconstruction, RRI_e,
// computed by the scene's exact scorer on an evaluation subset: the GT mesh cropped to the entity's
// region and P_t, P_q filtered to the same region. docs/entities.md gives the definitions.

// An entity's region: its oriented box grown by a margin on every side.
struct EntityRegion {
  geometry::Rigid3d T_world_region;  // the object's frame
  geometry::Rigid3d T_region_world;  // its inverse, for the per-point tests
  Eigen::AlignedBox3d box;           // axis-aligned in that frame, margin included

  static EntityRegion Of(const aria::Entity& entity, double margin_m);
  bool Contains(const Eigen::Vector3f& point_world) const;
  // Euclidean distance from a world point to the region (0 inside).
  double Distance(const Eigen::Vector3d& point_world) const;
};

struct EntityOptions {
  // Entities labeled per snippet: up to max_per_snippet of those whose region comes within
  // radius_m of the snippet's last rig position, nearest first, plus every entity named by uid or
  // class. max_per_snippet = 0 and none named: no entity labels (the scene labels alone).
  int max_per_snippet = 0;
  double radius_m = 3.0;
  std::string uids;       // comma-separated object uids, always labeled; an unknown uid is an error
  std::string classes;    // comma-separated class names, always labeled
  double margin_m = 0.1;  // the box grows by this on every side (m)
  // Eq. 51's weights: RRI_total = entity_weight * sum_e RRI_e + scene_weight * RRI.
  double entity_weight = 1.0;
  double scene_weight = 0.0;

  bool enabled() const { return max_per_snippet > 0 || !uids.empty() || !classes.empty(); }
  // Ranges, and that `uids` parses as integers.
  bool Check(std::string* error) const;
};

// The entities of a snippet to label, in uid order: the named ones and the nearest max_per_snippet
// within radius_m of `rig_position`. Throws ConfigError for a named uid the scene does not have.
std::vector<const aria::Entity*> SelectEntities(const std::vector<aria::Entity>& entities,
                                                const Eigen::Vector3d& rig_position,
                                                const EntityOptions& options);

// Why an entity or one of its candidate terms has no RRI_e of its own.
enum class EntityLabelStatus {
  kOk,
  kEmptyCrop,         // entity: no mesh face in its region (nothing to reconstruct there)
  kNoRegionPoints,    // entity: P_t has no point in the region, so CD_before is undefined
  kMissesRegion,      // candidate: P_q has no point in the region; RRI_e = 0
  kCandidateInvalid,  // candidate: its scene label is invalid (no hits); RRI_e = 0
};
const EnumNames<EntityLabelStatus>& EntityLabelStatusNames();
std::string ToString(EntityLabelStatus status);

struct EntityCandidateLabel {
  EntityLabelStatus status = EntityLabelStatus::kOk;
  double rri = 0.0;  // RRI_e
  ChamferTerms after;
  int num_points = 0;  // |P_q in the region|
};

struct EntityLabel {
  aria::Entity entity;
  EntityLabelStatus status = EntityLabelStatus::kOk;  // kOk, kEmptyCrop or kNoRegionPoints
  double distance_m = 0.0;  // from the snippet's last rig position to the region
  int crop_faces = 0;
  ChamferTerms before;  // of P_t in the region; num_points = |P_t in the region|
  std::vector<EntityCandidateLabel> candidates;  // one per kept candidate (empty unless kOk)
};

// RRI_e of every candidate for one entity. `renders` are the candidates' renders against `mesh`
// (their point_faces index its faces) and `candidate_valid` their scene labels' validity; the
// raycaster is `mesh`'s. Deterministic for any num_threads.
EntityLabel LabelEntity(const aria::Entity& entity,
                        const EntityRegion& region,
                        const geometry::TriangleMesh& mesh,
                        const geometry::MeshRaycaster& raycaster,
                        const std::vector<Eigen::Vector3f>& base_points,
                        const std::vector<CandidateRender>& renders,
                        const std::vector<bool>& candidate_valid,
                        int num_threads);

// Samples of an entity's box surface (its six faces, no margin) on a regular grid about spacing_m
// apart.
std::vector<Eigen::Vector3d> BoxSurfaceSamples(const aria::Entity& entity, double spacing_m);

// How an entity's box looks from each candidate, from the points alone (no mesh, so no
// occlusion): its box surface samples (5 cm apart) in the candidate's view (projecting into
// `camera` with depth in (z_near_m, z_far_m)), and those of them with no point of `points` within
// 0.1 m (unobserved). Shares of all the box's samples.
struct EntityView {
  double observed_share = 0;               // samples with a point within 0.1 m
  std::vector<double> in_view;             // per candidate
  std::vector<double> unobserved_in_view;  // per candidate
};
EntityView ViewOfEntity(const aria::Entity& entity,
                        const std::vector<Eigen::Vector3f>& points,
                        const std::vector<geometry::Rigid3d>& T_world_cams,
                        const geometry::CameraModel& camera,
                        double z_near_m,
                        double z_far_m,
                        int num_threads);

// The entity coverage baseline (docs/entities.md; the planner's `entity_coverage` policy and
// nbv_vin eval-entities): per candidate, ViewOfEntity's unobserved share in view.
std::vector<double> EntityCoverageScores(const aria::Entity& entity,
                                         const std::vector<Eigen::Vector3f>& points,
                                         const std::vector<geometry::Rigid3d>& T_world_cams,
                                         const geometry::CameraModel& camera,
                                         double z_near_m,
                                         double z_far_m,
                                         int num_threads);

// Eq. 51 for one candidate: entity_weight * sum of RRI_e over the entities labeled kOk, plus
// scene_weight * the scene RRI.
double TotalRri(const std::vector<EntityLabel>& entities,
                size_t candidate,
                double scene_rri,
                const EntityOptions& options);

}  // namespace nbv::oracle
