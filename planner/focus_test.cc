// SPDX-License-Identifier: Apache-2.0
#include "planner/focus.h"

#include <catch2/catch.hpp>

#include "util/errors.h"

namespace nbv::planner {
namespace {

using Eigen::Vector3d;

aria::Entity Cube(int64_t uid, const Vector3d& centre, const std::string& class_name) {
  aria::Entity entity;
  entity.uid = uid;
  entity.class_name = class_name;
  entity.T_world_object = geometry::Rigid3d(Eigen::Quaterniond::Identity(), centre);
  entity.box_in_object = Eigen::AlignedBox3d(Vector3d::Constant(-0.5), Vector3d::Constant(0.5));
  return entity;
}

void AddCubeFaces(geometry::TriangleMesh* mesh, const Vector3d& centre) {
  // Two triangles of the cube's top face are enough for a crop.
  const uint32_t first = static_cast<uint32_t>(mesh->vertices.size());
  for (const auto& [x, y] : {std::pair{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}})
    mesh->vertices.push_back((centre + Vector3d(x, y, 0.5)).cast<float>());
  mesh->faces.push_back({first, first + 1, first + 2});
  mesh->faces.push_back({first, first + 2, first + 3});
}

// Objects along x at 2, 4, 6 and 8 m from the rig at the origin; the start's points see all but
// the lamp at 8 m, and the mesh has no face at the chair at 6 m.
struct Scene {
  std::vector<aria::Entity> entities = {Cube(1, {6, 0, 0}, "chair"),
                                        Cube(2, {2, 0, 0}, "table"),
                                        Cube(3, {4, 0, 0}, "table"),
                                        Cube(4, {8, 0, 0}, "lamp"),
                                        Cube(5, {3, 3, 0}, "sofa")};
  geometry::TriangleMesh mesh;
  aria::Snippet start;
  Scene() {
    for (const double x : {2.0, 4.0, 8.0}) AddCubeFaces(&mesh, {x, 0, 0});
    AddCubeFaces(&mesh, {3, 3, 0});
    start.scene_id = "s";
    start.T_world_rig = {geometry::Rigid3d()};
    start.timestamps_us = {0};
    for (const Vector3d& p :
         {Vector3d(2, 0, 0.5), Vector3d(4, 0, 0.5), Vector3d(6, 0, 0.5), Vector3d(3, 3, 0.5)})
      start.points_world.push_back(p.cast<float>());
  }
};

std::vector<int64_t> Uids(const std::vector<aria::Entity>& entities) {
  std::vector<int64_t> uids;
  for (const aria::Entity& e : entities) uids.push_back(e.uid);
  return uids;
}

TEST_CASE("ResolveFocus: uids, the nearest of a class, near:N of different classes, boxes",
          "[planner][entities]") {
  const Scene scene;
  auto resolve = [&](const std::vector<std::string>& specs, std::vector<std::string>* skipped) {
    return Uids(
        ResolveFocus(specs, scene.entities, {}, scene.start, scene.mesh, 0.1, 100, skipped));
  };
  std::vector<std::string> skipped;
  CHECK(resolve({"3"}, &skipped) == std::vector<int64_t>{3});
  CHECK(resolve({"table"}, &skipped) == std::vector<int64_t>{2});  // the nearer table
  // Distances with the 0.1 m margin: 1.4 (table 2), 3.39 (sofa: |(2.4, 2.4)|), 3.4 (table 3),
  // 5.4 (chair 1), 7.4 (lamp 4). near:3 passes over table 3 (a class taken), the chair (no mesh
  // face) and the lamp (no point of P_t in its region).
  CHECK(resolve({"near:2"}, &skipped) == std::vector<int64_t>{2, 5});
  CHECK(skipped.empty());
  CHECK(resolve({"near:3"}, &skipped) == std::vector<int64_t>{2, 5});
  REQUIRE(skipped.size() == 1);
  CHECK_THAT(skipped[0], Catch::Contains("near:3 found 2"));
  skipped.clear();
  CHECK(resolve({"1", "4", "2", "table"}, &skipped) == std::vector<int64_t>{2});
  REQUIRE(skipped.size() == 2);
  CHECK_THAT(skipped[0], Catch::Contains("uid 1 (chair)") && Catch::Contains("no mesh face"));
  CHECK_THAT(skipped[1], Catch::Contains("uid 4 (lamp)") && Catch::Contains("no point"));
  skipped.clear();
  const std::vector<aria::Entity> boxes = ResolveFocus(
      {"box:2,0,0,1,1,1,0,crate"}, scene.entities, {}, scene.start, scene.mesh, 0.1, 100, &skipped);
  REQUIRE(boxes.size() == 1);
  CHECK(boxes[0].uid == -1);
  CHECK(boxes[0].class_name == "crate");
  CHECK(resolve({"bed"}, &skipped).empty());
  CHECK_THAT(skipped.back(), Catch::Contains("no object of that class"));
  CHECK_THROWS_WITH(resolve({"9"}, &skipped), Catch::Contains("no object 9"));
  CHECK_THROWS_WITH(resolve({"near:0"}, &skipped), Catch::Contains("near:N"));
  CHECK_THROWS_AS(resolve({"box:1,2"}, &skipped), ConfigError);
}

}  // namespace
}  // namespace nbv::planner
