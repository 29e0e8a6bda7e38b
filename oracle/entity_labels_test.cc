// SPDX-License-Identifier: Apache-2.0
#include "oracle/entity_labels.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "aria/scene.h"
#include "geometry/ply_io.h"
#include "oracle/labels_json.h"
#include "oracle/oracle_labeler.h"
#include "tests/support/synthetic_scene.h"
#include "util/errors.h"
#include "util/random.h"

namespace nbv::oracle {
namespace {

using Eigen::Vector3d;
using Eigen::Vector3f;

// Turned 30 deg about z, centred at (2, 0, 0.5): the frame of the small test scene's cube.
geometry::Rigid3d CubePose() {
  return geometry::Rigid3d(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 6, Vector3d::UnitZ())),
                           Vector3d(2, 0, 0.5));
}

aria::Entity MakeEntity(int64_t uid,
                        const geometry::Rigid3d& pose,
                        const Eigen::AlignedBox3d& box,
                        const std::string& class_name = "") {
  aria::Entity entity;
  entity.uid = uid;
  entity.class_name = class_name;
  entity.T_world_object = pose;
  entity.box_in_object = box;
  return entity;
}

void AddQuad(geometry::TriangleMesh* mesh, const std::array<Vector3d, 4>& corners) {
  const uint32_t first = static_cast<uint32_t>(mesh->vertices.size());
  for (const Vector3d& corner : corners) mesh->vertices.push_back(corner.cast<float>());
  mesh->faces.push_back({first, first + 1, first + 2});
  mesh->faces.push_back({first, first + 2, first + 3});
}

// The cube [-0.5, 0.5]^3 in CubePose's frame: 12 faces, the first of the mesh.
geometry::TriangleMesh CubeMesh() {
  geometry::TriangleMesh mesh;
  const geometry::Rigid3d pose = CubePose();
  for (int axis = 0; axis < 3; ++axis) {
    for (const double side : {-0.5, 0.5}) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      std::array<Vector3d, 4> corners;
      const double us[4] = {-0.5, 0.5, 0.5, -0.5}, vs[4] = {-0.5, -0.5, 0.5, 0.5};
      for (int k = 0; k < 4; ++k) {
        Vector3d local;
        local[axis] = side;
        local[u] = us[k];
        local[v] = vs[k];
        corners[k] = pose * local;
      }
      AddQuad(&mesh, corners);
    }
  }
  return mesh;
}

// The cube, then a wall in the plane x = -5 (faces 12 and 13), far outside the cube's region.
geometry::TriangleMesh CubeAndWall() {
  geometry::TriangleMesh mesh = CubeMesh();
  AddQuad(&mesh,
          {Vector3d(-5, -3, 0), Vector3d(-5, 3, 0), Vector3d(-5, 3, 3), Vector3d(-5, -3, 3)});
  return mesh;
}

// A point on face f, uniformly drawn.
Vector3f OnFace(const geometry::TriangleMesh& mesh, uint32_t f, Rng* rng) {
  double a = rng->Uniform(), b = rng->Uniform();
  if (a + b > 1) {
    a = 1 - a;
    b = 1 - b;
  }
  const auto& face = mesh.faces[f];
  return (mesh.vertices[face[0]].cast<double>() +
          a * (mesh.vertices[face[1]] - mesh.vertices[face[0]]).cast<double>() +
          b * (mesh.vertices[face[2]] - mesh.vertices[face[0]]).cast<double>())
      .cast<float>();
}

CandidateRender RenderOnFaces(const geometry::TriangleMesh& mesh,
                              const std::vector<uint32_t>& faces,
                              int count,
                              Rng* rng) {
  CandidateRender render;
  for (int i = 0; i < count; ++i) {
    const uint32_t f = faces[static_cast<size_t>(i) % faces.size()];
    render.points_world.push_back(OnFace(mesh, f, rng));
    render.point_faces.push_back(f);
  }
  return render;
}

