// SPDX-License-Identifier: Apache-2.0
#include "geometry/point_triangle.h"

#include <catch2/catch.hpp>

#include "util/random.h"

namespace nbv::geometry {
namespace {

// Minimum squared distance over a dense barycentric sampling of the triangle: an upper bound on
// the exact value that converges to it.
double SampledSquaredDistance(const Eigen::Vector3d& p,
                              const Eigen::Vector3d& a,
                              const Eigen::Vector3d& b,
                              const Eigen::Vector3d& c,
                              int steps) {
  double best = 1e300;
  for (int i = 0; i <= steps; ++i) {
    for (int j = 0; i + j <= steps; ++j) {
      const double u = static_cast<double>(i) / steps, v = static_cast<double>(j) / steps;
      best = std::min(best, (a + u * (b - a) + v * (c - a) - p).squaredNorm());
    }
  }
  return best;
}

TEST_CASE("ClosestPointOnTriangle: matches dense sampling in every Voronoi region", "[geometry]") {
  Rng rng(17);
  for (int trial = 0; trial < 300; ++trial) {
    auto random = [&] { return Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()); };
    const Eigen::Vector3d a = random(), b = random(), c = random(), p = 2.0 * random();
    const double exact = PointTriangleSquaredDistance(p, a, b, c);
    const double sampled = SampledSquaredDistance(p, a, b, c, 200);
    CHECK(exact <= sampled + 1e-12);
    CHECK(std::sqrt(sampled) - std::sqrt(exact) < 0.05);
  }
}

TEST_CASE("ClosestPointOnTriangle: vertices, edges, interior and degenerate triangles",
          "[geometry]") {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  CHECK(PointTriangleSquaredDistance(a, a, b, c) == 0.0);
  CHECK(PointTriangleSquaredDistance(Eigen::Vector3d(0.5, 0, 0), a, b, c) == 0.0);
  CHECK(PointTriangleSquaredDistance(Eigen::Vector3d(0.25, 0.25, 2), a, b, c) == Approx(4.0));
  CHECK(PointTriangleSquaredDistance(Eigen::Vector3d(-1, -1, 0), a, b, c) == Approx(2.0));
  CHECK(PointTriangleSquaredDistance(Eigen::Vector3d(1, 1, 0), a, b, c) == Approx(0.5));
  CHECK(PointTriangleSquaredDistance(Eigen::Vector3d(0.5, -2, 0), a, b, c) == Approx(4.0));
  // Collinear and coincident vertices.
  CHECK(PointTriangleSquaredDistance(Eigen::Vector3d(0.5, 1, 0), a, b, Eigen::Vector3d(2, 0, 0)) ==
        Approx(1.0));
  CHECK(PointTriangleSquaredDistance(Eigen::Vector3d(0, 0, 3), a, a, a) == Approx(9.0));
  // A tiny triangle is still a triangle: the interior point is closer than any vertex.
  const double s = 1e-4;
  const Eigen::Vector3d p(s / 3, s / 3, 1e-5);
  CHECK(PointTriangleSquaredDistance(p, a, s * b, s * c) == Approx(1e-10).epsilon(1e-6));
}

}  // namespace
}  // namespace nbv::geometry
