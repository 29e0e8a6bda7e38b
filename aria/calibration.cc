// SPDX-License-Identifier: Apache-2.0
#include "aria/calibration.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "util/atomic_file.h"
#include "util/check.h"
#include "util/errors.h"
#include "util/line_reader.h"

namespace nbv::aria {
namespace {

using geometry::CameraCalibration;
using geometry::CameraModel;
using nlohmann::json;

constexpr char kFisheyeName[] = "FisheyeRadTanThinPrism";
constexpr char kPinholeName[] = "Pinhole";

// Image size and validity defaults for a camera entry that does not state them.
struct CameraDefaults {
  int width = 0, height = 0;
  double valid_radius_px = 0.0, max_solid_angle_rad = 0.0;
};

CameraDefaults Gen1Defaults(const std::string& label) {
  if (label.rfind("camera-rgb", 0) == 0) return {2880, 2880, 1415.0, 1.0};
  if (label.rfind("camera-et", 0) == 0) return {640, 480, 0.0, 0.75};
  return {640, 480, 330.0, 1.4};
}

// Reads "key" from an object or throws ParseError naming the field path.
const json& Field(const json& object,
                  const char* key,
                  const std::string& where,
                  const std::string& path,
                  int64_t line) {
  if (!object.is_object() || !object.contains(key)) {
    throw ParseError(path, line, where + key, "missing field");
  }
  return object.at(key);
}

geometry::Rigid3d ParsePose(const json& pose,
                            const std::string& where,
                            const std::string& path,
                            int64_t line) {
  const json& t = Field(pose, "Translation", where, path, line);
  const json& q = Field(pose, "UnitQuaternion", where, path, line);
  if (!t.is_array() || t.size() != 3 || !q.is_array() || q.size() != 2 || !q[1].is_array() ||
      q[1].size() != 3) {
    throw ParseError(path,
                     line,
                     where + "UnitQuaternion",
                     "expected Translation [x,y,z] and UnitQuaternion [w,[x,y,z]]");
  }
  const Eigen::Quaterniond rotation = geometry::QuaternionFromWxyz(
      q[0].get<double>(), q[1][0].get<double>(), q[1][1].get<double>(), q[1][2].get<double>());
  const Eigen::Vector3d translation(t[0].get<double>(), t[1].get<double>(), t[2].get<double>());
  if (!rotation.coeffs().allFinite() || !translation.allFinite()) {
    throw ParseError(path, line, where + "UnitQuaternion", "non-finite pose value");
  }
  // Normalising a (near) zero quaternion would make up a rotation.
  if (rotation.norm() < 1e-6) {
    throw ParseError(path, line, where + "UnitQuaternion", "zero quaternion: not a rotation");
  }
  return geometry::Rigid3d(rotation, translation);
}

CameraCalibration ParseCamera(const json& entry,
                              const CameraDefaults& fallback,
                              const std::string& where,
                              const std::string& path,
                              int64_t line) {
  CameraCalibration camera;
  camera.label = Field(entry, "Label", where, path, line).get<std::string>();
  camera.serial_number = entry.value("SerialNumber", "");
  const json& projection = Field(entry, "Projection", where, path, line);
  const std::string name =
      Field(projection, "Name", where + "Projection.", path, line).get<std::string>();
  const std::vector<double> params =
      Field(projection, "Params", where + "Projection.", path, line).get<std::vector<double>>();
  CameraDefaults size = fallback;
  if (entry.contains("ImageSize")) {
    size.width = entry["ImageSize"].at(0).get<int>();
    size.height = entry["ImageSize"].at(1).get<int>();
  }
  size.valid_radius_px = entry.value("ValidRadius", size.valid_radius_px);
  size.max_solid_angle_rad = entry.value("MaxSolidAngle", size.max_solid_angle_rad);
  if (size.width <= 0 || size.height <= 0) {
    throw ParseError(path, line, where + "ImageSize", "missing or non-positive image size");
  }
  for (const double value : params) {
    if (!std::isfinite(value)) {
      throw ParseError(path, line, where + "Projection.Params", "non-finite parameter");
    }
  }
  try {
    if (name == kFisheyeName) {
      if (params.size() != CameraModel::kFisheye624NumParams) {
        throw ParseError(path,
                         line,
                         where + "Projection.Params",
                         "expected 15 Fisheye624 parameters, got " + std::to_string(params.size()));
      }
      std::array<double, CameraModel::kFisheye624NumParams> values;
      std::copy(params.begin(), params.end(), values.begin());
      camera.model = CameraModel::Fisheye624(
          values, size.width, size.height, size.valid_radius_px, size.max_solid_angle_rad);
    } else if (name == kPinholeName) {
      if (params.size() != 4) {
        throw ParseError(path, line, where + "Projection.Params", "expected 4 pinhole parameters");
      }
      camera.model =
          CameraModel::Pinhole(params[0], params[1], params[2], params[3], size.width, size.height);
    } else {
      throw ParseError(
          path, line, where + "Projection.Name", "unsupported camera model '" + name + "'");
    }
  } catch (const CheckError& error) {  // the camera model's own rules, told as the file's fault
    const std::string what = error.what();
    const size_t rule = what.find("Check failed: ");
    throw ParseError(
        path,
        line,
        where + "Projection",
        "invalid camera: " + (rule == std::string::npos ? what : what.substr(rule + 14)));
  }
  camera.T_device_camera = ParsePose(
      Field(entry, "T_Device_Camera", where, path, line), where + "T_Device_Camera.", path, line);
  return camera;
}

// Parses {"CameraCalibrations": [...], optional "ImageSizes": [[w,h],...]}.
std::vector<CameraCalibration> ParseCameras(const json& document,
                                            bool gen1_defaults,
                                            const std::string& path,
                                            int64_t line) {
  const json& entries = Field(document, "CameraCalibrations", "", path, line);
  if (!entries.is_array() || entries.empty()) {
    throw ParseError(path, line, "CameraCalibrations", "expected a non-empty array");
  }
  std::vector<CameraCalibration> cameras;
  for (size_t i = 0; i < entries.size(); ++i) {
    const std::string where = "CameraCalibrations[" + std::to_string(i) + "].";
    CameraDefaults defaults;
    if (gen1_defaults) {
      defaults = Gen1Defaults(entries[i].value("Label", ""));
      if (document.contains("ImageSizes") && i < document["ImageSizes"].size()) {
        const json& image_size = document["ImageSizes"][i];
        const int width = image_size.at(0).get<int>();
        defaults.valid_radius_px *= static_cast<double>(width) / defaults.width;
        defaults.width = width;
        defaults.height = image_size.at(1).get<int>();
      }
    }
    cameras.push_back(ParseCamera(entries[i], defaults, where, path, line));
  }
  return cameras;
}

json PoseJson(const geometry::Rigid3d& pose) {
  const Eigen::Quaterniond& q = pose.rotation;
  return {{"Translation", {pose.translation.x(), pose.translation.y(), pose.translation.z()}},
          {"UnitQuaternion", {q.w(), {q.x(), q.y(), q.z()}}}};
}

}  // namespace

CameraCalibration AseRgbCalibration() {
  CameraCalibration camera;
  camera.label = "camera-rgb";
  camera.model = CameraModel::Fisheye624({297.6375381033778,
                                          357.6599197217746,
                                          349.1922497127481,
                                          0.3650890375644368,
                                          -0.1738082418112771,
                                          -0.7534945484033189,
                                          2.434788882752295,
                                          -2.57786220300886,
                                          0.8788483538598834,
                                          0.0008005198595407136,
                                          -0.000294237814554143,
                                          0.0,
                                          0.0,
                                          0.0,
                                          0.0},
                                         704,
                                         704,
                                         1415.0 / 4.0,
                                         1.0);
  camera.T_device_camera = geometry::Rigid3d(
      geometry::QuaternionFromWxyz(
          0.9441858687689326, 0.32640934382849085, 0.029274992008313648, 0.033361059956531547),
      Eigen::Vector3d(-0.007530096566173914, -0.010908549841580260, -0.003598063315542823));
  return camera;
}

std::vector<CameraCalibration> ReadOnlineCalibrationJsonl(const std::string& path) {
  LineReader reader(path);
  std::string line;
  while (reader.Next(&line)) {
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    // projectaria_tools accepts Python-style JSON; so do we.
    for (char& c : line) {
      if (c == '\'') c = '"';
    }
    for (const auto& [from, to] :
         {std::pair<std::string, std::string>{"True", "true"}, {"False", "false"}}) {
      for (size_t at = line.find(from); at != std::string::npos;
           at = line.find(from, at + to.size())) {
        line.replace(at, from.size(), to);
      }
    }
    json document;
    try {
      document = json::parse(line);
    } catch (const json::exception& error) {
      throw ParseError(
          path, reader.line_number(), "", std::string("invalid JSON: ") + error.what());
    }
    try {
      return ParseCameras(document, /*gen1_defaults=*/true, path, reader.line_number());
    } catch (const json::exception& error) {
      throw ParseError(path, reader.line_number(), "", std::string("bad value: ") + error.what());
    }
  }
  throw ParseError(path, "empty file: expected one JSON object per line");
}

std::vector<CameraCalibration> ReadCalibrationJson(const std::string& path) {
  const std::string text = ReadFile(path);
  json document;
  try {
    document = json::parse(text);
  } catch (const json::exception& error) {
    throw ParseError(path, std::string("invalid JSON: ") + error.what());
  }
  try {
    return ParseCameras(document, /*gen1_defaults=*/false, path, 0);
  } catch (const json::exception& error) {
    throw ParseError(path, std::string("bad value: ") + error.what());
  }
}

std::string CalibrationJson(const std::vector<CameraCalibration>& cameras) {
  json entries = json::array();
  for (const CameraCalibration& camera : cameras) {
    const CameraModel& model = camera.model;
    const bool fisheye = model.type() == geometry::CameraModelType::kFisheye624;
    std::vector<double> params(model.params().begin(), model.params().begin() + model.num_params());
    json entry = {
        {"Label", camera.label},
        {"SerialNumber", camera.serial_number},
        {"Projection", {{"Name", fisheye ? kFisheyeName : kPinholeName}, {"Params", params}}},
        {"T_Device_Camera", PoseJson(camera.T_device_camera)},
        {"ImageSize", {model.width(), model.height()}}};
    if (fisheye) {
      entry["ValidRadius"] = model.valid_radius_px();
      entry["MaxSolidAngle"] = model.max_solid_angle_rad();
    }
    entries.push_back(entry);
  }
  return json{{"CameraCalibrations", entries}}.dump(2) + "\n";
}

}  // namespace nbv::aria
