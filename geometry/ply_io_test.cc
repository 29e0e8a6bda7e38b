// SPDX-License-Identifier: Apache-2.0
#include "geometry/ply_io.h"

#include <catch2/catch.hpp>
#include <cstring>

#include "tests/support/temp_dir.h"
#include "util/atomic_file.h"
#include "util/errors.h"

namespace nbv::geometry {
namespace {

using testing::TempDir;
using testing::WriteText;

TriangleMesh Tetrahedron() {
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1.5f}};
  mesh.faces = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  return mesh;
}

template <typename T>
void Put(std::string* out, T value, bool big_endian = false) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if (big_endian) std::reverse(bytes, bytes + sizeof(T));
  out->append(bytes, sizeof(T));
}

TEST_CASE("PLY: binary write/read round trip is exact and deterministic", "[geometry]") {
  TempDir dir;
  const TriangleMesh mesh = Tetrahedron();
  WritePly(dir.File("a.ply"), mesh);
  WritePly(dir.File("b.ply"), mesh);
  CHECK(ReadFile(dir.File("a.ply")) == ReadFile(dir.File("b.ply")));
  const TriangleMesh read = ReadPly(dir.File("a.ply"));
  CHECK(read.vertices == mesh.vertices);
  CHECK(read.faces == mesh.faces);
  CHECK(read.Bounds().max().z() == 1.5f);
}

TEST_CASE("PLY: ascii with double coords, vertex_index, quads and degenerate faces", "[geometry]") {
  TempDir dir;
  WriteText(dir.File("quad.ply"),
            "ply\r\nformat ascii 1.0\r\ncomment made by hand\r\n"
            "element vertex 5\r\nproperty double x\r\nproperty double y\r\nproperty double z\r\n"
            "property uchar red\r\n"
            "element face 3\r\nproperty list uchar int vertex_index\r\n"
            "element edge 1\r\nproperty int vertex1\r\nproperty int vertex2\r\nend_header\r\n"
            "0 0 0 255\n1 0 0 0\n1 1 0 0\n0 1 0 0\n0.5 0.5 0.25 9\n"
            "4 0 1 2 3\n3 0 0 4\n3 0 1 4\n"
            "0 1\n");
  PlyReadSummary summary;
  const TriangleMesh mesh = ReadPly(dir.File("quad.ply"), &summary);
  CHECK(mesh.num_vertices() == 5);
  CHECK(mesh.vertices[4].z() == 0.25f);
  REQUIRE(mesh.num_faces() == 3);  // quad -> 2, degenerate dropped, triangle kept
  CHECK(mesh.faces[0] == TriangleMesh::Face{0, 1, 2});
  CHECK(mesh.faces[1] == TriangleMesh::Face{0, 2, 3});
  CHECK(summary.polygons_triangulated == 1);
  CHECK(summary.degenerate_faces_dropped == 1);
}

TEST_CASE("PLY: binary big endian with uint indices and extra face properties", "[geometry]") {
  TempDir dir;
  std::string data =
      "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty uchar flags\nproperty list uchar uint "
      "vertex_indices\nend_header\n";
  for (float value : {0.f, 0.f, 0.f, 2.f, 0.f, 0.f, 0.f, 3.f, 0.f}) Put(&data, value, true);
  Put<uint8_t>(&data, 7);
  Put<uint8_t>(&data, 3);
  for (uint32_t index : {0u, 1u, 2u}) Put(&data, index, true);
  WriteText(dir.File("be.ply"), data);
  const TriangleMesh mesh = ReadPly(dir.File("be.ply"));
  CHECK(mesh.vertices[2].y() == 3.f);
  CHECK(mesh.faces == std::vector<TriangleMesh::Face>{{0, 1, 2}});
  CHECK(mesh.FaceArea(0) == Approx(3.0));
}

