// SPDX-License-Identifier: Apache-2.0
#include "oracle/mesh_crop.h"

namespace nbv::oracle {

CroppedMesh CropMesh(const geometry::TriangleMesh& mesh, const Eigen::AlignedBox3d& box) {
  CroppedMesh crop;
  crop.crop_face_of_face.assign(mesh.num_faces(), CroppedMesh::kNotInCrop);
  std::vector<int32_t> new_index(mesh.num_vertices(), -1);
  for (size_t f = 0; f < mesh.num_faces(); ++f) {
    const geometry::TriangleMesh::Face& face = mesh.faces[f];
    Eigen::AlignedBox3d face_box;
    for (const uint32_t v : face) face_box.extend(mesh.vertices[v].cast<double>());
    if (!face_box.intersects(box)) continue;
    geometry::TriangleMesh::Face kept;
    for (int k = 0; k < 3; ++k) {
      if (new_index[face[k]] < 0) {
        new_index[face[k]] = static_cast<int32_t>(crop.mesh.vertices.size());
        crop.mesh.vertices.push_back(mesh.vertices[face[k]]);
      }
      kept[k] = static_cast<uint32_t>(new_index[face[k]]);
    }
    crop.crop_face_of_face[f] = static_cast<int32_t>(crop.mesh.faces.size());
    crop.mesh.faces.push_back(kept);
  }
  return crop;
}

}  // namespace nbv::oracle
