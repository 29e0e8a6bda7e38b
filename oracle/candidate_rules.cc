// SPDX-License-Identifier: Apache-2.0
#include "oracle/candidate_rules.h"

#include <algorithm>
#include <cmath>

#include "util/errors.h"
#include "util/options_check.h"

namespace nbv::oracle {

std::string ToString(RejectionReason reason) {
  switch (reason) {
    case RejectionReason::kNone:
      return "ok";
    case RejectionReason::kOutsideOccupancy:
      return "outside_occupancy_bounds";
    case RejectionReason::kTooCloseToMesh:
      return "too_close_to_mesh";
    case RejectionReason::kPathCollision:
      return "path_collision";
    case RejectionReason::kOverCap:
      return "over_cap";
    case RejectionReason::kUnobservedSpace:
      return "unobserved_space";
    case RejectionReason::kOutsideFloorCeiling:
      return "outside_floor_ceiling";
    case RejectionReason::kTooCloseToPoints:
      return "too_close_to_points";
    case RejectionReason::kFacingSurface:
      return "facing_surface";
  }
  return "unknown";
}

RejectionReason RejectionReasonFromCode(unsigned code) {
  if (code > static_cast<unsigned>(kLastRejectionReason)) {
    throw ConfigError("candidate rejection code " + std::to_string(code) +
                      " names no reason (0 kept ... " +
                      std::to_string(static_cast<unsigned>(kLastRejectionReason)) + " " +
                      ToString(kLastRejectionReason) + ")");
  }
  return static_cast<RejectionReason>(code);
}

const EnumNames<CandidatePruning>& CandidatePruningNames() {
  static const EnumNames<CandidatePruning> names("candidate pruning",
                                                 {{CandidatePruning::kAuto, "auto"},
                                                  {CandidatePruning::kMesh, "mesh"},
                                                  {CandidatePruning::kPoints, "points"}});
  return names;
}

CandidatePruning ResolvePruning(CandidatePruning pruning, bool scene_has_mesh) {
  if (pruning == CandidatePruning::kAuto)
    return scene_has_mesh ? CandidatePruning::kMesh : CandidatePruning::kPoints;
  if (pruning == CandidatePruning::kMesh && !scene_has_mesh) {
    throw ConfigError(
        "candidates.pruning = mesh, but the scene has no GT mesh: use points (or auto)");
  }
  return pruning;
}

bool PointPruningOptions::Check(std::string* error) const {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  const auto non_negative = [](double v) { return std::isfinite(v) && v >= 0; };
  return OptionsCheck("PointPruningOptions", error)
      .Require(positive(map_resolution_m) && map_resolution_m >= 0.01,
               "map_resolution_m",
               ">= 0.01",
               map_resolution_m)
      .Require(positive(map_max_range_m), "map_max_range_m", "finite, > 0", map_max_range_m)
      .Require(std::isfinite(window_s) && window_s >= 0 && window_s <= 3600,
               "window_s",
               "0 <= window_s <= 3600",
               window_s)
      .Require(non_negative(recall_radius_m), "recall_radius_m", "finite, >= 0", recall_radius_m)
      .Require(non_negative(floor_margin_m), "floor_margin_m", "finite, >= 0", floor_margin_m)
      .Require(non_negative(path_margin_m), "path_margin_m", "finite, >= 0", path_margin_m)
      .Require(non_negative(min_clearance_m), "min_clearance_m", "finite, >= 0", min_clearance_m)
      .Require(non_negative(path_clearance_m), "path_clearance_m", "finite, >= 0", path_clearance_m)
      .Require(non_negative(min_view_distance_m),
               "min_view_distance_m",
               "finite, >= 0",
               min_view_distance_m)
      .Require(std::isfinite(view_cone_half_angle_deg) && view_cone_half_angle_deg > 0 &&
                   view_cone_half_angle_deg < 90,
               "view_cone_half_angle_deg",
               "0 < angle < 90",
               view_cone_half_angle_deg)
      .ok();
}

bool FreeSpaceRule::Accept(const geometry::Rigid3d& T_world_cam,
                           const Eigen::Vector3d& /*reference*/) const {
  return bounds_.contains(T_world_cam.translation);
}

bool MinDistanceToMeshRule::Accept(const geometry::Rigid3d& T_world_cam,
                                   const Eigen::Vector3d& /*reference*/) const {
  const Eigen::Vector3d& centre = T_world_cam.translation;
  // Closest() answers "is any triangle within d"; strictly farther means no triangle at <= d.
  const auto closest = raycaster_.Closest(centre, min_distance_m_);
  return !closest.has_value() || closest->squared_distance > min_distance_m_ * min_distance_m_;
}

bool PathCollisionRule::Accept(const geometry::Rigid3d& T_world_cam,
                               const Eigen::Vector3d& reference) const {
  const Eigen::Vector3d& centre = T_world_cam.translation;
  const int steps = std::max(2, samples_);
  for (int k = 0; k < steps; ++k) {
    const double alpha = static_cast<double>(k) / (steps - 1);
    const Eigen::Vector3d sample = reference + alpha * (centre - reference);
    const auto closest = raycaster_.Closest(sample, clearance_m_);
    if (closest.has_value() && closest->squared_distance <= clearance_m_ * clearance_m_)
      return false;
  }
  return true;
}

}  // namespace nbv::oracle