// Independent of EntityRegion: the point in the cube's frame by the rotation's transpose.
bool InCubeRegion(const Vector3f& p, double half_extent) {
  const geometry::Rigid3d pose = CubePose();
  const Vector3d local = pose.RotationMatrix().transpose() * (p.cast<double>() - pose.translation);
  return local.cwiseAbs().maxCoeff() <= half_extent;
}

TEST_CASE("LabelEntity: RRI_e equals brute force on the cropped region", "[oracle][entities]") {
  Rng rng(3);
  const geometry::TriangleMesh mesh = CubeAndWall();
  const geometry::TriangleMesh cube = CubeMesh();  // the crop, by construction
  const geometry::MeshRaycaster raycaster(mesh);
  const aria::Entity entity = MakeEntity(
      4, CubePose(), Eigen::AlignedBox3d(Vector3d::Constant(-0.5), Vector3d::Constant(0.5)));
  const double margin = 0.1;
  const EntityRegion region = EntityRegion::Of(entity, margin);

  // P_t: noisy points around the cube (some beyond the margin) and on the wall.
  std::vector<Vector3f> base;
  for (int i = 0; i < 200; ++i) {
    const Vector3d local(rng.Uniform(-0.8, 0.8), rng.Uniform(-0.8, 0.8), rng.Uniform(-0.8, 0.8));
    base.push_back((CubePose() * local).cast<float>());
  }
  while (base.size() < 250) {  // on the wall's half y < 0
    const Vector3f p = OnFace(mesh, 12 + base.size() % 2, &rng);
    if (p.y() < 0) base.push_back(p);
  }
  // Candidates: on the cube's faces 0-5, on faces 6-11 and the wall, on the wall alone.
  std::vector<CandidateRender> renders = {
      RenderOnFaces(mesh, {0, 1, 2, 3, 4, 5}, 120, &rng),
      RenderOnFaces(mesh, {6, 7, 8, 9, 10, 11, 12, 13}, 160, &rng),
      RenderOnFaces(mesh, {12, 13}, 80, &rng),
      CandidateRender{}};
  const std::vector<bool> valid = {true, true, true, false};

  std::vector<Vector3f> reference_base;
  for (const Vector3f& p : base) {
    if (InCubeRegion(p, 0.5 + margin)) reference_base.push_back(p);
  }
  REQUIRE(reference_base.size() > 20);
  REQUIRE(reference_base.size() < 200);
  const ChamferTerms reference_before = BruteForceChamfer(reference_base, cube);

  for (const int threads : {1, 2}) {
    const EntityLabel label =
        LabelEntity(entity, region, mesh, raycaster, base, renders, valid, threads);
    REQUIRE(label.status == EntityLabelStatus::kOk);
    CHECK(label.crop_faces == 12);
    CHECK(label.before.num_points == static_cast<int64_t>(reference_base.size()));
    CHECK(label.before.accuracy == Approx(reference_before.accuracy).epsilon(1e-9));
    CHECK(label.before.completeness == Approx(reference_before.completeness).epsilon(1e-9));
    REQUIRE(label.candidates.size() == 4);
    for (size_t c = 0; c < 2; ++c) {
      INFO("candidate " << c);
      std::vector<Vector3f> fused = reference_base;
      for (const Vector3f& p : renders[c].points_world) {
        if (InCubeRegion(p, 0.5 + margin)) fused.push_back(p);
      }
      const ChamferTerms after = BruteForceChamfer(fused, cube);
      CHECK(label.candidates[c].status == EntityLabelStatus::kOk);
      CHECK(label.candidates[c].after.accuracy ==
            Approx(after.accuracy).epsilon(1e-9).margin(1e-15));
      CHECK(label.candidates[c].after.completeness == Approx(after.completeness).epsilon(1e-9));
      CHECK(label.candidates[c].rri ==
            Approx((reference_before.chamfer() - after.chamfer()) / reference_before.chamfer())
                .epsilon(1e-9));
      CHECK(label.candidates[c].rri > 0);
    }
    // The wall-only candidate sees nothing of the cube; the invalid one has no points at all.
    CHECK(label.candidates[2].status == EntityLabelStatus::kMissesRegion);
    CHECK(label.candidates[2].rri == 0.0);
    CHECK(label.candidates[2].num_points == 0);
    CHECK(label.candidates[3].status == EntityLabelStatus::kCandidateInvalid);
    CHECK(label.candidates[3].rri == 0.0);
  }

  SECTION("a region without mesh is an empty crop, one without points of P_t has no label") {
    const aria::Entity nothing = MakeEntity(
        5, geometry::Rigid3d(), Eigen::AlignedBox3d(Vector3d(0, 8, 0), Vector3d(1, 9, 1)));
    const EntityLabel empty = LabelEntity(
        nothing, EntityRegion::Of(nothing, margin), mesh, raycaster, base, renders, valid, 1);
    CHECK(empty.status == EntityLabelStatus::kEmptyCrop);
    CHECK(empty.crop_faces == 0);
    CHECK(empty.candidates.empty());
    // A patch of the wall's half y > 0, where P_t has no point: the wall's two faces reach into it.
    const aria::Entity wall_top = MakeEntity(
        6, geometry::Rigid3d(), Eigen::AlignedBox3d(Vector3d(-5.2, 1, 1), Vector3d(-4.8, 2, 2)));
    const EntityLabel unseen = LabelEntity(
        wall_top, EntityRegion::Of(wall_top, margin), mesh, raycaster, base, renders, valid, 1);
    CHECK(unseen.crop_faces == 2);
    CHECK(unseen.status == EntityLabelStatus::kNoRegionPoints);
    CHECK(unseen.candidates.empty());
  }
}