TEST_CASE("PLY: malformed files name the file and the problem", "[geometry]") {
  TempDir dir;
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float "
      "z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  WriteText(dir.File("range.ply"), header + "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  CHECK_THROWS_WITH(
      ReadPly(dir.File("range.ply")),
      Catch::Contains("range.ply") && Catch::Contains("face 0") && Catch::Contains("out of range"));
  WriteText(dir.File("short.ply"), header + "0 0 0\n1 0 0\n0 1 0\n3 0 1");
  CHECK_THROWS_WITH(ReadPly(dir.File("short.ply")), Catch::Contains("unexpected end of data"));
  // Counts bound the allocation: a header may not claim more than the data can hold ...
  WriteText(dir.File("huge.ply"),
            "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty float "
            "x\nproperty float y\nproperty float z\nend_header\n" +
                std::string(24, '\0'));
  CHECK_THROWS_WITH(ReadPly(dir.File("huge.ply")),
                    Catch::Contains("huge.ply") && Catch::Contains("element vertex") &&
                        Catch::Contains("hold at most 2"));
  // ... nor fewer than there are.
  WriteText(dir.File("more.ply"), header + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 1\n");
  CHECK_THROWS_WITH(ReadPly(dir.File("more.ply")), Catch::Contains("data after the last element"));
  WriteText(dir.File("magic.ply"), "plx\n");
  CHECK_THROWS_WITH(ReadPly(dir.File("magic.ply")), Catch::Contains("not a PLY file"));
  WriteText(dir.File("noend.ply"), "ply\nformat ascii 1.0\nelement vertex 0\n");
  CHECK_THROWS_WITH(ReadPly(dir.File("noend.ply")), Catch::Contains("end_header"));
  WriteText(dir.File("type.ply"),
            "ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n");
  CHECK_THROWS_WITH(ReadPly(dir.File("type.ply")),
                    Catch::Contains("type.ply:4") && Catch::Contains("quad"));
  WriteText(dir.File("noz.ply"),
            "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float "
            "y\nend_header\n0 0\n");
  CHECK_THROWS_WITH(ReadPly(dir.File("noz.ply")), Catch::Contains("missing property 'z'"));
  CHECK_THROWS_AS(ReadPly(dir.File("absent.ply")), ParseError);
  WriteText(dir.File("far.ply"), header + "0 0 0\n1e30 0 0\n0 1 0\n3 0 1 2\n");
  CHECK_THROWS_WITH(
      ReadPly(dir.File("far.ply")),
      Catch::Contains("far.ply") && Catch::Contains("vertex 1") && Catch::Contains("world bound"));
  // Found by the ply fuzzer: a list count too large for an integer was cast (undefined).
  WriteText(dir.File("count.ply"), header + "0 0 0\n1 0 0\n0 1 0\n5.5e115 0 1 2\n");
  CHECK_THROWS_WITH(
      ReadPly(dir.File("count.ply")),
      Catch::Contains("count.ply") && Catch::Contains("face") && Catch::Contains("list count"));
  WriteText(dir.File("fraction.ply"), header + "0 0 0\n1 0 0\n0 1 0\n2.5 0 1 2\n");
  CHECK_THROWS_WITH(ReadPly(dir.File("fraction.ply")), Catch::Contains("list count"));
  // Found by the ply fuzzer: a huge index was cast to an integer for the message (undefined).
  for (const char* index : {"1e300", "nan", "1.5", "-1"}) {
    WriteText(dir.File("index.ply"), header + "0 0 0\n1 0 0\n0 1 0\n3 0 " + index + " 2\n");
    CHECK_THROWS_WITH(
        ReadPly(dir.File("index.ply")),
        Catch::Contains("face 0") && Catch::Contains("out of range") && Catch::Contains("[0, 3)"));
  }
  WriteText(dir.File("room.ply"), header + "0 0 0\n0 0 12\n0 1 0\n3 0 1 2\n");
  CHECK(ReadPly(dir.File("room.ply")).num_faces() == 1);
  CHECK_THROWS_WITH(
      ReadPly(dir.File("room.ply"), nullptr, 10.0),
      Catch::Contains("vertex 1") && Catch::Contains("12 m is beyond the world bound of 10 m"));
}

TEST_CASE("PLY: point clouds with attributes read back as vertices", "[geometry]") {
  TempDir dir;
  const std::vector<Eigen::Vector3f> points = {{1, 2, 3}, {4, 5, 6}};
  WritePointCloudPly(dir.File("pts.ply"), points, {{"inv_dist_std", {0.1f, 0.2f}}});
  const TriangleMesh cloud = ReadPly(dir.File("pts.ply"));
  CHECK(cloud.vertices == points);
  CHECK(cloud.faces.empty());
}

}  // namespace
}  // namespace nbv::geometry
