// SPDX-License-Identifier: Apache-2.0
#include "oracle/point_cloud_tree.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "geometry/point_triangle.h"

namespace nbv::oracle {
namespace {

using Eigen::Vector3d;
using Eigen::Vector3f;

double BruteForce(const std::vector<Vector3f>& points,
                  const Vector3d& a,
                  const Vector3d& b,
                  const Vector3d& c,
                  double bound) {
  double best = bound;
  for (const Vector3f& p : points)
    best = std::min(best, geometry::PointTriangleSquaredDistance(p.cast<double>(), a, b, c));
  return best;
}

// Clouds that stress the Morton-ordered build: repeated points (equal codes), a dense cluster
// inside a sparse spread, a flat sheet, a single point, a cloud 1 km wide.
TEST_CASE("PointCloudTree: nearest squared distances equal brute force on awkward clouds",
          "[oracle]") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::vector<std::pair<std::string, std::vector<Vector3f>>> clouds(6);
  clouds[0].first = "uniform";
  for (int i = 0; i < 3000; ++i) clouds[0].second.emplace_back(unit(rng), unit(rng), unit(rng));
  clouds[1].first = "repeated";
  for (int i = 0; i < 500; ++i) clouds[1].second.emplace_back(0.25f, 0.5f, 0.75f);
  for (int i = 0; i < 40; ++i) clouds[1].second.emplace_back(unit(rng), 0.5f, 0.5f);
  clouds[2].first = "cluster in spread";
  for (int i = 0; i < 2000; ++i)
    clouds[2].second.emplace_back(0.5f + 1e-4f * unit(rng), 0.5f, 0.5f + 1e-4f * unit(rng));
  for (int i = 0; i < 200; ++i) clouds[2].second.emplace_back(unit(rng), unit(rng), unit(rng));
  clouds[3].first = "sheet";
  for (int i = 0; i < 2000; ++i) clouds[3].second.emplace_back(unit(rng), unit(rng), 0.3f);
  clouds[4].first = "one point";
  clouds[4].second.emplace_back(0.1f, 0.2f, 0.3f);
  clouds[5].first = "1 km wide";
  for (int i = 0; i < 2000; ++i)
    clouds[5].second.emplace_back(1000 * unit(rng), unit(rng), 0.01f * unit(rng));
  for (const auto& [name, points] : clouds) {
    INFO(name);
    const PointCloudTree tree(points);
    int differ = 0;
    for (int q = 0; q < 300; ++q) {
      const Vector3d a(unit(rng), unit(rng), unit(rng));
      const Vector3d b = a + 0.1 * Vector3d(unit(rng), unit(rng), unit(rng));
      const Vector3d c = a + 0.1 * Vector3d(unit(rng), unit(rng), unit(rng));
      const double bound = q % 3 == 0 ? 1e-3 : std::numeric_limits<double>::infinity();
      differ += tree.NearestSquaredDistance(a, b, c, bound) != BruteForce(points, a, b, c, bound);
    }
    CHECK(differ == 0);
  }
  CHECK(PointCloudTree({}).NearestSquaredDistance(
            Vector3d::Zero(), Vector3d::UnitX(), Vector3d::UnitY(), 5.0) == 5.0);
}

// Equal to brute force, except that a point within kTouchingSquaredDistance settles the query.
bool MatchesBruteForce(double tree, double brute) {
  if (brute > PointCloudTree::kTouchingSquaredDistance) return tree == brute;
  return tree >= brute && tree <= PointCloudTree::kTouchingSquaredDistance;
}

// The plane bounds prune points by their height over the triangle's plane and their distance
// outside its edges, in float: points on the plane (as rendered points are), just off it, just
// outside an edge, far from the origin (where float rounding is coarsest), and slivers whose
// planes are ill-defined must all keep exact answers.
TEST_CASE("PointCloudTree: queries stay exact next to, on and far from the triangle", "[oracle]") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const double offset : {0.0, 3.0, 1000.0}) {
    const Vector3d shift(offset, -0.5 * offset, 0.02 * offset);
    for (int trial = 0; trial < 20; ++trial) {
      INFO("offset " << offset << " trial " << trial);
      // Vertices in float, as the oracle's are; the last trials are slivers.
      const auto vertex = [&](const Vector3d& v) {
        return (v + shift).cast<float>().cast<double>();
      };
      const Vector3d a = vertex(Vector3d(unit(rng), unit(rng), unit(rng)));
      const Vector3d b = vertex(a - shift + 0.5 * Vector3d(unit(rng), unit(rng), unit(rng)));
      const Vector3d c = trial < 16
                             ? vertex(a - shift + 0.5 * Vector3d(unit(rng), unit(rng), unit(rng)))
                             : vertex(a - shift + (b - a) * 0.5 + Vector3d(0, 0, 1e-7));
      const Vector3d normal = (b - a).cross(c - a).normalized();
      std::vector<Vector3f> points;
      for (int i = 0; i < 3000; ++i) {
        // Barycentric coordinates that reach past the edges, heights from 0 to a few centimetres.
        const double u = 1.6 * unit(rng) - 0.3, v = 1.6 * unit(rng) - 0.3;
        const double height = i % 3 == 0 ? 0.0 : std::pow(10.0, -7.0 + 5.0 * unit(rng));
        const Vector3d p = a + u * (b - a) + v * (c - a) + (i % 2 ? height : -height) * normal;
        points.push_back(normal.allFinite() ? p.cast<float>() : a.cast<float>());
      }
      const PointCloudTree tree(points);
      const PreparedTriangle prepared(a, b, c);
      for (const double bound : {std::numeric_limits<double>::infinity(), 1e-4, 1e-9}) {
        const double brute = BruteForce(points, a, b, c, bound);
        CHECK(MatchesBruteForce(tree.NearestSquaredDistance(prepared, bound), brute));
      }
      // A triangle beside the cloud, not touching it.
      const Vector3d lift = 0.01 * (normal.allFinite() ? normal : Vector3d::UnitZ());
      const double brute = BruteForce(points, a + lift, b + lift, c + lift, 1.0);
      CHECK(
          MatchesBruteForce(tree.NearestSquaredDistance(a + lift, b + lift, c + lift, 1.0), brute));
    }
  }
}

}  // namespace
}  // namespace nbv::oracle
