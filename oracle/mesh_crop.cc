// SPDX-License-Identifier: Apache-2.0
#include "oracle/mesh_crop.h"

namespace nbv::oracle {
namespace {

// Keeps the faces whose vertices, mapped by `to_box_frame`, have a bounding box that meets `box`.
template <typename ToBoxFrame>
CroppedMesh CropFaces(const geometry::TriangleMesh& mesh,
                      const Eigen::AlignedBox3d& box,
                      const ToBoxFrame& to_box_frame) {
  CroppedMesh crop;
  crop.crop_face_of_face.assign(mesh.num_faces(), CroppedMesh::kNotInCrop);
  std::vector<int32_t> new_index(mesh.num_vertices(), -1);
  for (size_t f = 0; f < mesh.num_faces(); ++f) {
    const geometry::TriangleMesh::Face& face = mesh.faces[f];
    Eigen::AlignedBox3d face_box;
    for (const uint32_t v : face) face_box.extend(to_box_frame(mesh.vertices[v].cast<double>()));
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

}  // namespace

CroppedMesh CropMesh(const geometry::TriangleMesh& mesh, const Eigen::AlignedBox3d& box) {
  return CropFaces(mesh, box, [](const Eigen::Vector3d& p) { return p; });
}

CroppedMesh CropMesh(const geometry::TriangleMesh& mesh,
                     const geometry::Rigid3d& T_world_box,
                     const Eigen::AlignedBox3d& box_in_box) {
  const geometry::Rigid3d T_box_world = T_world_box.Inverse();
  return CropFaces(
      mesh, box_in_box, [&T_box_world](const Eigen::Vector3d& p) { return T_box_world * p; });
}

}  // namespace nbv::oracle