TEST_CASE("BoxSurfaceSamples: a regular grid on the six faces", "[oracle][entities]") {
  aria::Entity entity = MakeEntity(
      1, CubePose(), Eigen::AlignedBox3d(Vector3d::Constant(-0.5), Vector3d::Constant(0.5)));
  const std::vector<Vector3d> samples = BoxSurfaceSamples(entity, 0.5);
  CHECK(samples.size() == 6 * 2 * 2);  // by hand: a 1 m face at 0.5 m spacing is 2 x 2
  for (const Vector3d& s : samples) {
    const Vector3d local = entity.T_world_object.Inverse() * s;
    CHECK(local.cwiseAbs().maxCoeff() == Approx(0.5));
    CHECK(local.cwiseAbs().minCoeff() == Approx(0.25));
  }
}

// A unit cube 3 m in front of a camera at the origin (RDF: looking along +z), whose field of view
// holds it whole; by hand with the heuristic's 5 cm samples (20 x 20 per face, 2400) and 0.1 m.
TEST_CASE("EntityCoverageScores: the unobserved share of the box in view", "[oracle][entities]") {
  const aria::Entity cube =
      MakeEntity(1,
                 geometry::Rigid3d(Eigen::Quaterniond::Identity(), Vector3d(0, 0, 3)),
                 Eigen::AlignedBox3d(Vector3d::Constant(-0.5), Vector3d::Constant(0.5)));
  const geometry::CameraModel camera =
      geometry::CameraModel::Pinhole(100, 100, 49.5, 49.5, 100, 100);
  const geometry::Rigid3d facing,
      away(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Vector3d::UnitY())), Vector3d::Zero());
  CHECK(EntityCoverageScores(cube, {}, {facing, away}, camera, 0.01, 20, 2) ==
        std::vector<double>{1.0, 0.0});
  // Points on the front face's sample grid observe it (400) and the two nearest rows of each side
  // face (the rows 0.025 and 0.075 m behind it are within 0.1 m of the edge's points; 4 x 2 x 20).
  std::vector<Vector3f> front;
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 20; ++j) front.emplace_back(-0.475f + 0.05f * i, -0.475f + 0.05f * j, 2.5f);
  }
  const std::vector<double> scores =
      EntityCoverageScores(cube, front, {facing}, camera, 0.01, 20, 1);
  CHECK(scores[0] == Approx((2400.0 - 400 - 160) / 2400));
}

