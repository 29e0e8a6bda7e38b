// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "geometry/rigid3d.h"
#include "geometry/triangle_mesh.h"

namespace nbv::oracle {

// A mesh cropped to a box, with the map from the source's faces to the crop's.
struct CroppedMesh {
  static constexpr int32_t kNotInCrop = -1;
  geometry::TriangleMesh mesh;             // only the kept faces, vertices reindexed
  std::vector<int32_t> crop_face_of_face;  // per source face: its index in `mesh`, or kNotInCrop
};

// Keeps the faces whose bounding box intersects `box` (inclusive). The original keeps faces with
// any vertex inside the box, which drops faces larger than the box that cross it (typical of
// decimated walls and floors): points rendered on such a face then seem far from the mesh and the
// RRI can turn strongly negative. Every face with a vertex inside is kept here too, so the crop is
// a superset of the original's. The result may be empty; the caller decides what that means.
CroppedMesh CropMesh(const geometry::TriangleMesh& mesh, const Eigen::AlignedBox3d& box);

// The same for an oriented box (an entity's region): `box_in_box` is axis-aligned in the frame
// T_world_box, and a face is kept when the bounding box of its vertices in that frame meets it.
CroppedMesh CropMesh(const geometry::TriangleMesh& mesh,
                     const geometry::Rigid3d& T_world_box,
                     const Eigen::AlignedBox3d& box_in_box);

}  // namespace nbv::oracle
