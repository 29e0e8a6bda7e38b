// SPDX-License-Identifier: Apache-2.0
#include "geometry/mesh_raycaster.h"

#include <catch2/catch.hpp>

#include "geometry/point_triangle.h"
#include "util/random.h"

namespace nbv::geometry {
namespace {

// A random triangle soup in the unit cube.
TriangleMesh RandomSoup(int faces, uint64_t seed) {
  Rng rng(seed);
  TriangleMesh mesh;
  for (int f = 0; f < faces; ++f) {
    const Eigen::Vector3f centre(rng.Uniform(), rng.Uniform(), rng.Uniform());
    for (int k = 0; k < 3; ++k) {
      mesh.vertices.push_back(centre +
                              0.1f * Eigen::Vector3f(rng.Normal(), rng.Normal(), rng.Normal()));
    }
    mesh.faces.push_back({uint32_t(3 * f), uint32_t(3 * f + 1), uint32_t(3 * f + 2)});
  }
  return mesh;
}

TriangleMesh Floor() {  // the square [-1, 1]^2 at z = 0
  TriangleMesh mesh;
  mesh.vertices = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  mesh.faces = {{0, 1, 2}, {0, 2, 3}};
  return mesh;
}

TEST_CASE("MeshRaycaster: ray hits, misses and ranges", "[geometry]") {
  const TriangleMesh mesh = Floor();
  const MeshRaycaster raycaster(mesh);
  const auto hit = raycaster.Intersect({0.2f, 0.3f, 2.0f}, {0, 0, -1});
  REQUIRE(hit.has_value());
  CHECK(hit->distance == Approx(2.0f));
  // Faces wound counter-clockwise seen from +z.
  CHECK(raycaster.FaceNormal(hit->face).z() == Approx(1.0f));
  CHECK_FALSE(raycaster.Intersect({2.0f, 0, 2.0f}, {0, 0, -1}).has_value());
  CHECK_FALSE(raycaster.Intersect({0, 0, 2.0f}, {0, 0, -1}, 0.0f, 1.5f).has_value());
  CHECK(raycaster.Occluded({0, 0, 2.0f}, {0, 0, -1}, 0.0f, 2.5f));
  CHECK_FALSE(raycaster.Occluded({0, 0, 2.0f}, {0, 0, -1}, 0.0f, 1.9f));
}

TEST_CASE("MeshRaycaster: packets give the same hits as single rays", "[geometry]") {
  const TriangleMesh mesh = RandomSoup(500, 3);
  const MeshRaycaster raycaster(mesh);
  Rng rng(4);
  const Eigen::Vector3f origin(0.5f, 0.5f, -1.0f);
  std::vector<Eigen::Vector3f> directions;
  for (int i = 0; i < 203; ++i) {
    directions.push_back(
        Eigen::Vector3f(0.4f * rng.Normal(), 0.4f * rng.Normal(), 1.0f).normalized());
  }
  std::vector<MeshRaycaster::Hit> hits(directions.size());
  raycaster.IntersectFromOrigin(
      origin, directions.data(), directions.size(), 0.0f, 100.0f, hits.data());
  int hit_count = 0;
  for (size_t i = 0; i < directions.size(); ++i) {
    const auto single = raycaster.Intersect(origin, directions[i], 0.0f, 100.0f);
    CHECK(single.has_value() == std::isfinite(hits[i].distance));
    if (single) {
      ++hit_count;
      CHECK(single->distance == hits[i].distance);
      CHECK(single->face == hits[i].face);
    }
  }
  CHECK(hit_count > 20);
}

TEST_CASE("MeshRaycaster: closest point equals brute force", "[geometry]") {
  const TriangleMesh mesh = RandomSoup(300, 8);
  const MeshRaycaster raycaster(mesh);
  Rng rng(9);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d p(rng.Uniform(-0.5, 1.5), rng.Uniform(-0.5, 1.5), rng.Uniform(-0.5, 1.5));
    double best = 1e300;
    for (const auto& face : mesh.faces) {
      best = std::min(best,
                      PointTriangleSquaredDistance(p,
                                                   mesh.vertices[face[0]].cast<double>(),
                                                   mesh.vertices[face[1]].cast<double>(),
                                                   mesh.vertices[face[2]].cast<double>()));
    }
    const auto closest = raycaster.Closest(p);
    REQUIRE(closest.has_value());
    CHECK(closest->squared_distance == best);
    CHECK((closest->point - p).squaredNorm() == Approx(best));
    const double distance = std::sqrt(best);
    CHECK(raycaster.Closest(p, distance * 0.999).has_value() == false);
    CHECK(raycaster.Closest(p, distance * 1.001).has_value());
  }
  const TriangleMesh empty;
  CHECK(std::isinf(MeshRaycaster(empty).Distance(Eigen::Vector3d::Zero())));
}

}  // namespace
}  // namespace nbv::geometry
