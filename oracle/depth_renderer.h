// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "geometry/camera_model.h"
#include "geometry/mesh_raycaster.h"
#include "geometry/rigid3d.h"
#include "util/enum_names.h"

namespace nbv::oracle {

enum class CandidateCameraModel {
  kPinhole,     // the original's: RGB focal length and principal point, distortion dropped
  kFisheye624,  // the exact RGB fisheye at the same resolution
};
const EnumNames<CandidateCameraModel>& CandidateCameraModelNames();
std::string ToString(CandidateCameraModel model);

// Candidate depth rendering (paper VI-C, Table 3; original CandidateDepthRenderer).
struct RenderOptions {
  CandidateCameraModel camera_model = CandidateCameraModel::kPinhole;
  // The RGB calibration is first rescaled to this width (ATEK's 240 px RGB), then by
  // resolution_scale (0.5: 120 x 120).
  int template_width_px = 240;
  double resolution_scale = 0.5;
  double z_near_m = 1e-3;  // valid pixel: hit with z_near < z < z_far (z along the optical axis)
  double z_far_m = 20.0;
  // The original hard-codes culling off despite its config; off by default here too.
  bool cull_backfaces = false;
  int backprojection_stride = 1;  // keep every n-th valid pixel in each direction

  bool Check(std::string* error) const;
};

// The candidate camera (intrinsics) derived from the RGB calibration.
geometry::CameraModel CandidateCamera(const geometry::CameraCalibration& rgb,
                                      const RenderOptions& options);

// One candidate's render.
struct CandidateRender {
  std::vector<float> depth_m;  // width x height, row-major; z along the axis; 0 = invalid
  std::vector<Eigen::Vector3f>
      points_world;                   // backprojected valid pixels (with stride), row-major order
  std::vector<uint32_t> point_faces;  // the mesh face each point lies on
  int valid_pixels = 0;
  int camera_pixels = 0;     // pixels of the camera's valid area (inside its field of view)
  double hit_ratio() const;  // valid_pixels / camera_pixels
};

// The rays a candidate renders: one per pixel centre of the camera's valid area whose ray is
// within the field of view (so that every backprojected point projects back to its pixel), unit
// length in the camera frame, in row-major pixel order.
struct CameraRays {
  std::vector<Eigen::Vector3d> directions;
  std::vector<int> pixels;  // v * width + u of each ray
};
CameraRays RenderedRays(const geometry::CameraModel& camera);

// Renders every candidate by casting the camera's pixel-centre rays (packets of 16, candidates
// split over num_threads) and backprojects valid pixels with the same rays, so the points lie on
// the mesh. Identical output for any num_threads.
std::vector<CandidateRender> RenderCandidates(const geometry::MeshRaycaster& raycaster,
                                              const geometry::CameraModel& camera,
                                              const std::vector<geometry::Rigid3d>& T_world_cams,
                                              const RenderOptions& options,
                                              int num_threads);

}  // namespace nbv::oracle
