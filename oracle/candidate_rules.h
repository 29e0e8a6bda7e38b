// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "geometry/mesh_raycaster.h"

namespace nbv::oracle {

// Why a candidate was not kept. kNone: it passed every rule.
enum class RejectionReason : uint8_t {
  kNone,
  kOutsideOccupancy,
  kTooCloseToMesh,
  kPathCollision,
  kOverCap
};
std::string ToString(RejectionReason reason);
// The reason a code on the wire or in a store stands for (its underlying value). Throws
// ConfigError for a code that names none.
RejectionReason RejectionReasonFromCode(unsigned code);

// A pruning rule (paper VI-B d). Rules are independent objects, applied in order; the first that
// rejects a candidate names the reason. Implementations must be thread-safe for const use.
class CandidateRule {
 public:
  virtual ~CandidateRule() = default;
  virtual RejectionReason reason() const = 0;
  // Whether the candidate centre (world, m) passes, given the reference rig position.
  virtual bool Accept(const Eigen::Vector3d& centre, const Eigen::Vector3d& reference) const = 0;
};

// Free space: the centre lies inside the snippet's occupancy bounds, inclusive (original
// FreeSpaceRule).
class FreeSpaceRule : public CandidateRule {
 public:
  explicit FreeSpaceRule(const Eigen::AlignedBox3d& occupancy_bounds) : bounds_(occupancy_bounds) {}
  RejectionReason reason() const override { return RejectionReason::kOutsideOccupancy; }
  bool Accept(const Eigen::Vector3d& centre, const Eigen::Vector3d& reference) const override;

 private:
  Eigen::AlignedBox3d bounds_;
};

// Mesh clearance (eq. 18): the centre is strictly farther than min_distance_m from the mesh.
class MinDistanceToMeshRule : public CandidateRule {
 public:
  MinDistanceToMeshRule(const geometry::MeshRaycaster& raycaster, double min_distance_m)
      : raycaster_(raycaster), min_distance_m_(min_distance_m) {}
  RejectionReason reason() const override { return RejectionReason::kTooCloseToMesh; }
  bool Accept(const Eigen::Vector3d& centre, const Eigen::Vector3d& reference) const override;

 private:
  const geometry::MeshRaycaster& raycaster_;
  double min_distance_m_;
};

// Path collision, discretised (eq. 19): `samples` points evenly spaced on the segment from the
// reference to the centre, both ends included (as the original, which also tests the rig
// position itself), each strictly farther than clearance_m from the mesh.
class PathCollisionRule : public CandidateRule {
 public:
  PathCollisionRule(const geometry::MeshRaycaster& raycaster, int samples, double clearance_m)
      : raycaster_(raycaster), samples_(samples), clearance_m_(clearance_m) {}
  RejectionReason reason() const override { return RejectionReason::kPathCollision; }
  bool Accept(const Eigen::Vector3d& centre, const Eigen::Vector3d& reference) const override;

 private:
  const geometry::MeshRaycaster& raycaster_;
  int samples_;
  double clearance_m_;
};

}  // namespace nbv::oracle
