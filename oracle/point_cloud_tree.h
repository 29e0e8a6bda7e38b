// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <vector>

namespace nbv::oracle {

// A static k-d tree over a point cloud that answers "squared distance from this triangle to the
// nearest point", exactly (ClosestPointOnTriangle at the leaves), pruning nodes by the distance
// between the node's box and the triangle's box. This is the mesh -> points direction of the
// Chamfer distance (completeness, paper eq. 24). Const queries are thread-safe.
class PointCloudTree {
 public:
  explicit PointCloudTree(const std::vector<Eigen::Vector3f>& points);

  // min over points p of d(p, triangle abc)^2, or `upper_bound` when no point is closer than it
  // (pass the current best to skip all work for triangles that no point can improve).
  double NearestSquaredDistance(const Eigen::Vector3d& a,
                                const Eigen::Vector3d& b,
                                const Eigen::Vector3d& c,
                                double upper_bound = std::numeric_limits<double>::infinity()) const;

  bool empty() const { return points_.empty(); }
  // Bounds of all points (empty box for an empty cloud).
  const Eigen::AlignedBox3d& bounds() const { return nodes_.empty() ? empty_box_ : nodes_[0].box; }

 private:
  struct Node {
    Eigen::AlignedBox3d box;
    int32_t left = -1, right = -1;  // children, or -1 for a leaf
    uint32_t begin = 0, end = 0;    // leaf range in points_
  };
  int32_t Build(uint32_t begin, uint32_t end, const std::vector<uint32_t>& codes);
  void Search(int32_t node,
              const Eigen::Vector3d& a,
              const Eigen::Vector3d& b,
              const Eigen::Vector3d& c,
              const Eigen::AlignedBox3d& triangle_box,
              double* best) const;

  std::vector<Eigen::Vector3d> points_;  // reordered into leaves
  std::vector<Node> nodes_;
  Eigen::AlignedBox3d empty_box_;
};

}  // namespace nbv::oracle
