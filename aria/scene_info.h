// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include "aria/scene.h"
#include "aria/snippets.h"

namespace nbv::aria {

// The JSON object `nbv_scene info` prints: scene id, layout, trajectory rows, duration, rate,
// points, observations, snippets, point source, calibration source and cameras, the mesh's
// vertices/faces (read from scene.mesh_path when set) and all warnings.
std::string SceneInfoJson(const AriaScene& scene, const Snippetizer& snippetizer);

// Writes a snippet's P_t as a binary PLY point cloud with per-point inv_dist_std, dist_std and
// num_observations, atomically.
void WriteSnippetPly(const Snippet& snippet, const std::string& path);

}  // namespace nbv::aria
