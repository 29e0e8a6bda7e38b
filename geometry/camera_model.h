// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "geometry/rigid3d.h"
#include "util/enum_names.h"

namespace nbv::geometry {

enum class CameraModelType { kPinhole, kFisheye624 };
const EnumNames<CameraModelType>& CameraModelTypeNames();  // "pinhole", "fisheye624"
std::string ToString(CameraModelType type);
// Throws ConfigError for an unknown name ("pinhole", "fisheye624").
CameraModelType CameraModelTypeFromString(const std::string& name);

// The one camera model of the project, shared by rendering (a ray per pixel), backprojection
// and projection features, so that they cannot disagree on conventions.
//
// Frames and pixels: a point p_cam is in the camera frame (+Z along the optical axis, +X along
// image u, +Y along image v). Pixel (u, v) = (0, 0) is the centre of the top-left pixel; the
// image covers [-0.5, W-0.5) x [-0.5, H-0.5) (Aria's convention, aria_formats.md 4.7).
//
// Models:
//  - kPinhole: params = [fx, fy, cx, cy]; valid for z > 0.
//  - kFisheye624: params = [f, cu, cv, k0..k5, p0, p1, s0..s3] (15, Aria's
//    FisheyeRadTanThinPrism with one focal length); valid when the angle to the optical axis is at
//    most max_solid_angle_rad and the pixel lies within valid_radius_px of (cu, cv).
//
// Value type, cheap to copy, thread-safe for concurrent const use.
class CameraModel {
 public:
  static constexpr int kFisheye624NumParams = 15;

  static CameraModel Pinhole(double fx, double fy, double cx, double cy, int width, int height);
  // valid_radius_px <= 0 disables the radius check.
  static CameraModel Fisheye624(const std::array<double, kFisheye624NumParams>& params,
                                int width,
                                int height,
                                double valid_radius_px,
                                double max_solid_angle_rad);

  // Either model from its parameter list (4 or 15 values; valid_radius_px and max_solid_angle_rad
  // are the fisheye's). Throws ConfigError for a list of the wrong length.
  static CameraModel FromParams(CameraModelType type,
                                const std::vector<double>& params,
                                int width,
                                int height,
                                double valid_radius_px,
                                double max_solid_angle_rad);

  CameraModelType type() const { return type_; }
  int width() const { return width_; }
  int height() const { return height_; }
  // Model parameters in the order documented above (4 or 15 values).
  const std::array<double, kFisheye624NumParams>& params() const { return params_; }
  int num_params() const { return type_ == CameraModelType::kPinhole ? 4 : kFisheye624NumParams; }
  double valid_radius_px() const { return valid_radius_px_; }
  double max_solid_angle_rad() const { return max_solid_angle_rad_; }
  // Focal length(s) and principal point, for either model.
  double fx() const { return params_[0]; }
  double fy() const { return type_ == CameraModelType::kPinhole ? params_[1] : params_[0]; }
  double cx() const { return type_ == CameraModelType::kPinhole ? params_[2] : params_[1]; }
  double cy() const { return type_ == CameraModelType::kPinhole ? params_[3] : params_[2]; }

  // Pixel of a camera-frame point, or nullopt when the point is not visible (behind the
  // camera, beyond the solid angle, outside the image or the valid radius).
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p_cam) const;
  // The model's formula without any validity test (undefined for z = 0 with a pinhole).
  Eigen::Vector2d ProjectUnchecked(const Eigen::Vector3d& p_cam) const;
  // ProjectUnchecked for a point within the model's angle (pinhole: z > 0; fisheye: at most
  // max_solid_angle_rad off the optical axis), false otherwise; the pixel is not tested (Project is
  // this and IsPixelValid).
  bool ProjectWithinAngle(const Eigen::Vector3d& p_cam, Eigen::Vector2d* uv) const;
  // Whether a pixel lies in the image (and within the valid radius for fisheye).
  bool IsPixelValid(const Eigen::Vector2d& uv) const;
  // The ray through a pixel, scaled to z = 1 (not unit length). For a fisheye, the inverse of
  // ProjectUnchecked for angles below 90 deg (Newton iterations as projectaria_tools).
  Eigen::Vector3d Unproject(const Eigen::Vector2d& uv) const;

  // The same camera at image size scaled by s: f *= s, c' = s (c + 0.5) - 0.5, radius *= s,
  // size = floor(size * s). Distortion is unchanged.
  CameraModel Rescale(double scale) const;
  // The calibration of the image rotated 90 deg clockwise (projectaria_tools
  // rotateCameraCalibCW90Deg): W' = H, H' = W and a pixel (u, v) moves to (H-1-v, u). The camera
  // frame turns with it: pair it with T_device_camera * Rz(-90deg), see CameraCalibration.
  CameraModel RotateCw90() const;

  // A pinhole with this camera's focal length and principal point, distortion dropped (what the
  // original renders candidates with).
  CameraModel ToPinholeDroppingDistortion() const;

 private:
  CameraModel() = default;
  // Fisheye624 projection given the precomputed |(x, y)| and angle to the optical axis.
  Eigen::Vector2d ProjectFisheye(const Eigen::Vector3d& p_cam,
                                 double radius_xy,
                                 double theta) const;

  CameraModelType type_ = CameraModelType::kPinhole;
  std::array<double, kFisheye624NumParams> params_{};
  int width_ = 0;
  int height_ = 0;
  double valid_radius_px_ = 0.0;
  double max_solid_angle_rad_ = 0.0;
};

// A camera model with its identity and mounting on the device.
struct CameraCalibration {
  std::string label;          // e.g. "camera-rgb", "camera-slam-left"
  std::string serial_number;  // matches camera_serial in semi-dense observations; may be empty
  CameraModel model = CameraModel::Pinhole(1, 1, 0, 0, 1, 1);
  Rigid3d T_device_camera;

  // Rotates the image 90 deg clockwise: the model and the extrinsic together.
  CameraCalibration RotateCw90() const;
};

}  // namespace nbv::geometry
