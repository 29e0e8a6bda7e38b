// SPDX-License-Identifier: Apache-2.0
#include "oracle/candidate_rules.h"

#include <algorithm>

#include "util/errors.h"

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
  }
  return "unknown";
}

RejectionReason RejectionReasonFromCode(unsigned code) {
  if (code > static_cast<unsigned>(RejectionReason::kOverCap)) {
    throw ConfigError("candidate rejection code " + std::to_string(code) +
                      " names no reason (0 kept ... 4 over_cap)");
  }
  return static_cast<RejectionReason>(code);
}

bool FreeSpaceRule::Accept(const Eigen::Vector3d& centre,
                           const Eigen::Vector3d& /*reference*/) const {
  return bounds_.contains(centre);
}

bool MinDistanceToMeshRule::Accept(const Eigen::Vector3d& centre,
                                   const Eigen::Vector3d& /*reference*/) const {
  // Closest() answers "is any triangle within d"; strictly farther means no triangle at <= d.
  const auto closest = raycaster_.Closest(centre, min_distance_m_);
  return !closest.has_value() || closest->squared_distance > min_distance_m_ * min_distance_m_;
}

bool PathCollisionRule::Accept(const Eigen::Vector3d& centre,
                               const Eigen::Vector3d& reference) const {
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