TEST_CASE("EntityRegion: containment and distance in the entity's own frame",
          "[oracle][entities]") {
  const aria::Entity entity = MakeEntity(
      1, CubePose(), Eigen::AlignedBox3d(Vector3d::Constant(-0.5), Vector3d::Constant(0.5)));
  const EntityRegion region = EntityRegion::Of(entity, 0.1);
  // Along the cube's local x axis (world direction (cos 30, sin 30, 0)) from its centre.
  const Vector3d axis(std::cos(M_PI / 6), std::sin(M_PI / 6), 0);
  CHECK(region.Contains((CubePose().translation + 0.59 * axis).cast<float>()));
  CHECK_FALSE(region.Contains((CubePose().translation + 0.61 * axis).cast<float>()));
  CHECK(region.Distance(CubePose().translation + 2.6 * axis) == Approx(2.0));
  CHECK(region.Distance(CubePose().translation) == 0.0);
  // (0.52, 0, 0) from the centre in the world is (0.45, -0.26, 0) in the cube's frame: inside.
  CHECK(region.Contains(Vector3f(2.52f, 0, 0.5f)));
}

TEST_CASE("SelectEntities: the nearest within the radius, capped, plus the named ones",
          "[oracle][entities]") {
  const Eigen::AlignedBox3d unit(Vector3d::Constant(-0.5), Vector3d::Constant(0.5));
  auto at = [&](int64_t uid, double x, const std::string& class_name) {
    return MakeEntity(uid,
                      geometry::Rigid3d(Eigen::Quaterniond::Identity(), Vector3d(x, 0, 0)),
                      unit,
                      class_name);
  };
  // Distances from the origin with margin 0: 0.5, 1.5, 2.5, 9.5 (uids in scene order).
  const std::vector<aria::Entity> entities = {
      at(10, 3, "chair"), at(11, 1, "table"), at(12, 2, "table"), at(13, 10, "lamp")};
  EntityOptions options;
  options.margin_m = 0;
  options.radius_m = 2.0;
  options.max_per_snippet = 1;
  auto uids = [&](const EntityOptions& o) {
    std::vector<int64_t> out;
    for (const aria::Entity* e : SelectEntities(entities, Vector3d::Zero(), o))
      out.push_back(e->uid);
    return out;
  };
  CHECK(uids(options) == std::vector<int64_t>{11});
  options.max_per_snippet = 5;
  CHECK(uids(options) == std::vector<int64_t>{11, 12});
  options.classes = "lamp";
  CHECK(uids(options) == std::vector<int64_t>{11, 12, 13});
  options.max_per_snippet = 0;
  options.classes = "";
  options.uids = "10,13";
  CHECK(uids(options) == std::vector<int64_t>{10, 13});
  options.uids = "14";
  CHECK_THROWS_WITH(uids(options), Catch::Contains("entities.uids") && Catch::Contains("14"));
  options.uids = "x";
  std::string error;
  CHECK_FALSE(options.Check(&error));
  CHECK_THAT(error, Catch::Contains("uids"));
}

