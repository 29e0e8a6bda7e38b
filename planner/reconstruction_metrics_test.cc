// SPDX-License-Identifier: Apache-2.0
#include "planner/reconstruction_metrics.h"

#include <catch2/catch.hpp>

#include "geometry/point_triangle.h"
#include "util/errors.h"
#include "util/random.h"

namespace nbv::planner {
namespace {

using Eigen::Vector3f;

// A unit-square floor of 2 x 8 x 8 triangles plus a small tilted triangle above it.
geometry::TriangleMesh SmallMesh() {
  geometry::TriangleMesh mesh;
  const int n = 8;
  for (int y = 0; y <= n; ++y) {
    for (int x = 0; x <= n; ++x) mesh.vertices.emplace_back(float(x) / n, float(y) / n, 0.0f);
  }
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const uint32_t a = y * (n + 1) + x, b = a + 1, c = a + n + 1, d = c + 1;
      mesh.faces.push_back({a, b, d});
      mesh.faces.push_back({a, d, c});
    }
  }
  const uint32_t base = static_cast<uint32_t>(mesh.vertices.size());
  mesh.vertices.emplace_back(0.2f, 0.2f, 0.5f);
  mesh.vertices.emplace_back(0.6f, 0.3f, 0.7f);
  mesh.vertices.emplace_back(0.3f, 0.7f, 0.6f);
  mesh.faces.push_back({base, base + 1, base + 2});
  return mesh;
}

std::vector<Vector3f> NoisyPoints(int count, double noise, Rng* rng) {
  std::vector<Vector3f> points;
  for (int i = 0; i < count; ++i) {
    points.emplace_back(rng->Uniform(0, 0.6),
                        rng->Uniform(0, 1),
                        rng->Uniform(-noise, noise));  // part of the floor
  }
  return points;
}

double SquaredDistanceToMesh(const Vector3f& p, const geometry::TriangleMesh& mesh) {
  double best = INFINITY;
  for (const auto& f : mesh.faces) {
    best = std::min(best,
                    geometry::PointTriangleSquaredDistance(p.cast<double>(),
                                                           mesh.vertices[f[0]].cast<double>(),
                                                           mesh.vertices[f[1]].cast<double>(),
                                                           mesh.vertices[f[2]].cast<double>()));
  }
  return best;
}

// The definitions, by brute force over every pair.
ReconstructionMetrics BruteForce(const EvaluationRegion& region,
                                 const std::vector<Vector3f>& points,
                                 double tau) {
  const geometry::TriangleMesh& mesh = region.crop().mesh;
  const oracle::ChamferTerms terms = oracle::BruteForceChamfer(points, mesh);
  ReconstructionMetrics m;
  m.accuracy = terms.accuracy;
  m.completeness = terms.completeness;
  m.chamfer = terms.chamfer();
  int precise = 0;
  for (const Vector3f& p : points) precise += SquaredDistanceToMesh(p, mesh) < tau * tau;
  int recalled = 0;
  for (const Vector3f& s : region.surface_samples()) {
    double best = INFINITY;
    for (const Vector3f& p : points) best = std::min(best, double((p - s).squaredNorm()));
    recalled += best < tau * tau;
  }
  m.precision = double(precise) / points.size();
  m.recall = double(recalled) / region.surface_samples().size();
  m.fscore = 2 * m.precision * m.recall / (m.precision + m.recall);
  return m;
}

void CheckMetrics(const ReconstructionMetrics& a, const ReconstructionMetrics& b) {
  CHECK(a.accuracy == Approx(b.accuracy).epsilon(1e-6));
  CHECK(a.completeness == Approx(b.completeness).epsilon(1e-6));
  CHECK(a.chamfer == Approx(b.chamfer).epsilon(1e-6));
  CHECK(a.precision == b.precision);
  CHECK(a.recall == b.recall);
  CHECK(a.fscore == Approx(b.fscore).epsilon(1e-12));
}

