// SPDX-License-Identifier: Apache-2.0
#include "oracle/depth_renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "util/errors.h"
#include "util/options_check.h"
#include "util/parallel.h"

namespace nbv::oracle {

const EnumNames<CandidateCameraModel>& CandidateCameraModelNames() {
  static const EnumNames<CandidateCameraModel> kNames(
      "candidate camera model",
      {{CandidateCameraModel::kPinhole, "pinhole"},
       {CandidateCameraModel::kFisheye624, "fisheye624"}});
  return kNames;
}

std::string ToString(CandidateCameraModel model) { return CandidateCameraModelNames().Name(model); }

bool RenderOptions::Check(std::string* error) const {
  return OptionsCheck("RenderOptions", error)
      .Require(
          template_width_px >= 1, "template_width_px", "template_width_px >= 1", template_width_px)
      .Require(resolution_scale > 0 && resolution_scale <= 4,
               "resolution_scale",
               "0 < s <= 4",
               resolution_scale)
      .Require(z_near_m > 0 && z_far_m > z_near_m,
               "z_near_m, z_far_m",
               "0 < z_near_m < z_far_m",
               z_near_m,
               z_far_m)
      .Require(backprojection_stride >= 1,
               "backprojection_stride",
               "backprojection_stride >= 1",
               backprojection_stride)
      .ok();
}

geometry::CameraModel CandidateCamera(const geometry::CameraCalibration& rgb,
                                      const RenderOptions& options) {
  const geometry::CameraModel scaled =
      rgb.model.Rescale(static_cast<double>(options.template_width_px) / rgb.model.width())
          .Rescale(options.resolution_scale);
  return options.camera_model == CandidateCameraModel::kPinhole
             ? scaled.ToPinholeDroppingDistortion()
             : scaled;
}

double CandidateRender::hit_ratio() const {
  return camera_pixels > 0 ? static_cast<double>(valid_pixels) / camera_pixels : 0.0;
}

CameraRays RenderedRays(const geometry::CameraModel& camera) {
  CameraRays rays;
  for (int v = 0; v < camera.height(); ++v) {
    for (int u = 0; u < camera.width(); ++u) {
      const Eigen::Vector2d uv(u, v);
      if (!camera.IsPixelValid(uv)) continue;
      const Eigen::Vector3d ray = camera.Unproject(uv);
      if (!camera.Project(ray)) continue;
      rays.pixels.push_back(v * camera.width() + u);
      rays.directions.push_back(ray.normalized());
    }
  }
  return rays;
}

std::vector<CandidateRender> RenderCandidates(const geometry::MeshRaycaster& raycaster,
                                              const geometry::CameraModel& camera,
                                              const std::vector<geometry::Rigid3d>& T_world_cams,
                                              const RenderOptions& options,
                                              int num_threads) {
  std::string error;
  if (!options.Check(&error)) throw ConfigError(error);
  const int width = camera.width(), height = camera.height();
  const CameraRays camera_rays = RenderedRays(camera);  // computed once for all candidates
  const std::vector<Eigen::Vector3d>& rays = camera_rays.directions;
  const std::vector<int>& pixel_of_ray = camera_rays.pixels;
  std::vector<CandidateRender> renders(T_world_cams.size());
  auto render = [&](size_t c) {
    const geometry::Rigid3d& T_world_cam = T_world_cams[c];
    const Eigen::Vector3f origin = T_world_cam.translation.cast<float>();
    // A matrix rotates each ray with half the arithmetic of the quaternion.
    const Eigen::Matrix3d R_world_cam = T_world_cam.RotationMatrix();
    std::vector<Eigen::Vector3f> directions(rays.size());
    for (size_t i = 0; i < rays.size(); ++i) directions[i] = (R_world_cam * rays[i]).cast<float>();
    std::vector<geometry::MeshRaycaster::Hit> hits(rays.size());
    raycaster.IntersectFromOrigin(origin,
                                  directions.data(),
                                  directions.size(),
                                  0.0f,
                                  std::numeric_limits<float>::infinity(),
                                  hits.data());
    CandidateRender& out = renders[c];
    out.camera_pixels = static_cast<int>(rays.size());
    out.depth_m.assign(static_cast<size_t>(width) * height, 0.0f);
    // At most one point per ray: growing the vectors instead cost ~5 % of labeling (copies and
    // fresh pages of each doubling).
    out.points_world.reserve(rays.size());
    out.point_faces.reserve(rays.size());
    for (size_t i = 0; i < rays.size(); ++i) {
      geometry::MeshRaycaster::Hit hit = hits[i];
      if (options.cull_backfaces) {
        // Embree culls only at compile time: step past back faces along the ray instead.
        for (int step = 0; step < 16 && std::isfinite(hit.distance) &&
                           raycaster.FaceNormal(hit.face).dot(directions[i]) > 0;
             ++step) {
          const auto next =
              raycaster.Intersect(origin, directions[i], std::nextafter(hit.distance, 1e30f));
          hit = next ? *next
                     : geometry::MeshRaycaster::Hit{std::numeric_limits<float>::infinity(), 0};
        }
      }
      if (!std::isfinite(hit.distance)) continue;
      const double z = hit.distance * rays[i].z();
      if (!(z > options.z_near_m && z < options.z_far_m)) continue;
      const int pixel = pixel_of_ray[i];
      out.depth_m[pixel] = static_cast<float>(z);
      ++out.valid_pixels;
      const int u = pixel % width, v = pixel / width;
      if (u % options.backprojection_stride != 0 || v % options.backprojection_stride != 0)
        continue;
      out.points_world.push_back(origin + hit.distance * directions[i]);
      out.point_faces.push_back(hit.face);
    }
  };
  ParallelFor(T_world_cams.size(), num_threads, render);
  return renders;
}

}  // namespace nbv::oracle
