// SPDX-License-Identifier: Apache-2.0
#include "oracle/rri_scorer.h"

#include <catch2/catch.hpp>

#include "oracle/mesh_crop.h"
#include "util/random.h"

namespace nbv::oracle {
namespace {

using Eigen::Vector3f;

geometry::TriangleMesh RandomMesh(int faces, Rng* rng, bool with_degenerate) {
  geometry::TriangleMesh mesh;
  for (int f = 0; f < faces; ++f) {
    const Vector3f centre(rng->Uniform(), rng->Uniform(), rng->Uniform());
    for (int k = 0; k < 3; ++k)
      mesh.vertices.push_back(centre +
                              0.15f * Vector3f(rng->Normal(), rng->Normal(), rng->Normal()));
    mesh.faces.push_back({uint32_t(3 * f), uint32_t(3 * f + 1), uint32_t(3 * f + 2)});
  }
  if (with_degenerate) {
    mesh.vertices.push_back({0.5f, 0.5f, 0.5f});
    mesh.vertices.push_back({0.7f, 0.5f, 0.5f});
    mesh.vertices.push_back({0.9f, 0.5f, 0.5f});  // collinear
    const uint32_t n = static_cast<uint32_t>(mesh.vertices.size());
    mesh.faces.push_back({n - 3, n - 2, n - 1});
    mesh.faces.push_back({n - 3, n - 3, n - 2});  // repeated index
  }
  return mesh;
}

std::vector<Vector3f> RandomPoints(int count, Rng* rng) {
  std::vector<Vector3f> points;
  for (int i = 0; i < count; ++i)
    points.emplace_back(rng->Uniform(-0.2, 1.2), rng->Uniform(-0.2, 1.2), rng->Uniform(-0.2, 1.2));
  return points;
}

CroppedMesh WholeMesh(const geometry::TriangleMesh& mesh) {
  CroppedMesh crop;
  crop.mesh = mesh;
  for (size_t f = 0; f < mesh.num_faces(); ++f)
    crop.crop_face_of_face.push_back(static_cast<int32_t>(f));
  return crop;
}

void CheckRelative(double value, double reference) {
  CHECK(std::abs(value - reference) <= 1e-6 * std::max(std::abs(reference), 1e-300));
}

TEST_CASE("RriScorer: equals the brute-force formulas on random clouds", "[oracle]") {
  Rng rng(21);
  for (int trial = 0; trial < 6; ++trial) {
    const geometry::TriangleMesh mesh = RandomMesh(150, &rng, trial % 2 == 1);
    const CroppedMesh crop = WholeMesh(mesh);
    const std::vector<Vector3f> base = RandomPoints(300, &rng);
    const RriScorer scorer(crop, base, 1 + trial % 2);
    const ChamferTerms brute_before = BruteForceChamfer(base, mesh);
    CheckRelative(scorer.before().accuracy, brute_before.accuracy);
    CheckRelative(scorer.before().completeness, brute_before.completeness);
    for (int candidate = 0; candidate < 3; ++candidate) {
      const std::vector<Vector3f> added = RandomPoints(50 + 100 * candidate, &rng);
      std::vector<Vector3f> all = base;
      all.insert(all.end(), added.begin(), added.end());
      const ChamferTerms brute_after = BruteForceChamfer(all, mesh);
      const ChamferTerms after = scorer.After(added);
      CHECK(after.num_points == static_cast<int64_t>(all.size()));
      CheckRelative(after.accuracy, brute_after.accuracy);
      CheckRelative(after.completeness, brute_after.completeness);
      CheckRelative(
          RelativeReconstructionImprovement(scorer.before().chamfer(), after.chamfer()),
          RelativeReconstructionImprovement(brute_before.chamfer(), brute_after.chamfer()));
    }
  }
}

TEST_CASE("RriScorer: points on vertices, edges and faces, with source-face hints", "[oracle]") {
  Rng rng(5);
  const geometry::TriangleMesh mesh = RandomMesh(80, &rng, true);
  const CroppedMesh crop = WholeMesh(mesh);
  const std::vector<Vector3f> base = RandomPoints(100, &rng);
  const RriScorer scorer(crop, base, 2);
  std::vector<Vector3f> on_mesh;
  std::vector<uint32_t> faces;
  for (uint32_t f = 0; f < 80; ++f) {
    const auto& face = mesh.faces[f];
    const Vector3f a = mesh.vertices[face[0]], b = mesh.vertices[face[1]],
                   c = mesh.vertices[face[2]];
    for (const Vector3f& p : {a, Vector3f(0.5f * (a + b)), Vector3f((a + b + c) / 3.0f)}) {
      on_mesh.push_back(p);
      faces.push_back(f);
    }
  }
  std::vector<Vector3f> all = base;
  all.insert(all.end(), on_mesh.begin(), on_mesh.end());
  const ChamferTerms brute = BruteForceChamfer(all, mesh);
  const ChamferTerms hinted = scorer.After(on_mesh, &faces);
  const ChamferTerms plain = scorer.After(on_mesh);
  CheckRelative(hinted.accuracy, brute.accuracy);
  CheckRelative(hinted.completeness, brute.completeness);
  // The hint shortcut agrees with full closest-face queries to floating-point noise.
  CHECK(std::abs(hinted.accuracy - plain.accuracy) <= 1e-10);
  CHECK(hinted.completeness == plain.completeness);
}

// The labeler's raycaster over the whole mesh, restricted to the crop, stands in for a BVH built
// over the crop: the same distances, bit for bit, for base points, candidates and hints.
TEST_CASE("RriScorer: the source mesh's raycaster gives the crop's own distances", "[oracle]") {
  Rng rng(9);
  const geometry::TriangleMesh mesh = RandomMesh(200, &rng, true);
  const CroppedMesh crop = CropMesh(
      mesh, Eigen::AlignedBox3d(Eigen::Vector3d::Constant(-1), Eigen::Vector3d(0.5, 2, 2)));
  REQUIRE(crop.mesh.num_faces() > 20);
  REQUIRE(crop.mesh.num_faces() < mesh.num_faces());
  const geometry::MeshRaycaster source(mesh);
  const std::vector<Vector3f> base = RandomPoints(200, &rng);
  const RriScorer own(crop, base, 2), shared(crop, base, 2, &source);
  CHECK(own.before().accuracy == shared.before().accuracy);
  CHECK(own.before().completeness == shared.before().completeness);
  std::vector<Vector3f> candidate = RandomPoints(100, &rng);
  std::vector<uint32_t> faces(candidate.size(), static_cast<uint32_t>(mesh.num_faces()));
  for (uint32_t f = 0; f < mesh.num_faces(); f += 3) {  // points on faces in and out of the crop
    const auto& face = mesh.faces[f];
    candidate.push_back((mesh.vertices[face[0]] + mesh.vertices[face[1]] + mesh.vertices[face[2]]) /
                        3.0f);
    faces.push_back(f);
  }
  const ChamferTerms a = own.After(candidate, &faces), b = shared.After(candidate, &faces);
  CHECK(a.accuracy == b.accuracy);
  CHECK(a.completeness == b.completeness);
  const geometry::MeshRaycaster other(crop.mesh);  // not the crop's source: refused
  CHECK_THROWS(RriScorer(crop, base, 1, &other));
}

TEST_CASE("RriScorer: an empty candidate cloud gives RRI 0, covering the mesh gives RRI > 0",
          "[oracle]") {
  Rng rng(8);
  const geometry::TriangleMesh mesh = RandomMesh(40, &rng, false);
  const CroppedMesh crop = WholeMesh(mesh);
  const std::vector<Vector3f> base = RandomPoints(20, &rng);
  const RriScorer scorer(crop, base, 1);
  const ChamferTerms empty = scorer.After({});
  CHECK(RelativeReconstructionImprovement(scorer.before().chamfer(), empty.chamfer()) == 0.0);
  std::vector<Vector3f> vertices(mesh.vertices.begin(), mesh.vertices.end());
  const ChamferTerms covered = scorer.After(vertices);
  CHECK(covered.completeness == 0.0);
  CHECK(RelativeReconstructionImprovement(scorer.before().chamfer(), covered.chamfer()) > 0.5);
  CHECK(RelativeReconstructionImprovement(0.0, 0.0) == 0.0);
}

TEST_CASE("RriScorer: Add makes before() bit-identical to the After() it replaces", "[oracle]") {
  Rng rng(7);
  const geometry::TriangleMesh mesh = RandomMesh(120, &rng, true);
  const CroppedMesh crop = WholeMesh(mesh);
  const std::vector<Vector3f> base = RandomPoints(200, &rng);
  for (const int threads : {1, 2}) {
    RriScorer scorer(crop, base, threads);
    std::vector<Vector3f> all = base;
    for (int round = 0; round < 3; ++round) {
      const std::vector<Vector3f> added = RandomPoints(50 + 40 * round, &rng);
      const ChamferTerms expected = scorer.After(added);
      scorer.Add(added);
      CHECK(scorer.before().accuracy == expected.accuracy);
      CHECK(scorer.before().completeness == expected.completeness);
      CHECK(scorer.before().num_points == expected.num_points);
      all.insert(all.end(), added.begin(), added.end());
      const ChamferTerms brute = BruteForceChamfer(all, mesh);
      CheckRelative(scorer.before().chamfer(), brute.chamfer());
      REQUIRE(scorer.point_squared_distances().size() == all.size());
    }
    scorer.Add({});
    CHECK(scorer.point_squared_distances().size() == all.size());
  }
}

}  // namespace
}  // namespace nbv::oracle
