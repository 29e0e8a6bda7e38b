// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include "aria/entities.h"
#include "aria/scene.h"
#include "aria/snippetizer.h"
#include "geometry/ply_io.h"

namespace nbv::aria {

// The JSON object `nbv_scene info` prints: scene id, layout, trajectory rows, duration, rate,
// points, observations, snippets, point source, calibration source and cameras, the mesh's
// vertices/faces (read from scene.mesh_path when set), the semi-dense statistics, the entities
// (ReadEntities: their count, and how many of each class) and all warnings.
std::string SceneInfoJson(const AriaScene& scene,
                          const Snippetizer& snippetizer,
                          const std::vector<Entity>& entities);

// P_t's per-point fields as point cloud attributes: inv_dist_std, dist_std, num_observations (for
// geometry::WritePointCloud, PLY or PCD).
std::vector<geometry::PointAttribute> SnippetPointAttributes(const Snippet& snippet);

}  // namespace nbv::aria
