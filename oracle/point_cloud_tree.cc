// SPDX-License-Identifier: Apache-2.0
#include "oracle/point_cloud_tree.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "geometry/point_triangle.h"

namespace nbv::oracle {
namespace {

constexpr uint32_t kLeafSize = 12;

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
  x_.assign(n + kLeafSize, 0.0f);
  y_.assign(n + kLeafSize, 0.0f);
  z_.assign(n + kLeafSize, 0.0f);
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f& p = points[order[i]];
    points_.push_back(p.cast<double>());
    x_[i] = p.x();
    y_[i] = p.y();
    z_[i] = p.z();
  }
  nodes_.reserve(2 * n / kLeafSize + 64);
  Build(0, static_cast<uint32_t>(n), codes);
}

int32_t PointCloudTree::Build(uint32_t begin, uint32_t end, const std::vector<uint32_t>& codes) {
  const int32_t index = static_cast<int32_t>(nodes_.size());
  nodes_.emplace_back();
  if (end - begin <= kLeafSize) {
    Node& leaf = nodes_[index];
    for (int k = 0; k < 3; ++k) {
      leaf.lo[k] = std::numeric_limits<float>::infinity();
      leaf.hi[k] = -std::numeric_limits<float>::infinity();
    }
    for (uint32_t i = begin; i < end; ++i) {
      const float p[3] = {x_[i], y_[i], z_[i]};
      for (int k = 0; k < 3; ++k) {
        leaf.lo[k] = std::min(leaf.lo[k], p[k]);
        leaf.hi[k] = std::max(leaf.hi[k], p[k]);
      }
    }
    leaf.begin = begin;
    leaf.end = end;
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
  Node& node = nodes_[index];
  for (int k = 0; k < 3; ++k) {
    node.lo[k] = std::min(nodes_[left].lo[k], nodes_[right].lo[k]);
    node.hi[k] = std::max(nodes_[left].hi[k], nodes_[right].hi[k]);
  }
  node.left = left;
  node.right = right;
  return index;
}

namespace {

// Four floats in one register (GCC and Clang vector extensions: the same code on any target).
using Float4 = float __attribute__((vector_size(16)));

Float4 Load4(const float* p) {
  Float4 v;
  std::memcpy(&v, p, sizeof(v));
  return v;
}

Float4 Broadcast(float x) { return Float4{x, x, x, x}; }

// Per lane, the gap between the intervals [lo_a, hi_a] and [lo_b, hi_b] (0 where they overlap);
// a point is an interval of its own.
Float4 Gap(Float4 lo_a, Float4 hi_a, Float4 lo_b, Float4 hi_b) {
  const Float4 below = lo_a - hi_b, above = lo_b - hi_a;
  const Float4 outside = below > above ? below : above;
  return outside > 0.0f ? outside : Broadcast(0.0f);
}

// The pruning tests run in float. Their inputs are exact (float points, outward-rounded boxes) and
// a few roundings of relative size 2^-24 separate a float squared gap from the true one, so a gap
// is compared with the best distance grown by far more than that: pruning stays exact.
constexpr double kFloatSlack = 1.0 + 1e-5;

// Squared gaps at or above this cannot improve `best` (never below the smallest normal float, so
// that a gap rounded to 0 is never pruned).
float PruneThreshold(double best) {
  return std::max(static_cast<float>(best * kFloatSlack), std::numeric_limits<float>::min());
}

// Squared distance between two boxes held as (x, y, z, 0) lanes.
float SquaredGap(const Float4& lo, const Float4& hi, const float* other_lo, const float* other_hi) {
  const Float4 gap = Gap(lo, hi, Load4(other_lo), Load4(other_hi));
  const Float4 squared = gap * gap;
  return squared[0] + squared[1] + squared[2];
}

Float4 Abs(Float4 x) { return x < 0.0f ? -x : x; }
Float4 Max(Float4 x, Float4 y) { return x > y ? x : y; }

// Relative size of the float errors the plane bounds allow for (their inputs are rounded to float,
// about 6e-8 relative, and a few float operations follow).
constexpr float kPlaneSlack = 1e-5f;

}  // namespace

PreparedTriangle::PreparedTriangle(const Eigen::Vector3d& a,
                                   const Eigen::Vector3d& b,
                                   const Eigen::Vector3d& c)
    : exact_(a, b, c) {
  for (int k = 0; k < 3; ++k) {
    const double low = std::min({a[k], b[k], c[k]}), high = std::max({a[k], b[k], c[k]});
    lo_[k] = static_cast<float>(low);
    hi_[k] = static_cast<float>(high);
    if (lo_[k] > low) lo_[k] = std::nextafter(lo_[k], -std::numeric_limits<float>::infinity());
    if (hi_[k] < high) hi_[k] = std::nextafter(hi_[k], std::numeric_limits<float>::infinity());
  }
  lo_[3] = hi_[3] = 0.0f;
  const Eigen::Vector3d ab = b - a, ac = c - a, cross = ab.cross(ac);
  // Far from degenerate, the normals computed here are good to ~1e-10 before the float rounding.
  has_planes_ = cross.norm() > 1e-6 * ab.norm() * ac.norm();
  if (!has_planes_) return;
  const Eigen::Vector3d normal = cross.normalized();
  const Eigen::Vector3d vertices[3] = {a, b, c};
  double longest_edge = 0;
  for (int e = 0; e < 3; ++e) {
    const Eigen::Vector3d& from = vertices[e];
    const Eigen::Vector3d& to = vertices[(e + 1) % 3];
    const Eigen::Vector3d& opposite = vertices[(e + 2) % 3];
    Eigen::Vector3d outward = (to - from).cross(normal).normalized();
    if (outward.dot(opposite - from) > 0) outward = -outward;
    for (int k = 0; k < 3; ++k) edge_normal_[e][k] = static_cast<float>(outward[k]);
    edge_offset_[e] = static_cast<float>(outward.dot(from - a));
    longest_edge = std::max(longest_edge, (to - from).norm());
  }
  for (int k = 0; k < 3; ++k) {
    origin_[k] = static_cast<float>(a[k]);
    normal_[k] = static_cast<float>(normal[k]);
  }
  slack_ = kPlaneSlack * static_cast<float>(a.cwiseAbs().maxCoeff() + longest_edge);
}

// A search's view of a PreparedTriangle: the exact triangle for the distances and the float bounds
// broadcast, for four points at a time.
struct PointCloudTree::Query {
  const geometry::Triangle& triangle;
  Float4 lo, hi;
  Float4 lo_x, lo_y, lo_z, hi_x, hi_y, hi_z;
  bool has_planes;
  Float4 origin[3], normal[3], edge_normal[3][3], edge_offset[3], slack;

  explicit Query(const PreparedTriangle& t)
      : triangle(t.exact_), lo(Load4(t.lo_)), hi(Load4(t.hi_)), has_planes(t.has_planes_) {
    lo_x = Broadcast(t.lo_[0]), lo_y = Broadcast(t.lo_[1]), lo_z = Broadcast(t.lo_[2]);
    hi_x = Broadcast(t.hi_[0]), hi_y = Broadcast(t.hi_[1]), hi_z = Broadcast(t.hi_[2]);
    if (!has_planes) return;
    for (int k = 0; k < 3; ++k) {
      origin[k] = Broadcast(t.origin_[k]);
      normal[k] = Broadcast(t.normal_[k]);
      edge_offset[k] = Broadcast(t.edge_offset_[k]);
      for (int e = 0; e < 3; ++e) edge_normal[e][k] = Broadcast(t.edge_normal_[e][k]);
    }
    slack = Broadcast(t.slack_);
  }

  // Lower bounds of the squared distances of four points (x, y, z) to the triangle.
  Float4 SquaredLowerBound(Float4 x, Float4 y, Float4 z) const {
    const Float4 gx = Gap(lo_x, hi_x, x, x), gy = Gap(lo_y, hi_y, y, y), gz = Gap(lo_z, hi_z, z, z);
    const Float4 box = gx * gx + gy * gy + gz * gz;
    if (!has_planes) return box;
    // A point's squared distance is its squared height over the plane plus its squared distance,
    // in the plane, to the triangle, which is at least its distance outside any edge.
    const Float4 qx = x - origin[0], qy = y - origin[1], qz = z - origin[2];
    const Float4 height = Abs(normal[0] * qx + normal[1] * qy + normal[2] * qz);
    Float4 outside = Broadcast(0.0f);
    for (int e = 0; e < 3; ++e) {
      outside = Max(outside,
                    edge_normal[e][0] * qx + edge_normal[e][1] * qy + edge_normal[e][2] * qz -
                        edge_offset[e]);
    }
    const Float4 allowance = slack + kPlaneSlack * Max(Abs(qx), Max(Abs(qy), Abs(qz)));
    const Float4 h = Max(height - allowance, Broadcast(0.0f));
    const Float4 o = Max(outside - allowance, Broadcast(0.0f));
    return Max(box, h * h + o * o);
  }
};

void PointCloudTree::Search(int32_t node_index, const Query& query, double* best) const {
  if (*best <= kTouchingSquaredDistance) return;
  const Node& node = nodes_[node_index];
  if (node.left < 0) {
    const uint32_t count = node.end - node.begin;
    const float threshold = PruneThreshold(*best);
    // Four points at a time (the rows are padded past the last leaf).
    for (uint32_t j = 0; j < count; j += 4) {
      const uint32_t i = node.begin + j;
      const Float4 lower = query.SquaredLowerBound(Load4(&x_[i]), Load4(&y_[i]), Load4(&z_[i]));
      const auto may_improve = lower < threshold;
      for (uint32_t lane = 0; lane < 4 && j + lane < count; ++lane) {
        if (!may_improve[lane] || lower[lane] >= PruneThreshold(*best)) continue;
        *best = std::min(*best, query.triangle.SquaredDistance(points_[i + lane]));
        if (*best <= kTouchingSquaredDistance) return;
      }
    }
    return;
  }
  const Node& left = nodes_[node.left];
  const Node& right = nodes_[node.right];
  const float left_gap = SquaredGap(query.lo, query.hi, left.lo, left.hi);
  const float right_gap = SquaredGap(query.lo, query.hi, right.lo, right.hi);
  const bool left_first = left_gap <= right_gap;
  const int32_t first = left_first ? node.left : node.right;
  const int32_t second = left_first ? node.right : node.left;
  if (std::min(left_gap, right_gap) < PruneThreshold(*best)) Search(first, query, best);
  if (std::max(left_gap, right_gap) < PruneThreshold(*best)) Search(second, query, best);
}

double PointCloudTree::NearestSquaredDistance(const PreparedTriangle& triangle,
                                              double upper_bound) const {
  if (nodes_.empty()) return upper_bound;
  double best = upper_bound;
  // Most triangles are settled here, so the query's set-up waits until it is needed.
  if (SquaredGap(Load4(triangle.lo_), Load4(triangle.hi_), nodes_[0].lo, nodes_[0].hi) <
      PruneThreshold(best))
    Search(0, Query(triangle), &best);
  return best;
}

}  // namespace nbv::oracle
