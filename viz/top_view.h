// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "geometry/rigid3d.h"
#include "geometry/triangle_mesh.h"

namespace nbv::viz {

// RGB colour, 0-255 per channel.
struct Color {
  unsigned char r = 0, g = 0, b = 0;
};

// A top-down (world XY, z up) picture of a scene, drawn in layers and written as PNG. Used by
// `nbv_scene topview` and the oracle's diagnostic figures. OpenCV stays inside top_view.cc.
class TopView {
 public:
  // A canvas covering `bounds` (world XY, m) at pixels_per_m, with a small margin.
  TopView(const Eigen::AlignedBox2d& bounds, double pixels_per_m);
  ~TopView();
  TopView(const TopView&) = delete;
  TopView& operator=(const TopView&) = delete;

  // Mesh faces shaded by height: floor light, tall structure dark (a plan view).
  void DrawMesh(const geometry::TriangleMesh& mesh);
  // Points coloured by height over [z_min, z_max] (blue low to red high).
  void DrawPoints(const std::vector<Eigen::Vector3f>& points,
                  double z_min,
                  double z_max,
                  int radius_px = 1);
  // A polyline of positions.
  void DrawPath(const std::vector<Eigen::Vector3d>& positions, Color color, int thickness_px = 2);
  // A camera as a dot plus an arrow along its optical axis projected to XY.
  void DrawCamera(const geometry::Rigid3d& T_world_camera, Color color, double arrow_m = 0.4);
  void DrawBox(const Eigen::AlignedBox2d& box, Color color, int thickness_px = 1);
  void DrawText(const std::string& text, int row, Color color = {});

  // Writes a PNG atomically; throws SystemError on failure.
  void Save(const std::string& path) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace nbv::viz
