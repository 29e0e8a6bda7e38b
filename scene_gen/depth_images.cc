// SPDX-License-Identifier: Apache-2.0
#include "scene_gen/depth_images.h"

#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "util/atomic_file.h"
#include "util/errors.h"
#include "util/parallel.h"

namespace nbv::scene_gen {

void WriteDepthImages(const std::string& directory,
                      const geometry::MeshRaycaster& raycaster,
                      const geometry::CameraCalibration& camera,
                      const std::vector<DeviceFrame>& frames,
                      int num_threads) {
  const geometry::CameraModel& model = camera.model;
  // Unit rays of the valid pixels in the camera frame, computed once.
  std::vector<int> pixel_of_ray;
  std::vector<Eigen::Vector3d> rays_camera;
  for (int v = 0; v < model.height(); ++v) {
    for (int u = 0; u < model.width(); ++u) {
      if (!model.IsPixelValid(Eigen::Vector2d(u, v))) continue;
      pixel_of_ray.push_back(v * model.width() + u);
      rays_camera.push_back(model.Unproject(Eigen::Vector2d(u, v)).normalized());
    }
  }
  auto render = [&](size_t f) {
    const geometry::Rigid3d T_world_camera = frames[f].T_world_device * camera.T_device_camera;
    std::vector<Eigen::Vector3f> directions(rays_camera.size());
    for (size_t i = 0; i < rays_camera.size(); ++i)
      directions[i] = (T_world_camera.rotation * rays_camera[i]).cast<float>();
    std::vector<geometry::MeshRaycaster::Hit> hits(directions.size());
    raycaster.IntersectFromOrigin(T_world_camera.translation.cast<float>(),
                                  directions.data(),
                                  directions.size(),
                                  0.0f,
                                  65.535f,
                                  hits.data());
    cv::Mat depth(model.height(), model.width(), CV_16UC1, cv::Scalar(0));
    for (size_t i = 0; i < hits.size(); ++i) {
      if (!std::isfinite(hits[i].distance)) continue;
      depth.at<uint16_t>(pixel_of_ray[i] / model.width(), pixel_of_ray[i] % model.width()) =
          static_cast<uint16_t>(std::lround(hits[i].distance * 1000.0f));
    }
    char name[32];
    std::snprintf(name, sizeof(name), "/depth%07zu.png", f);
    std::vector<unsigned char> png;
    if (!cv::imencode(".png", depth, png))
      throw SystemError("cannot encode PNG for " + directory + name);
    WriteFileAtomically(directory + name, std::string(png.begin(), png.end()));
  };
  ParallelFor(frames.size(), num_threads, render);
}

}  // namespace nbv::scene_gen
