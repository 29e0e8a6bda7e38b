// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include "aria/snippetizer.h"
#include "geometry/camera_model.h"
#include "geometry/point_cloud_io/point_cloud_io.h"
#include "geometry/triangle_mesh.h"
#include "oracle/oracle_labeler.h"

namespace nbv::oracle {

// Writes what an outside tool needs to recompute a snippet's labels (docs/oracle.md): P_t as
// points_<s>.ply (or .pcd), the cropped mesh as mesh_<s>.ply, the candidates as candidates_<s>.json
// (poses, intrinsics, conventions, labels) and, with depths, depth_<s>.npy (float32
// [candidates, height, width], metres along the optical axis, 0 = invalid). <s> is the
// zero-padded snippet index. `mesh` is the prepared mesh the labels were computed on.
void WriteSnippetDump(const std::string& directory,
                      const aria::Snippet& snippet,
                      const SnippetLabels& labels,
                      const geometry::TriangleMesh& mesh,
                      const geometry::CameraModel& camera,
                      bool with_depths,
                      geometry::PointCloudFormat cloud_format);

}  // namespace nbv::oracle
