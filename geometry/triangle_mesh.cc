// SPDX-License-Identifier: Apache-2.0
#include "geometry/triangle_mesh.h"

#include "util/check.h"
#include "util/sha256.h"

namespace nbv::geometry {

Eigen::AlignedBox3f TriangleMesh::Bounds() const {
  Eigen::AlignedBox3f box;
  for (const Eigen::Vector3f& vertex : vertices) box.extend(vertex);
  return box;
}

void TriangleMesh::CheckIndices() const {
  for (size_t f = 0; f < faces.size(); ++f) {
    for (uint32_t index : faces[f]) {
      NBV_CHECK_LT(index, vertices.size()) << "face " << f << " indexes a missing vertex";
    }
  }
}

double TriangleMesh::FaceArea(size_t face) const {
  const Eigen::Vector3d a = vertices[faces[face][0]].cast<double>();
  const Eigen::Vector3d b = vertices[faces[face][1]].cast<double>();
  const Eigen::Vector3d c = vertices[faces[face][2]].cast<double>();
  return 0.5 * (b - a).cross(c - a).norm();
}

bool IsDegenerate(const TriangleMesh& mesh, const TriangleMesh::Face& face) {
  if (face[0] == face[1] || face[1] == face[2] || face[0] == face[2]) return true;
  const Eigen::Vector3f& a = mesh.vertices[face[0]];
  const Eigen::Vector3f& b = mesh.vertices[face[1]];
  const Eigen::Vector3f& c = mesh.vertices[face[2]];
  return (b - a).cross(c - a).squaredNorm() == 0.0f;
}

std::string ContentSha256(const TriangleMesh& mesh) {
  Sha256 hash;
  hash.Update(mesh.vertices.data(), mesh.vertices.size() * sizeof(Eigen::Vector3f));
  hash.Update(mesh.faces.data(), mesh.faces.size() * sizeof(TriangleMesh::Face));
  return hash.HexDigest();
}

}  // namespace nbv::geometry
