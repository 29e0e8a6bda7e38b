// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>

#include "aria/snippet.h"
#include "oracle/candidate_rules.h"

namespace nbv::mapping {

// What a place in the map is known to be.
enum class Occupancy { kUnknown, kFree, kOccupied };

// The device's own map of a recording, built from its semi-dense points alone (no mesh): an
// OctoMap occupancy octree, into which every point is inserted once with a ray from the snippet
// camera nearest to it (free space along the ray, occupied at the point), and the points of the
// latest snippets for the distance queries. Snippets are inserted in time order; the octree keeps
// everything (it grows with the space explored, not with time), the point queries see the
// snippets that end within options.window_s of the newest (so the window does not depend on the
// snippet stride) and the earlier points within options.recall_radius_m of the newest camera,
// recalled from every point of the recording thinned to one per 5 cm voxel (also bounded by the
// space explored), and the rig path is kept at 10 cm spacing. Deterministic:
// the same snippets in the same order give the same map, for any thread count. OctoMap stays in
// point_map.cc.
class PointMap {
 public:
  explicit PointMap(const oracle::PointPruningOptions& options);
  ~PointMap();
  PointMap(PointMap&&) noexcept;
  PointMap& operator=(PointMap&&) noexcept;
  // A deep copy: the closed loop extends a copy of the walk's map at every step.
  PointMap(const PointMap& other);

  // Adds the snippet's frames to the rig path and its points (those not already in the window)
  // to the map. Throws ConfigError for a snippet without frames or with non-finite values.
  void Insert(const aria::Snippet& snippet);

  Occupancy At(const Eigen::Vector3d& point) const;
  // Whether an occupied leaf may reach within `radius` of `point` (its centre within radius plus
  // half a leaf diagonal).
  bool OccupiedNear(const Eigen::Vector3d& point, double radius) const;
  // Whether the straight segment from a to b passes through an occupied leaf.
  bool SegmentCrossesOccupied(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;
  // Squared distance from the segment a-b (a point when a == b) to the nearest window point, or
  // `upper_bound` when none is closer than it; infinity without points.
  double SquaredDistanceToPoints(const Eigen::Vector3d& a,
                                 const Eigen::Vector3d& b,
                                 double upper_bound) const;
  // Whether a window point lies in the cone of half angle `half_angle_rad` about `axis` (unit)
  // from `apex`, closer than `max_distance`.
  bool PointInCone(const Eigen::Vector3d& apex,
                   const Eigen::Vector3d& axis,
                   double half_angle_rad,
                   double max_distance) const;
  // Squared distance to the nearest kept rig position (infinity before the first snippet).
  double SquaredDistanceToPath(const Eigen::Vector3d& point) const;

  // The world up of the recording (from the first snippet's gravity).
  const Eigen::Vector3d& up() const;
  // Floor and ceiling heights along up(): the 1st and 99th percentiles of the inserted points'
  // heights; none before the first point.
  std::optional<std::pair<double, double>> FloorAndCeiling() const;

  // The axis-aligned extent of the points the queries see (empty without points).
  Eigen::AlignedBox3d PointBounds() const;
  size_t num_window_points() const;  // the points the queries see: the window's and recalled
  size_t num_recall_voxels() const;
  size_t num_leaves() const;
  size_t memory_bytes() const;
  // Writes the octree as an OctoMap binary file (.bt, readable by octovis and ROS tools),
  // atomically.
  void Save(const std::string& path) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace nbv::mapping
