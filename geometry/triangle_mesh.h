// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace nbv::geometry {

// An indexed triangle mesh in metres, in the frame its producer states (the GT scene mesh is in
// the Aria world frame). Float vertices as in the source PLY files; uint32 faces index vertices.
struct TriangleMesh {
  using Face = std::array<uint32_t, 3>;

  std::vector<Eigen::Vector3f> vertices;
  std::vector<Face> faces;

  size_t num_vertices() const { return vertices.size(); }
  size_t num_faces() const { return faces.size(); }

  // Axis-aligned bounds of the vertices (empty box for an empty mesh).
  Eigen::AlignedBox3f Bounds() const;
  // Throws CheckError if a face indexes a missing vertex.
  void CheckIndices() const;
  // Area of one face in m^2.
  double FaceArea(size_t face) const;
};

// A face is degenerate when two of its indices coincide or its area is exactly zero.
bool IsDegenerate(const TriangleMesh& mesh, const TriangleMesh::Face& face);

// SHA-256 (hex) of the mesh's content: its vertex array (float32 x, y, z) and face array (uint32),
// as little-endian bytes. The identity of a mesh, the same whether it was read from a file or
// received over DDS; labels record the one they were computed on.
std::string ContentSha256(const TriangleMesh& mesh);

}  // namespace nbv::geometry
