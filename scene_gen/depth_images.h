// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

#include "geometry/camera_model.h"
#include "geometry/mesh_raycaster.h"
#include "scene_gen/slam_simulator.h"

namespace nbv::scene_gen {

// Renders ASE-style depth maps of `camera` for every frame into directory/depth%07d.png: 16-bit
// PNG, millimetres along the pixel ray (not z-depth), 0 where nothing is hit or the pixel lies
// outside the camera's valid area. Frames are split over num_threads.
void WriteDepthImages(const std::string& directory,
                      const geometry::MeshRaycaster& raycaster,
                      const geometry::CameraCalibration& camera,
                      const std::vector<DeviceFrame>& frames,
                      int num_threads);

}  // namespace nbv::scene_gen