TEST_CASE("Metrics: equal the brute-force definitions, incrementally, for any thread count",
          "[planner]") {
  const geometry::TriangleMesh mesh = SmallMesh();
  MetricsOptions options;
  options.fscore_threshold_m = 0.05;
  options.recall_samples_per_m2 = 900;
  const EvaluationRegion region(mesh, options, 3);
  REQUIRE(region.crop().mesh.num_faces() == mesh.num_faces());
  REQUIRE(region.surface_samples().size() > 900);  // the floor (1 m^2) and the tilted triangle
  Rng rng(5);
  std::vector<Vector3f> all = NoisyPoints(150, 0.08, &rng);
  ReconstructionEvaluator one(region, all, options, 1), two(region, all, options, 2);
  CheckMetrics(one.metrics(), BruteForce(region, all, 0.05));
  const double initial_recall = one.metrics().recall;
  CHECK(initial_recall > 0.0);
  CHECK(initial_recall < 0.7);  // the points cover only part of the floor
  for (int round = 0; round < 2; ++round) {
    CapturedPoints captured;
    captured.points_world = NoisyPoints(100, 0.02, &rng);
    for (Vector3f& p : captured.points_world) p.x() += 0.4f;  // the rest of the floor
    // Faces the crop does not have: no hint, every distance searched.
    captured.faces.assign(captured.size(), UINT32_MAX);
    one.Add(captured);
    two.Add(captured);
    all.insert(all.end(), captured.points_world.begin(), captured.points_world.end());
    CheckMetrics(one.metrics(), BruteForce(region, all, 0.05));
    const ReconstructionMetrics a = one.metrics(), b = two.metrics();
    CHECK(a.chamfer == b.chamfer);
    CHECK(a.recall == b.recall);
    CHECK(a.precision == b.precision);
  }
  CHECK(one.metrics().recall > initial_recall);
}

TEST_CASE("Metrics: a box region keeps its faces and only the points inside it", "[planner]") {
  const geometry::TriangleMesh mesh = SmallMesh();
  MetricsOptions options;
  options.box = "0,0,-0.1,0.5,0.5,0.1";
  const EvaluationRegion region(mesh, options, 1);
  CHECK(region.crop().mesh.num_faces() < mesh.num_faces());
  const CapturedPoints inside =
      region.Select({{Vector3f(0.2f, 0.2f, 0.0f), Vector3f(0.9f, 0.9f, 0.0f)}, {}});
  REQUIRE(inside.size() == 1);
  CHECK(inside.points_world[0].x() == 0.2f);
  // Samples of the faces that cross the box's border lie inside it only.
  REQUIRE_FALSE(region.surface_samples().empty());
  for (const Vector3f& s : region.surface_samples()) {
    CHECK(s.x() <= 0.5f);
    CHECK(s.y() <= 0.5f);
  }
}

TEST_CASE("Metrics: bad boxes and regions are refused, naming the parameter", "[planner]") {
  const geometry::TriangleMesh mesh = SmallMesh();
  MetricsOptions options;
  for (const std::string box : {"1,2,3", "0,0,0,1,1,x", "0,0,0,0,1,1", "0,0,0,1,1,inf"}) {
    options.box = box;
    CHECK_THROWS_WITH(EvaluationRegion(mesh, options, 0), Catch::Contains("planner.metrics.box"));
  }
  options.box = "10,10,10,11,11,11";
  CHECK_THROWS_WITH(EvaluationRegion(mesh, options, 0), Catch::Contains("holds no face"));
  options.box = "0,0,-0.1,0.5,0.5,0.1";
  const EvaluationRegion region(mesh, options, 0);
  CHECK_THROWS_AS(ReconstructionEvaluator(region, {Vector3f(5, 5, 5)}, options, 1), ConfigError);
}

}  // namespace
}  // namespace nbv::planner
