// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "geometry/triangle_mesh.h"

namespace nbv::oracle {

// A mesh cropped to a box, with the map from the source's faces to the crop's.
struct CroppedMesh {
  static constexpr int32_t kNotInCrop = -1;
  geometry::TriangleMesh mesh;             // only the kept faces, vertices reindexed
  std::vector<int32_t> crop_face_of_face;  // per source face: its index in `mesh`, or kNotInCrop
};

// Keeps the faces with any vertex inside `box` (inclusive), as the original's _crop_mesh_to_aabb.
// The result may be empty; the caller decides what an empty crop means.
CroppedMesh CropMesh(const geometry::TriangleMesh& mesh, const Eigen::AlignedBox3d& box);

}  // namespace nbv::oracle
