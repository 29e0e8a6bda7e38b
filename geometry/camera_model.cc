// SPDX-License-Identifier: Apache-2.0
#include "geometry/camera_model.h"

#include <cmath>

#include "util/check.h"
#include "util/errors.h"

namespace nbv::geometry {
namespace {

constexpr int kNumRadial = 6;
constexpr int kRadialIndex = 3;      // k0
constexpr int kTangentialIndex = 9;  // p0
constexpr int kThinPrismIndex = 11;  // s0

// Distortion of a normalised fisheye point (xr, yr): tangential and thin-prism terms.
Eigen::Vector2d Distort(const std::array<double, 15>& p, double xr, double yr) {
  const double p0 = p[kTangentialIndex], p1 = p[kTangentialIndex + 1];
  const double s0 = p[kThinPrismIndex], s1 = p[kThinPrismIndex + 1];
  const double s2 = p[kThinPrismIndex + 2], s3 = p[kThinPrismIndex + 3];
  const double rd2 = xr * xr + yr * yr;
  const double rd4 = rd2 * rd2;
  return Eigen::Vector2d(xr + (2 * xr * xr + rd2) * p0 + 2 * xr * yr * p1 + s0 * rd2 + s1 * rd4,
                         yr + (2 * yr * yr + rd2) * p1 + 2 * xr * yr * p0 + s2 * rd2 + s3 * rd4);
}

// theta_d = theta (1 + k0 theta^2 + ... + k5 theta^12).
double RadialDistort(const std::array<double, 15>& p, double theta) {
  const double theta2 = theta * theta;
  double power = theta2;
  double factor = 1.0;
  for (int i = 0; i < kNumRadial; ++i) {
    factor += p[kRadialIndex + i] * power;
    power *= theta2;
  }
  return theta * factor;
}

}  // namespace

const EnumNames<CameraModelType>& CameraModelTypeNames() {
  static const EnumNames<CameraModelType> kNames(
      "camera model",
      {{CameraModelType::kPinhole, "pinhole"}, {CameraModelType::kFisheye624, "fisheye624"}});
  return kNames;
}

std::string ToString(CameraModelType type) { return CameraModelTypeNames().Name(type); }

CameraModelType CameraModelTypeFromString(const std::string& name) {
  return CameraModelTypeNames().Parse(name);
}

CameraModel CameraModel::Pinhole(
    double fx, double fy, double cx, double cy, int width, int height) {
  NBV_CHECK(fx > 0 && fy > 0) << "focal lengths must be positive";
  NBV_CHECK(width > 0 && height > 0) << "image size must be positive";
  CameraModel model;
  model.type_ = CameraModelType::kPinhole;
  model.params_ = {fx, fy, cx, cy};
  model.width_ = width;
  model.height_ = height;
  return model;
}

CameraModel CameraModel::FromParams(CameraModelType type,
                                    const std::vector<double>& params,
                                    int width,
                                    int height,
                                    double valid_radius_px,
                                    double max_solid_angle_rad) {
  const size_t expected = type == CameraModelType::kPinhole ? 4 : kFisheye624NumParams;
  if (params.size() != expected) {
    throw ConfigError(ToString(type) + " camera with " + std::to_string(params.size()) +
                      " params, expected " + std::to_string(expected));
  }
  if (type == CameraModelType::kPinhole)
    return Pinhole(params[0], params[1], params[2], params[3], width, height);
  std::array<double, kFisheye624NumParams> values;
  std::copy(params.begin(), params.end(), values.begin());
  return Fisheye624(values, width, height, valid_radius_px, max_solid_angle_rad);
}

CameraModel CameraModel::Fisheye624(const std::array<double, kFisheye624NumParams>& params,
                                    int width,
                                    int height,
                                    double valid_radius_px,
                                    double max_solid_angle_rad) {
  NBV_CHECK(params[0] > 0) << "focal length must be positive";
  NBV_CHECK(width > 0 && height > 0) << "image size must be positive";
  NBV_CHECK(max_solid_angle_rad > 0 && max_solid_angle_rad < M_PI / 2)
      << "max_solid_angle_rad must be in (0, pi/2)";
  CameraModel model;
  model.type_ = CameraModelType::kFisheye624;
  model.params_ = params;
  model.width_ = width;
  model.height_ = height;
  model.valid_radius_px_ = valid_radius_px;
  model.max_solid_angle_rad_ = max_solid_angle_rad;
  return model;
}

Eigen::Vector2d CameraModel::ProjectUnchecked(const Eigen::Vector3d& p_cam) const {
  if (type_ == CameraModelType::kPinhole) {
    return Eigen::Vector2d(params_[0] * p_cam.x() / p_cam.z() + params_[2],
                           params_[1] * p_cam.y() / p_cam.z() + params_[3]);
  }
  const double radius_xy = std::sqrt(p_cam.x() * p_cam.x() + p_cam.y() * p_cam.y());
  return ProjectFisheye(p_cam, radius_xy, std::atan2(radius_xy, p_cam.z()));
}

Eigen::Vector2d CameraModel::ProjectFisheye(const Eigen::Vector3d& p_cam,
                                            double radius_xy,
                                            double theta) const {
  // theta_d / r -> 1 as r -> 0 (the paraxial limit), i.e. (xr, yr) = (x/z, y/z).
  const double scale =
      radius_xy < 1e-12 ? 1.0 / p_cam.z() : RadialDistort(params_, theta) / radius_xy;
  const Eigen::Vector2d distorted = Distort(params_, scale * p_cam.x(), scale * p_cam.y());
  return Eigen::Vector2d(params_[0] * distorted.x() + params_[1],
                         params_[0] * distorted.y() + params_[2]);
}

bool CameraModel::IsPixelValid(const Eigen::Vector2d& uv) const {
  if (!(uv.x() >= -0.5 && uv.x() < width_ - 0.5 && uv.y() >= -0.5 && uv.y() < height_ - 0.5)) {
    return false;
  }
  if (type_ == CameraModelType::kFisheye624 && valid_radius_px_ > 0) {
    const Eigen::Vector2d offset = uv - Eigen::Vector2d(params_[1], params_[2]);
    if (offset.squaredNorm() > valid_radius_px_ * valid_radius_px_) return false;
  }
  return true;
}

bool CameraModel::ProjectWithinAngle(const Eigen::Vector3d& p_cam, Eigen::Vector2d* uv) const {
  if (type_ == CameraModelType::kPinhole) {
    if (!(p_cam.z() > 0)) return false;
    *uv = ProjectUnchecked(p_cam);
    return true;
  }
  const double radius_xy = std::sqrt(p_cam.x() * p_cam.x() + p_cam.y() * p_cam.y());
  const double theta = std::atan2(radius_xy, p_cam.z());
  if (!(theta <= max_solid_angle_rad_)) return false;
  *uv = ProjectFisheye(p_cam, radius_xy, theta);
  return true;
}

std::optional<Eigen::Vector2d> CameraModel::Project(const Eigen::Vector3d& p_cam) const {
  Eigen::Vector2d uv;
  if (!p_cam.allFinite() || !ProjectWithinAngle(p_cam, &uv) || !IsPixelValid(uv))
    return std::nullopt;
  return uv;
}

Eigen::Vector3d CameraModel::Unproject(const Eigen::Vector2d& uv) const {
  if (type_ == CameraModelType::kPinhole) {
    return Eigen::Vector3d(
        (uv.x() - params_[2]) / params_[0], (uv.y() - params_[3]) / params_[1], 1.0);
  }
  const double f = params_[0];
  const Eigen::Vector2d target((uv.x() - params_[1]) / f, (uv.y() - params_[2]) / f);
  // Invert the tangential / thin-prism distortion by Newton's method.
  Eigen::Vector2d xr = target;
  const double p0 = params_[kTangentialIndex], p1 = params_[kTangentialIndex + 1];
  const double s0 = params_[kThinPrismIndex], s1 = params_[kThinPrismIndex + 1];
  const double s2 = params_[kThinPrismIndex + 2], s3 = params_[kThinPrismIndex + 3];
  for (int iteration = 0; iteration < 50; ++iteration) {
    const Eigen::Vector2d residual = target - Distort(params_, xr.x(), xr.y());
    const double rd2 = xr.squaredNorm();
    Eigen::Matrix2d jacobian;
    jacobian(0, 0) = 1 + 6 * xr.x() * p0 + 2 * xr.y() * p1 + xr.x() * 2 * (s0 + 2 * s1 * rd2);
    jacobian(0, 1) = 2 * (xr.x() * p1 + xr.y() * p0) + xr.y() * 2 * (s0 + 2 * s1 * rd2);
    jacobian(1, 0) = 2 * (xr.x() * p1 + xr.y() * p0) + xr.x() * 2 * (s2 + 2 * s3 * rd2);
    jacobian(1, 1) = 1 + 6 * xr.y() * p1 + 2 * xr.x() * p0 + xr.y() * 2 * (s2 + 2 * s3 * rd2);
    const Eigen::Vector2d step = jacobian.inverse() * residual;
    xr += step;
    if (step.norm() < 1e-12) break;
  }
  const double rho = xr.norm();
  if (rho == 0.0) return Eigen::Vector3d(0, 0, 1);
  // Invert theta_d(theta) = rho by Newton's method from theta = rho.
  double theta = rho;
  for (int iteration = 0; iteration < 50; ++iteration) {
    const double theta2 = theta * theta;
    double power = theta2;
    double derivative = 1.0;
    for (int i = 0; i < kNumRadial; ++i) {
      derivative += (2 * i + 3) * params_[kRadialIndex + i] * power;
      power *= theta2;
    }
    const double step = (rho - RadialDistort(params_, theta)) / derivative;
    theta += step;
    if (std::abs(theta) >= M_PI / 2) theta = 0.999 * M_PI / 2 * (theta > 0 ? 1 : -1);
    if (std::abs(step) < 1e-14) break;
  }
  const double scale = std::tan(theta) / rho;
  return Eigen::Vector3d(scale * xr.x(), scale * xr.y(), 1.0);
}

CameraModel CameraModel::Rescale(double scale) const {
  NBV_CHECK_GT(scale, 0.0);
  CameraModel scaled = *this;
  auto scale_centre = [scale](double c) { return scale * (c + 0.5) - 0.5; };
  if (type_ == CameraModelType::kPinhole) {
    scaled.params_[0] *= scale;
    scaled.params_[1] *= scale;
    scaled.params_[2] = scale_centre(params_[2]);
    scaled.params_[3] = scale_centre(params_[3]);
  } else {
    scaled.params_[0] *= scale;
    scaled.params_[1] = scale_centre(params_[1]);
    scaled.params_[2] = scale_centre(params_[2]);
    scaled.valid_radius_px_ *= scale;
  }
  // A small epsilon so that e.g. 240 * 0.5 stays 120 despite rounding of the scale.
  scaled.width_ = static_cast<int>(std::floor(width_ * scale + 1e-9));
  scaled.height_ = static_cast<int>(std::floor(height_ * scale + 1e-9));
  NBV_CHECK(scaled.width_ > 0 && scaled.height_ > 0)
      << "rescale by " << scale << " gives no pixels";
  return scaled;
}

CameraModel CameraModel::RotateCw90() const {
  CameraModel rotated = *this;
  rotated.width_ = height_;
  rotated.height_ = width_;
  const double h = height_;
  if (type_ == CameraModelType::kPinhole) {
    rotated.params_ = {params_[1], params_[0], h - 1 - params_[3], params_[2]};
  } else {
    const auto& p = params_;
    rotated.params_ = {p[0],
                       h - 1 - p[2],
                       p[1],
                       p[3],
                       p[4],
                       p[5],
                       p[6],
                       p[7],
                       p[8],
                       -p[10],
                       p[9],
                       -p[13],
                       -p[14],
                       p[11],
                       p[12]};
  }
  return rotated;
}

CameraModel CameraModel::ToPinholeDroppingDistortion() const {
  return Pinhole(fx(), fy(), cx(), cy(), width_, height_);
}

CameraCalibration CameraCalibration::RotateCw90() const {
  CameraCalibration rotated = *this;
  rotated.model = model.RotateCw90();
  rotated.T_device_camera =
      T_device_camera * Rigid3d(RotationZ(-M_PI / 2.0), Eigen::Vector3d::Zero());
  return rotated;
}

}  // namespace nbv::geometry
