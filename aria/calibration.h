// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

#include "geometry/camera_model.h"

namespace nbv::aria {

// The one RGB calibration every ASE scene shares (projectaria_tools AseCalibrationProvider):
// Fisheye624 at 704x704, valid radius 353.75 px, max solid angle 1.0 rad, label "camera-rgb".
// Its extrinsic is T_device_camera (checked against ASE depth maps, aria_formats.md 1.7).
geometry::CameraCalibration AseRgbCalibration();

// Cameras from the first line of an MPS online_calibration.jsonl. Image sizes come from
// "ImageSizes" when present, else the Gen1 defaults per label (slam 640x480, max solid angle
// 1.4 rad, valid radius 330 px; rgb 2880x2880, 1.0 rad, 1415 px). Python-style JSON (True, ')
// is accepted. Throws ParseError with file, line and field.
std::vector<geometry::CameraCalibration> ReadOnlineCalibrationJsonl(const std::string& path);

// The calibration.json this project's scene generator writes: {"CameraCalibrations": [...]}
// with Aria's camera entries plus "ImageSize", "ValidRadius" and "MaxSolidAngle" (see
// docs/file_formats.md). Projection names: FisheyeRadTanThinPrism (15 params) or Pinhole
// (fx, fy, cx, cy).
std::vector<geometry::CameraCalibration> ReadCalibrationJson(const std::string& path);
std::string CalibrationJson(const std::vector<geometry::CameraCalibration>& cameras);

}  // namespace nbv::aria
