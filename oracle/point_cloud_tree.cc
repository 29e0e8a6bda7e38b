// SPDX-License-Identifier: Apache-2.0
#include "oracle/point_cloud_tree.h"

#include <algorithm>

#include "geometry/point_triangle.h"

namespace nbv::oracle {
namespace {

constexpr uint32_t kLeafSize = 12;

// Squared distance between two boxes (0 when they overlap).
double BoxSquaredDistance(const Eigen::AlignedBox3d& a, const Eigen::AlignedBox3d& b) {
  double squared = 0;
  for (int k = 0; k < 3; ++k) {
    const double gap = std::max({0.0, a.min()[k] - b.max()[k], b.min()[k] - a.max()[k]});
    squared += gap * gap;
  }
  return squared;
}

// Spreads the low 10 bits of v to every third bit (bit k to bit 3k).
uint32_t SpreadBits(uint32_t v) {
  v &= 0x3ff;
  v = (v | (v << 16)) & 0x030000ff;
  v = (v | (v << 8)) & 0x0300f00f;
  v = (v | (v << 4)) & 0x030c30c3;
  v = (v | (v << 2)) & 0x09249249;
  return v;
}

}  // namespace

// Points are sorted by Morton code (10 bits per axis over their bounding cube; a stable LSD radix
// sort, so ties keep the input order) and every node splits its range where the next bit of the
// code turns on: the spatial median of an octree-like k-d tree, found by one binary search, with
// tight boxes gathered from the leaves. Building costs a few passes over the points instead of a
// selection per level (the oracle builds one tree per candidate).
PointCloudTree::PointCloudTree(const std::vector<Eigen::Vector3f>& points) {
  if (points.empty()) return;
  const size_t n = points.size();
  Eigen::AlignedBox3d bounds;
  for (const Eigen::Vector3f& p : points) bounds.extend(p.cast<double>());
  const double scale = 1023.0 / std::max(bounds.sizes().maxCoeff(), 1e-12);
  std::vector<uint32_t> codes(n), order(n);
  for (size_t i = 0; i < n; ++i) {
    uint32_t code = 0;
    for (int k = 0; k < 3; ++k) {
      const double cell = (points[i][k] - bounds.min()[k]) * scale;
      code |= SpreadBits(cell >= 0 && cell <= 1023 ? static_cast<uint32_t>(cell) : 0) << (2 - k);
    }
    codes[i] = code;
    order[i] = static_cast<uint32_t>(i);
  }
  std::vector<uint32_t> sorted_codes(n), sorted_order(n);
  for (int shift = 0; shift < 30; shift += 10) {
    std::vector<uint32_t> start(1025, 0);
    for (const uint32_t code : codes) ++start[((code >> shift) & 1023) + 1];
    for (int b = 0; b < 1024; ++b) start[b + 1] += start[b];
    for (size_t i = 0; i < n; ++i) {
      const uint32_t slot = start[(codes[i] >> shift) & 1023]++;
      sorted_codes[slot] = codes[i];
      sorted_order[slot] = order[i];
    }
    codes.swap(sorted_codes);
    order.swap(sorted_order);
  }
  points_.reserve(n);
  for (const uint32_t i : order) points_.push_back(points[i].cast<double>());
  nodes_.reserve(2 * n / kLeafSize + 64);
  Build(0, static_cast<uint32_t>(n), codes);
}

int32_t PointCloudTree::Build(uint32_t begin, uint32_t end, const std::vector<uint32_t>& codes) {
  const int32_t index = static_cast<int32_t>(nodes_.size());
  nodes_.emplace_back();
  if (end - begin <= kLeafSize) {
    Eigen::AlignedBox3d box;
    for (uint32_t i = begin; i < end; ++i) box.extend(points_[i]);
    nodes_[index].box = box;
    nodes_[index].begin = begin;
    nodes_[index].end = end;
    return index;
  }
  const uint32_t first = codes[begin], last = codes[end - 1];
  uint32_t middle = begin + (end - begin) / 2;  // points in one cell: split by count
  if (first != last) {
    // The range shares the bits above the highest one where its ends differ; the first code with
    // that bit set starts the second half.
    int bit = 31;
    while (((first ^ last) >> bit) == 0) --bit;
    const uint32_t second_half = (last >> bit) << bit;
    middle = static_cast<uint32_t>(
        std::lower_bound(codes.begin() + begin, codes.begin() + end, second_half) - codes.begin());
  }
  const int32_t left = Build(begin, middle, codes);
  const int32_t right = Build(middle, end, codes);
  nodes_[index].box = nodes_[left].box.merged(nodes_[right].box);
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
