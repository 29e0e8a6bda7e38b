// SPDX-License-Identifier: Apache-2.0
#include "geometry/point_triangle.h"

#include <Eigen/Geometry>
#include <algorithm>

namespace nbv::geometry {
namespace {

Eigen::Vector3d ClosestPointOnSegment(const Eigen::Vector3d& p,
                                      const Eigen::Vector3d& a,
                                      const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double length2 = ab.squaredNorm();
  if (length2 == 0.0) return a;
  const double t = std::clamp((p - a).dot(ab) / length2, 0.0, 1.0);
  return a + t * ab;
}

// Ericson's closest point, given the triangle's edges ab, ac and whether it is degenerate.
[[gnu::always_inline]] inline Eigen::Vector3d ClosestPoint(const Eigen::Vector3d& p,
                                                           const Eigen::Vector3d& a,
                                                           const Eigen::Vector3d& b,
                                                           const Eigen::Vector3d& c,
                                                           const Eigen::Vector3d& ab,
                                                           const Eigen::Vector3d& ac,
                                                           bool degenerate) {
  if (degenerate) {
    // Degenerate: the closest point of the three edges.
    const Eigen::Vector3d candidates[3] = {ClosestPointOnSegment(p, a, b),
                                           ClosestPointOnSegment(p, b, c),
                                           ClosestPointOnSegment(p, a, c)};
    return *std::min_element(std::begin(candidates),
                             std::end(candidates),
                             [&](const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
                               return (x - p).squaredNorm() < (y - p).squaredNorm();
                             });
  }
  const Eigen::Vector3d ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  }
  const double denominator = 1.0 / (va + vb + vc);
  return a + ab * (vb * denominator) + ac * (vc * denominator);
}

}  // namespace

Triangle::Triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c)
    : a_(a),
      b_(b),
      c_(c),
      ab_(b - a),
      ac_(c - a),
      degenerate_(ab_.cross(ac_).squaredNorm() == 0.0) {}

Eigen::Vector3d Triangle::ClosestPoint(const Eigen::Vector3d& p) const {
  return geometry::ClosestPoint(p, a_, b_, c_, ab_, ac_, degenerate_);
}

Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p,
                                       const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b,
                                       const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a;
  return ClosestPoint(p, a, b, c, ab, ac, ab.cross(ac).squaredNorm() == 0.0);
}

}  // namespace nbv::geometry
