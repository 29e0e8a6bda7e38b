// SPDX-License-Identifier: Apache-2.0
#include "viz/top_view.h"

#include <algorithm>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "util/atomic_file.h"
#include "util/errors.h"
#include "viz/png.h"

namespace nbv::viz {

struct TopView::Impl {
  cv::Mat image;
  Eigen::Vector2d origin;  // world XY of pixel (0, 0)'s corner (top-left = min x, max y)
  double scale = 1;

  cv::Point ToPixel(double x, double y) const {
    return cv::Point(static_cast<int>(std::lround((x - origin.x()) * scale)),
                     static_cast<int>(std::lround((origin.y() - y) * scale)));
  }
};

namespace {
cv::Scalar Bgr(Color c) { return cv::Scalar(c.b, c.g, c.r); }
}  // namespace

TopView::TopView(const Eigen::AlignedBox2d& bounds, double pixels_per_m)
    : impl_(std::make_unique<Impl>()) {
  constexpr double kMargin = 0.3;
  impl_->scale = pixels_per_m;
  impl_->origin = Eigen::Vector2d(bounds.min().x() - kMargin, bounds.max().y() + kMargin);
  const int width =
      std::max(1, static_cast<int>((bounds.sizes().x() + 2 * kMargin) * pixels_per_m));
  const int height =
      std::max(1, static_cast<int>((bounds.sizes().y() + 2 * kMargin) * pixels_per_m));
  impl_->image = cv::Mat(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
}

TopView::~TopView() = default;

void TopView::DrawMesh(const geometry::TriangleMesh& mesh) {
  if (mesh.num_faces() == 0) return;
  const Eigen::AlignedBox3f bounds = mesh.Bounds();
  const double z_range = std::max(1e-3f, bounds.sizes().z());
  // Draw low faces first so that tall structure (walls, furniture tops) stays visible.
  std::vector<std::pair<float, size_t>> order;
  order.reserve(mesh.num_faces());
  for (size_t f = 0; f < mesh.num_faces(); ++f) {
    float z = 0;
    for (uint32_t v : mesh.faces[f]) z = std::max(z, mesh.vertices[v].z());
    order.push_back({z, f});
  }
  std::sort(order.begin(), order.end());
  for (const auto& [z, f] : order) {
    if (z > bounds.max().z() - 0.05f) continue;  // the ceiling would hide everything
    cv::Point corners[3];
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3f& v = mesh.vertices[mesh.faces[f][k]];
      corners[k] = impl_->ToPixel(v.x(), v.y());
    }
    const int shade =
        static_cast<int>(235 - 170 * std::clamp((z - bounds.min().z()) / z_range, 0.0, 1.0));
    cv::fillConvexPoly(impl_->image, corners, 3, cv::Scalar(shade, shade, shade), cv::LINE_AA);
  }
}

void TopView::DrawPoints(const std::vector<Eigen::Vector3f>& points,
                         double z_min,
                         double z_max,
                         int radius_px) {
  for (const Eigen::Vector3f& p : points) {
    const double t = std::clamp((p.z() - z_min) / std::max(1e-6, z_max - z_min), 0.0, 1.0);
    const cv::Scalar color(255 * (1 - t), 80, 255 * t);
    cv::circle(impl_->image, impl_->ToPixel(p.x(), p.y()), radius_px, color, cv::FILLED);
  }
}

void TopView::DrawPath(const std::vector<Eigen::Vector3d>& positions,
                       Color color,
                       int thickness_px) {
  for (size_t i = 1; i < positions.size(); ++i) {
    cv::line(impl_->image,
             impl_->ToPixel(positions[i - 1].x(), positions[i - 1].y()),
             impl_->ToPixel(positions[i].x(), positions[i].y()),
             Bgr(color),
             thickness_px,
             cv::LINE_AA);
  }
}

void TopView::DrawCamera(const geometry::Rigid3d& T_world_camera, Color color, double arrow_m) {
  const Eigen::Vector3d& c = T_world_camera.translation;
  const Eigen::Vector3d tip = c + arrow_m * T_world_camera.RotationMatrix().col(2);
  cv::arrowedLine(impl_->image,
                  impl_->ToPixel(c.x(), c.y()),
                  impl_->ToPixel(tip.x(), tip.y()),
                  Bgr(color),
                  1,
                  cv::LINE_AA,
                  0,
                  0.25);
  cv::circle(impl_->image, impl_->ToPixel(c.x(), c.y()), 3, Bgr(color), cv::FILLED);
}

void TopView::DrawBox(const Eigen::AlignedBox2d& box, Color color, int thickness_px) {
  cv::rectangle(impl_->image,
                impl_->ToPixel(box.min().x(), box.max().y()),
                impl_->ToPixel(box.max().x(), box.min().y()),
                Bgr(color),
                thickness_px);
}

void TopView::DrawText(const std::string& text, int row, Color color) {
  cv::putText(impl_->image,
              text,
              cv::Point(8, 20 + 20 * row),
              cv::FONT_HERSHEY_SIMPLEX,
              0.5,
              cv::Scalar(color.b, color.g, color.r),
              1,
              cv::LINE_AA);
}

void TopView::Save(const std::string& path) const { WritePng(path, impl_->image); }

}  // namespace nbv::viz
