// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "geometry/mesh_raycaster.h"
#include "geometry/rigid3d.h"
#include "util/enum_names.h"

namespace nbv::oracle {

// Why a candidate was not kept. kNone: it passed every rule. The mesh rules give the first three
// reasons, the point rules (mapping/point_rules.h) kOutsideOccupancy (the points' extent),
// kPathCollision and the last four. The values are wire and store codes: append only.
enum class RejectionReason : uint8_t {
  kNone,
  kOutsideOccupancy,
  kTooCloseToMesh,
  kPathCollision,
  kOverCap,
  kUnobservedSpace,      // neither observed free space nor near the rig's own path
  kOutsideFloorCeiling,  // below the floor or above the ceiling estimated from the points
  kTooCloseToPoints,     // an observed point or occupied voxel within the clearance
  kFacingSurface,        // observed points in the view cone closer than the minimum view distance
};
inline constexpr RejectionReason kLastRejectionReason = RejectionReason::kFacingSurface;
std::string ToString(RejectionReason reason);
// The reason a code on the wire or in a store stands for (its underlying value). Throws
// ConfigError for a code that names none.
RejectionReason RejectionReasonFromCode(unsigned code);

// What the candidates are pruned against: the GT mesh (the paper's rules), or the device's own map
// of the semi-dense points (mapping/point_rules.h; for recordings without a mesh). kAuto: the mesh
// when the scene has one, the points otherwise.
enum class CandidatePruning { kAuto, kMesh, kPoints };
const EnumNames<CandidatePruning>& CandidatePruningNames();
// kMesh or kPoints for a scene with or without a mesh; throws ConfigError for kMesh without one.
CandidatePruning ResolvePruning(CandidatePruning pruning, bool scene_has_mesh);

// The point rules' map (an OctoMap of the recording so far) and thresholds. Each rule answers a
// mesh rule's question from what the device has seen (docs/guidance.md).
struct PointPruningOptions {
  double map_resolution_m = 0.1;  // octree leaf edge
  double map_max_range_m = 6.0;   // rays carve free space up to this length
  double window_s = 20.0;         // the point queries use the snippets of this much recording time
  // ... and the recording's earlier points within this of the newest camera, thinned to one per
  // 5 cm voxel (0: the window's only): a room walked through minutes ago keeps its walls. 2.5 m
  // covers the default shell (1.8 m) plus the clearance and the view-cone distance.
  double recall_radius_m = 2.5;
  double floor_margin_m = 0.3;   // above the floor by this, below the ceiling by this
  double path_margin_m = 1.0;    // within this of the rig's own path counts as free space
  double min_clearance_m = 0.2;  // no point or occupied voxel this close to the centre
  double path_clearance_m =
      0.1;  // no point this close to the straight path (no occupied voxel on it)
  double min_view_distance_m = 0.4;      // no point in the view cone closer than this
  double view_cone_half_angle_deg = 20;  // of that cone, about the optical axis

  bool Check(std::string* error) const;
};

// A pruning rule (paper VI-B d). Rules are independent objects, applied in order; the first that
// rejects a candidate names the reason. Implementations must be thread-safe for const use.
class CandidateRule {
 public:
  virtual ~CandidateRule() = default;
  virtual RejectionReason reason() const = 0;
  // Whether the candidate camera (T_world_cam, RDF: +z looks forward; its translation is the
  // centre, world, m) passes, given the reference rig position.
  virtual bool Accept(const geometry::Rigid3d& T_world_cam,
                      const Eigen::Vector3d& reference) const = 0;
};
using CandidateRules = std::vector<std::unique_ptr<CandidateRule>>;

// Free space: the centre lies inside the snippet's occupancy bounds, inclusive (original
// FreeSpaceRule).
class FreeSpaceRule : public CandidateRule {
 public:
  explicit FreeSpaceRule(const Eigen::AlignedBox3d& occupancy_bounds) : bounds_(occupancy_bounds) {}
  RejectionReason reason() const override { return RejectionReason::kOutsideOccupancy; }
  bool Accept(const geometry::Rigid3d& T_world_cam,
              const Eigen::Vector3d& reference) const override;

 private:
  Eigen::AlignedBox3d bounds_;
};

// Mesh clearance (eq. 18): the centre is strictly farther than min_distance_m from the mesh.
class MinDistanceToMeshRule : public CandidateRule {
 public:
  MinDistanceToMeshRule(const geometry::MeshRaycaster& raycaster, double min_distance_m)
      : raycaster_(raycaster), min_distance_m_(min_distance_m) {}
  RejectionReason reason() const override { return RejectionReason::kTooCloseToMesh; }
  bool Accept(const geometry::Rigid3d& T_world_cam,
              const Eigen::Vector3d& reference) const override;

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
  bool Accept(const geometry::Rigid3d& T_world_cam,
              const Eigen::Vector3d& reference) const override;

 private:
  const geometry::MeshRaycaster& raycaster_;
  int samples_;
  double clearance_m_;
};

}  // namespace nbv::oracle
