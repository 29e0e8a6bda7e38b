// SPDX-License-Identifier: Apache-2.0
#include "aria/entities.h"

#include <catch2/catch.hpp>

#include "tests/support/temp_dir.h"
#include "util/atomic_file.h"
#include "util/errors.h"

namespace nbv::aria {
namespace {

using testing::TempDir;

constexpr char kPoseHeader[] =
    "object_uid,timestamp[ns],t_wo_x[m],t_wo_y[m],t_wo_z[m],q_wo_w,q_wo_x,q_wo_y,q_wo_z\n";
constexpr char kBoxHeader[] =
    "object_uid,timestamp[ns],p_local_obj_xmin[m],p_local_obj_xmax[m],p_local_obj_ymin[m],"
    "p_local_obj_ymax[m],p_local_obj_zmin[m],p_local_obj_zmax[m]\n";

// Two objects: a table at (1, 2, 0) turned 90 deg about z, a box at the origin unturned.
void WriteObjects(const TempDir& dir,
                  const std::string& poses =
                      "7,-1,1,2,0,0.7071067812,0,0,0.7071067812\n"
                      "3,-1,0,0,0,1,0,0,0\n",
                  const std::string& boxes =
                      "7,-1,-1,1,-0.5,0.5,0,0.8\n"
                      "3,-1,-0.1,0.1,-0.1,0.1,-0.1,0.1\n") {
  WriteFileAtomically(dir.File("scene_objects.csv"), kPoseHeader + poses);
  WriteFileAtomically(dir.File("3d_bounding_box.csv"), kBoxHeader + boxes);
}

TEST_CASE("ReadEntities: ADT-format boxes in the world, with their classes, by uid", "[aria]") {
  TempDir dir;
  WriteObjects(dir);
  WriteFileAtomically(dir.File("object_instances_to_classes.json"), R"({"7": "table"})");
  const std::vector<Entity> entities = ReadEntities(dir.path(), 100);
  REQUIRE(entities.size() == 2);
  CHECK(entities[0].uid == 3);
  CHECK(entities[0].class_name.empty());
  CHECK(entities[1].uid == 7);
  CHECK(entities[1].class_name == "table");
  // Turned 90 deg about z, the table's local x (2 m long) runs along world y: by hand, its world
  // box is x in [0.5, 1.5], y in [1, 3], z in [0, 0.8].
  Eigen::AlignedBox3d world;
  for (const Eigen::Vector3d& corner : entities[1].WorldCorners()) world.extend(corner);
  CHECK(world.min().isApprox(Eigen::Vector3d(0.5, 1, 0), 1e-6));
  CHECK(world.max().isApprox(Eigen::Vector3d(1.5, 3, 0.8), 1e-6));
  CHECK(CountByClass(entities) == std::map<std::string, int>{{"", 1}, {"table", 1}});
}

TEST_CASE("ReadEntities: a scene without object files has none", "[aria]") {
  TempDir dir;
  CHECK(ReadEntities(dir.path(), 100).empty());
}

TEST_CASE("ReadEntities: bad boxes are refused naming the file, line and field", "[aria]") {
  struct Case {
    std::string poses, boxes, file, message;
  };
  const std::string pose = "7,-1,1,2,0,1,0,0,0\n", box = "7,-1,-1,1,-0.5,0.5,0,0.8\n";
  const std::vector<Case> cases = {
      {"7,5000,1,2,0,1,0,0,0\n", box, "scene_objects.csv:2", "dynamic"},
      {pose, "7,-1,1,1,-0.5,0.5,0,0.8\n", "3d_bounding_box.csv:2", "zero or negative"},
      {pose, "7,-1,-1,1,0.5,-0.5,0,0.8\n", "3d_bounding_box.csv:2", "zero or negative"},
      {"7,-1,nan,2,0,1,0,0,0\n", box, "scene_objects.csv:2", "finite"},
      {"7,-1,1,2,0,1,1,0,0\n", box, "scene_objects.csv:2", "not unit"},
      {"7,-1,1000,2,0,1,0,0,0\n", box, "scene_objects.csv:2", "world bound"},
      {"9,-1,1,2,0,1,0,0,0\n", box, "scene_objects.csv:2", "no box"},
      {pose, box + "8,-1,-1,1,-1,1,-1,1\n", "3d_bounding_box.csv:3", "no pose"},
      {pose + pose, box, "scene_objects.csv:3", "second pose"},
      {pose, box + box, "3d_bounding_box.csv:3", "second box"},
  };
  for (const Case& c : cases) {
    INFO(c.poses << c.boxes);
    TempDir dir;
    WriteObjects(dir, c.poses, c.boxes);
    try {
      ReadEntities(dir.path(), 100);
      FAIL("accepted");
    } catch (const ParseError& error) {
      CHECK_THAT(error.what(), Catch::Contains(c.file) && Catch::Contains(c.message));
    }
  }
  TempDir alone;
  WriteFileAtomically(alone.File("3d_bounding_box.csv"), kBoxHeader + box);
  CHECK_THROWS_WITH(ReadEntities(alone.path(), 100), Catch::Contains("scene_objects.csv"));
}

TEST_CASE("ParseEntityBox: a user's upright box, turned by yaw", "[aria]") {
  const Entity box = ParseEntityBox("1,2,0.5,2,1,1,90,machine", -1, "--focus", 100);
  CHECK(box.uid == -1);
  CHECK(box.class_name == "machine");
  // 2 m along its own x, turned 90 deg: by hand, x in [0.5, 1.5], y in [1, 3], z in [0, 1].
  Eigen::AlignedBox3d world;
  for (const Eigen::Vector3d& corner : box.WorldCorners()) world.extend(corner);
  CHECK(world.min().isApprox(Eigen::Vector3d(0.5, 1, 0), 1e-9));
  CHECK(world.max().isApprox(Eigen::Vector3d(1.5, 3, 1), 1e-9));
  CHECK(ParseEntityBox("0,0,0,1,1,1", -2, "--focus", 100).class_name.empty());
  const std::vector<std::pair<std::string, std::string>> bad = {{"0,0,0,1,1", "expected cx,cy,cz"},
                                                                {"0,0,x,1,1,1", "cz"},
                                                                {"0,0,0,1,0,1", "size"},
                                                                {"0,0,0,1,1,1,nan", "yaw_deg"},
                                                                {"500,0,0,1,1,1", "world bound"}};
  for (const auto& [text, field] : bad) {
    CHECK_THROWS_WITH(ParseEntityBox(text, -1, "--focus", 100),
                      Catch::Contains("--focus") && Catch::Contains(field));
  }
}

TEST_CASE("ReadEntityBoxesYaml: boxes from a file, errors name the line and field", "[aria]") {
  TempDir dir;
  WriteFileAtomically(dir.File("boxes.yaml"),
                      "entities:\n"
                      "  - centre: [1, 2, 0.5]\n"
                      "    size: [2, 1, 1]\n"
                      "    yaw_deg: 90\n"
                      "    class: machine\n"
                      "  - centre: [0, 0, 1]\n"
                      "    size: [0.5, 0.5, 0.5]\n");
  const std::vector<Entity> boxes = ReadEntityBoxesYaml(dir.File("boxes.yaml"), 100);
  REQUIRE(boxes.size() == 2);
  CHECK(boxes[0].uid == -1);
  CHECK(boxes[1].uid == -2);
  CHECK(boxes[0].T_world_object.ToQt() ==
        ParseEntityBox("1,2,0.5,2,1,1,90,machine", -1, "", 100).T_world_object.ToQt());
  WriteFileAtomically(dir.File("bad.yaml"),
                      "entities:\n"
                      "  - centre: [1, 2, 0.5]\n"
                      "    size: [2, 1, 1]\n"
                      "  - centre: [0, 0, 1]\n"
                      "    size: [0.5, -1, 0.5]\n");
  CHECK_THROWS_WITH(ReadEntityBoxesYaml(dir.File("bad.yaml"), 100),
                    Catch::Contains("bad.yaml:4") && Catch::Contains("entities[1].size"));
  WriteFileAtomically(dir.File("typo.yaml"),
                      "entities:\n  - centre: [1, 2, 0.5]\n    sise: [1, 1, 1]\n");
  CHECK_THROWS_WITH(ReadEntityBoxesYaml(dir.File("typo.yaml"), 100), Catch::Contains("size"));
  WriteFileAtomically(dir.File("list.yaml"), "- 1\n");
  CHECK_THROWS_WITH(ReadEntityBoxesYaml(dir.File("list.yaml"), 100),
                    Catch::Contains("list.yaml") && Catch::Contains("entities"));
}

}  // namespace
}  // namespace nbv::aria
