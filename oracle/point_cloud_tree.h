// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <vector>

#include "geometry/point_triangle.h"

namespace nbv::oracle {

// A triangle prepared once for queries against many trees (the oracle asks every crop face against
// each candidate's tree): the exact triangle and, in float, the bounds that prune a search: its box
// rounded outwards and, unless it is (nearly) degenerate, its plane and the planes through its
// edges, which bound the distance of a point from below far more tightly than the box.
class PreparedTriangle {
 public:
  PreparedTriangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c);
  PreparedTriangle()  // a triangle of one point, at the origin
      : PreparedTriangle(
            Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()) {}

  const geometry::Triangle& exact() const { return exact_; }

 private:
  friend class PointCloudTree;
  geometry::Triangle exact_;
  float lo_[4], hi_[4];  // lane 3 is 0
  bool has_planes_ = false;
  float origin_[3];          // a, in float
  float normal_[3];          // unit normal
  float edge_normal_[3][3];  // unit, in the plane, pointing out of the triangle
  float edge_offset_[3];     // edge_normal . (a point of the edge - a)
  float slack_;              // the bounds' allowance for float rounding, without the point's part
};

// A static k-d tree over a point cloud that answers "squared distance from this triangle to the
// nearest point", exactly (ClosestPointOnTriangle at the leaves), pruning nodes by the distance
// between the node's box and the triangle's box and a leaf's points, four at a time, by the
// triangle's planes as well. This is the mesh -> points direction of the Chamfer distance
// (completeness, paper eq. 24). Const queries are thread-safe.
class PointCloudTree {
 public:
  explicit PointCloudTree(const std::vector<Eigen::Vector3f>& points);

  // A point this close to the triangle (10 um) settles a query: the search stops at the first such
  // point and returns its squared distance, above the true minimum by at most this much. Rendered
  // points lie on the faces they hit, up to float rounding, and a face under a candidate's view
  // holds thousands of them inside its box, which no box test can separate: their distances are
  // rounding noise, and computing every one of them cost the oracle most of its search time.
  static constexpr double kTouchingSquaredDistance = 1e-10;

  // min over points p of d(p, triangle abc)^2, or `upper_bound` when no point is closer than it
  // (pass the current best to skip all work for triangles that no point can improve); see
  // kTouchingSquaredDistance for the one exception.
  double NearestSquaredDistance(const PreparedTriangle& triangle,
                                double upper_bound = std::numeric_limits<double>::infinity()) const;
  double NearestSquaredDistance(
      const Eigen::Vector3d& a,
      const Eigen::Vector3d& b,
      const Eigen::Vector3d& c,
      double upper_bound = std::numeric_limits<double>::infinity()) const {
    return NearestSquaredDistance(PreparedTriangle(a, b, c), upper_bound);
  }

 private:
  // Boxes in float: the points are floats, so a node's box is exact. Lane 3 is padding for
  // four-wide arithmetic.
  struct Node {
    float lo[4] = {0, 0, 0, 0}, hi[4] = {0, 0, 0, 0};
    int32_t left = -1, right = -1;  // children, or -1 for a leaf
    uint32_t begin = 0, end = 0;    // leaf range in the point arrays
  };
  struct Query;
  int32_t Build(uint32_t begin, uint32_t end, const std::vector<uint32_t>& codes);
  void Search(int32_t node, const Query& query, double* best) const;

  // The points reordered into leaves: in double for the exact distances, and as float rows of
  // x, y, z (padded past the last leaf, so a leaf's points load four at a time) for the pruning
  // tests.
  std::vector<Eigen::Vector3d> points_;
  std::vector<float> x_, y_, z_;
  std::vector<Node> nodes_;
};

}  // namespace nbv::oracle
