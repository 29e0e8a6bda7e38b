// SPDX-License-Identifier: Apache-2.0
#include "oracle/mesh_preparation.h"

#include <catch2/catch.hpp>
#include <filesystem>

#include "geometry/ply_io.h"
#include "oracle/mesh_crop.h"
#include "tests/support/temp_dir.h"
#include "util/atomic_file.h"

namespace nbv::oracle {
namespace {

// A flat n x n grid of unit squares (2 n^2 faces) in the z = 0 plane.
geometry::TriangleMesh Grid(int n) {
  geometry::TriangleMesh mesh;
  for (int y = 0; y <= n; ++y) {
    for (int x = 0; x <= n; ++x) mesh.vertices.emplace_back(float(x), float(y), 0.0f);
  }
  auto at = [n](int x, int y) { return static_cast<uint32_t>(y * (n + 1) + x); };
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      mesh.faces.push_back({at(x, y), at(x + 1, y), at(x + 1, y + 1)});
      mesh.faces.push_back({at(x, y), at(x + 1, y + 1), at(x, y + 1)});
    }
  }
  return mesh;
}

TEST_CASE("DecimateMesh keeps about keep_ratio of the faces, deterministically", "[oracle]") {
  const geometry::TriangleMesh grid = Grid(20);  // 800 faces
  const geometry::TriangleMesh a = DecimateMesh(grid, 0.25);
  const geometry::TriangleMesh b = DecimateMesh(grid, 0.25);
  CHECK(a.num_faces() < grid.num_faces() / 2);
  CHECK(a.num_faces() > 0);
  CHECK(a.vertices == b.vertices);
  CHECK(a.faces == b.faces);
  // A plane stays a plane: decimation moves no vertex off it.
  for (const Eigen::Vector3f& v : a.vertices) CHECK(std::abs(v.z()) < 1e-5f);
  a.CheckIndices();
}

TEST_CASE("PrepareMesh caches the decimated mesh by content and options", "[oracle]") {
  testing::TempDir dir;
  MeshOptions options;
  options.keep_ratio = 0.25;
  options.cache_dir = dir.File("cache");
  const geometry::TriangleMesh grid = Grid(12);
  const PreparedMesh first = PrepareMesh(grid, options);
  CHECK_FALSE(first.from_cache);
  CHECK(first.source_faces == grid.num_faces());
  REQUIRE(std::filesystem::is_regular_file(first.cache_path));
  const PreparedMesh second = PrepareMesh(grid, options);
  CHECK(second.from_cache);
  CHECK(second.cache_path == first.cache_path);
  CHECK(second.mesh.faces == first.mesh.faces);
  // From a file: the same content gives the same cache entry.
  geometry::WritePly(dir.File("grid.ply"), grid);
  CHECK(PrepareMesh(dir.File("grid.ply"), options).cache_path == first.cache_path);
  // Other options or other content: another entry.
  options.keep_ratio = 0.5;
  CHECK(PrepareMesh(grid, options).cache_path != first.cache_path);
  options.keep_ratio = 0.25;
  geometry::TriangleMesh moved = grid;
  moved.vertices[0].z() = 0.5f;
  CHECK(PrepareMesh(moved, options).cache_path != first.cache_path);
  // A changed byte in a cache entry is caught on load: the entry is rebuilt, not used.
  {
    std::string bytes = ReadFile(first.cache_path);
    bytes[bytes.size() - 3] ^= 0x01;
    WriteFileAtomically(first.cache_path, bytes);
  }
  const PreparedMesh repaired = PrepareMesh(grid, options);
  CHECK(repaired.rejected_cache_entry);
  CHECK_FALSE(repaired.from_cache);
  CHECK(repaired.mesh.faces == first.mesh.faces);
  CHECK(repaired.mesh.vertices == first.mesh.vertices);
  CHECK(PrepareMesh(grid, options).from_cache);  // and trusted again once rebuilt
  // A mesh file without a usable face is refused up front, naming the file.
  geometry::TriangleMesh degenerate;
  degenerate.vertices = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  degenerate.faces = {{0, 1, 2}};  // collinear: dropped on read
  geometry::WritePly(dir.File("flat.ply"), degenerate);
  CHECK_THROWS_WITH(PrepareMesh(dir.File("flat.ply"), options),
                    Catch::Contains("flat.ply") && Catch::Contains("no usable face"));
  // Without decimation the mesh is used as it is, uncached.
  options.decimate = false;
  const PreparedMesh raw = PrepareMesh(grid, options);
  CHECK(raw.cache_path.empty());
  CHECK(raw.mesh.faces == grid.faces);
}

TEST_CASE("CropMesh keeps every face whose box meets the crop box, also faces larger than it",
          "[oracle]") {
  geometry::TriangleMesh mesh;
  // A large floor triangle with every vertex outside the box, crossing it; the original's
  // vertex rule drops it.
  mesh.vertices = {{-10, -10, 0}, {10, -10, 0}, {0, 10, 0}};
  // A small face inside, and one far away.
  mesh.vertices.insert(mesh.vertices.end(),
                       {{0.1f, 0.1f, 0.5f}, {0.2f, 0.1f, 0.5f}, {0.1f, 0.2f, 0.5f}});
  mesh.vertices.insert(mesh.vertices.end(), {{5, 5, 5}, {6, 5, 5}, {5, 6, 5}});
  mesh.faces = {{0, 1, 2}, {3, 4, 5}, {6, 7, 8}};
  const Eigen::AlignedBox3d box(Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(1, 1, 1));
  const CroppedMesh crop = CropMesh(mesh, box);
  REQUIRE(crop.mesh.num_faces() == 2);
  CHECK(crop.crop_face_of_face == std::vector<int32_t>{0, 1, CroppedMesh::kNotInCrop});
  CHECK(crop.mesh.num_vertices() == 6);  // reindexed: the far face's vertices are gone
  crop.mesh.CheckIndices();
  // A face touching the box on its boundary counts (inclusive).
  geometry::TriangleMesh touching;
  touching.vertices = {{1, 0, 0}, {2, 0, 0}, {2, 1, 0}};
  touching.faces = {{0, 1, 2}};
  CHECK(CropMesh(touching, box).mesh.num_faces() == 1);
  CHECK(CropMesh(geometry::TriangleMesh{}, box).mesh.num_faces() == 0);
}

}  // namespace
}  // namespace nbv::oracle
