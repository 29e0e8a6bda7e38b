// SPDX-License-Identifier: Apache-2.0
#include "oracle/point_cloud_tree.h"

#include <algorithm>

#include "geometry/point_triangle.h"

namespace nbv::oracle {
namespace {
constexpr uint32_t kLeafSize = 12;
}  // namespace

double BoxSquaredDistance(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b) {
  double squared = 0;
  for (int k = 0; k < 3; ++k) {
    const double gap = std::max({0.0, a.min()[k] - b.max()[k], b.min()[k] - a.max()[k]});
    squared += gap * gap;
  }
  return squared;
}

PointCloudTree::PointCloudTree(const std::vector<Eigen::Vector3f>& points) {
  points_.reserve(points.size());
  for (const Eigen::Vector3f& p : points) points_.push_back(p.cast<double>());
  if (points_.empty()) return;
  nodes_.reserve(2 * points_.size() / kLeafSize + 2);
  Build(0, static_cast<uint32_t>(points_.size()));
}

int32_t PointCloudTree::Build(uint32_t begin, uint32_t end) {
  const int32_t index = static_cast<int32_t>(nodes_.size());
  nodes_.emplace_back();
  Eigen::AlignedBox3d box;
  for (uint32_t i = begin; i < end; ++i) box.extend(points_[i]);
  nodes_[index].box = box;
  if (end - begin <= kLeafSize) {
    nodes_[index].begin = begin;
    nodes_[index].end = end;
    return index;
  }
  int axis = 0;
  box.sizes().maxCoeff(&axis);
  const uint32_t middle = begin + (end - begin) / 2;
  // nth_element is deterministic for a given input order, and query results do not depend on
  // how ties are split anyway (the minimum is the same).
  std::nth_element(
      points_.begin() + begin,
      points_.begin() + middle,
      points_.begin() + end,
      [axis](const Eigen::Vector3d& p, const Eigen::Vector3d& q) { return p[axis] < q[axis]; });
  const int32_t left = Build(begin, middle);
  const int32_t right = Build(middle, end);
  nodes_[index].left = left;
  nodes_[index].right = right;
  return index;
}

void PointCloudTree::Search(int32_t node_index,
                            const Eigen::Vector3d& a,
                            const Eigen::Vector3d& b,
                            const Eigen::Vector3d& c,
                            const Eigen::AlignedBox3d& triangle_box,
                            double* best) const {
  const Node& node = nodes_[node_index];
  if (node.left < 0) {
    for (uint32_t i = node.begin; i < node.end; ++i) {
      const Eigen::Vector3d& p = points_[i];
      // Cheap reject: a point farther from the triangle's box than the best cannot improve it.
      double box_gap = 0;
      for (int k = 0; k < 3; ++k) {
        const double gap =
            std::max({0.0, triangle_box.min()[k] - p[k], p[k] - triangle_box.max()[k]});
        box_gap += gap * gap;
      }
      if (box_gap >= *best) continue;
      *best = std::min(*best, geometry::PointTriangleSquaredDistance(p, a, b, c));
    }
    return;
  }
  const double left_gap = BoxSquaredDistance(nodes_[node.left].box, triangle_box);
  const double right_gap = BoxSquaredDistance(nodes_[node.right].box, triangle_box);
  const int32_t first = left_gap <= right_gap ? node.left : node.right;
  const int32_t second = first == node.left ? node.right : node.left;
  const double first_gap = std::min(left_gap, right_gap),
               second_gap = std::max(left_gap, right_gap);
  if (first_gap < *best) Search(first, a, b, c, triangle_box, best);
  if (second_gap < *best) Search(second, a, b, c, triangle_box, best);
}

double PointCloudTree::NearestSquaredDistance(const Eigen::Vector3d& a,
                                              const Eigen::Vector3d& b,
                                              const Eigen::Vector3d& c,
                                              double upper_bound) const {
  if (nodes_.empty()) return upper_bound;
  Eigen::AlignedBox3d triangle_box(a);
  triangle_box.extend(b);
  triangle_box.extend(c);
  double best = upper_bound;
  if (BoxSquaredDistance(nodes_[0].box, triangle_box) < best)
    Search(0, a, b, c, triangle_box, &best);
  return best;
}

}  // namespace nbv::oracle