// The whole-scene equivalence: a region holding the whole mesh, with the scene's crop holding it
// too, gives RRI_e equal to the scene's RRI and the same terms before; and entity labels are the
// same bytes for 1 and 2 threads.
TEST_CASE("OracleLabeler: an entity holding the whole scene has the scene's RRI",
          "[oracle][entities]") {
  const aria::AriaScene scene = aria::LoadAriaScene(testing::SmallSyntheticScene());
  const aria::Snippetizer snippetizer(scene, aria::SnippetOptions{});
  const geometry::TriangleMesh mesh = geometry::ReadPly(*scene.mesh_path);
  const aria::Snippet snippet = snippetizer.Make(2);
  OracleOptions options;
  options.crop_margin_m = 100;  // the scene's crop is the whole mesh
  options.entities.uids = "77";
  const aria::Entity world =
      MakeEntity(77,
                 geometry::Rigid3d(),
                 Eigen::AlignedBox3d(Vector3d::Constant(-90), Vector3d::Constant(90)));
  const OracleLabeler labeler(mesh, scene.cameras[0], options, {world});
  const SnippetLabels labels = labeler.Label(snippet);
  REQUIRE(labels.valid);
  REQUIRE(labels.entities.size() == 1);
  const EntityLabel& entity = labels.entities[0];
  REQUIRE(entity.status == EntityLabelStatus::kOk);
  CHECK(entity.crop_faces == labels.crop_faces);
  CHECK(entity.before.accuracy == Approx(labels.before.accuracy).epsilon(1e-12));
  CHECK(entity.before.completeness == Approx(labels.before.completeness).epsilon(1e-12));
  for (size_t c = 0; c < labels.candidates.size(); ++c) {
    if (!labels.candidates[c].valid) continue;
    CHECK(entity.candidates[c].rri == Approx(labels.candidates[c].rri).epsilon(1e-12));
    // entity_weight 1, scene_weight 0: the total is RRI_e.
    CHECK(labels.candidates[c].rri_total == entity.candidates[c].rri);
  }
  OracleOptions unknown = options;
  unknown.entities.uids = "78";
  CHECK_THROWS_AS(OracleLabeler(mesh, scene.cameras[0], unknown, {world}), ConfigError);
}

TEST_CASE("OracleLabeler: the scene's own objects labeled, identically for 1 and 2 threads",
          "[oracle][entities]") {
  const aria::AriaScene scene = aria::LoadAriaScene(testing::SmallSyntheticScene());
  const std::vector<aria::Entity> entities =
      aria::ReadEntities(testing::SmallSyntheticScene(), scene.world_bound_m);
  REQUIRE(entities.size() >= 2);
  const aria::Snippetizer snippetizer(scene, aria::SnippetOptions{});
  const geometry::TriangleMesh mesh = geometry::ReadPly(*scene.mesh_path);
  const aria::Snippet snippet = snippetizer.Make(2);
  OracleOptions options;
  options.entities.max_per_snippet = 3;
  options.entities.radius_m = 10;
  options.entities.scene_weight = 0.5;
  options.num_threads = 1;
  const OracleLabeler single(mesh, scene.cameras[0], options, entities);
  options.num_threads = 2;
  const OracleLabeler dual(mesh, scene.cameras[0], options, entities);
  const SnippetLabels a = single.Label(snippet);
  const SnippetLabels b = dual.Label(snippet);
  REQUIRE(a.valid);
  CHECK(SnippetLabelsJsonLine(a, snippet, single.camera()) ==
        SnippetLabelsJsonLine(b, snippet, dual.camera()));
  REQUIRE(a.entities.size() == std::min<size_t>(3, entities.size()));
  int labeled = 0, improving = 0;
  for (const EntityLabel& entity : a.entities) {
    if (entity.status != EntityLabelStatus::kOk) continue;
    ++labeled;
    for (const EntityCandidateLabel& candidate : entity.candidates) {
      CHECK(std::isfinite(candidate.rri));
      CHECK(candidate.rri <= 1.0);
      improving += candidate.rri > 0 ? 1 : 0;
    }
  }
  CHECK(labeled >= 1);
  CHECK(improving >= 1);
  // Eq. 51 by hand for one candidate.
  double sum = 0;
  for (const EntityLabel& entity : a.entities)
    if (entity.status == EntityLabelStatus::kOk) sum += entity.candidates[0].rri;
  CHECK(a.candidates[0].rri_total == Approx(sum + 0.5 * a.candidates[0].rri));
}

}  // namespace
}  // namespace nbv::oracle
