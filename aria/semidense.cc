// SPDX-License-Identifier: Apache-2.0
#include "aria/semidense.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

#include "geometry/rig_frames.h"
#include "util/csv_reader.h"
#include "util/errors.h"

namespace nbv::aria {

std::vector<SemidensePoint> ReadSemidensePoints(const std::string& path, double world_bound_m) {
  CsvReader csv(path);
  const int uid = csv.RequireColumn("uid");
  const int position[3] = {
      csv.RequireColumn("px_world"), csv.RequireColumn("py_world"), csv.RequireColumn("pz_world")};
  const int inv_dist_std = csv.RequireColumn("inv_dist_std");
  const int dist_std = csv.RequireColumn("dist_std");
  const int num_observations = csv.Column("num_observations");

  std::vector<SemidensePoint> points;
  std::unordered_set<uint64_t> seen;
  while (csv.Next()) {
    SemidensePoint point;
    point.uid = csv.UInt64(uid);
    if (!seen.insert(point.uid).second) csv.Fail(uid, "duplicate uid " + std::to_string(point.uid));
    for (int i = 0; i < 3; ++i) {
      point.p_world[i] = csv.Double(position[i]);
      if (!std::isfinite(point.p_world[i])) csv.Fail(position[i], "non-finite coordinate");
      if (std::abs(point.p_world[i]) > world_bound_m)
        csv.Fail(position[i], geometry::OutsideWorldMessage(point.p_world[i], world_bound_m));
    }
    const auto non_negative = [&](int column) {
      // Stored as float: a value beyond float's range would become infinite there.
      const double value = csv.Double(column);
      if (!std::isfinite(value) || value < 0 || value > std::numeric_limits<float>::max()) {
        csv.Fail(column,
                 "expected a finite value >= 0 within float range, got " + std::to_string(value));
      }
      return static_cast<float>(value);
    };
    point.inv_dist_std = non_negative(inv_dist_std);
    point.dist_std = non_negative(dist_std);
    if (num_observations != CsvReader::kAbsent) {
      if (const std::optional<double> count = csv.OptionalDouble(num_observations)) {
        if (!(*count >= 0 && *count <= std::numeric_limits<int32_t>::max()) ||
            *count != std::floor(*count)) {
          csv.Fail(num_observations,
                   "expected a count in [0, 2^31), got " + std::to_string(*count));
        }
        point.num_observations = static_cast<int32_t>(*count);
      }
    }
    points.push_back(point);
  }
  return points;
}

Observations ReadSemidenseObservations(const std::string& path,
                                       const std::vector<geometry::CameraCalibration>& cameras) {
  std::unordered_map<std::string, const geometry::CameraModel*> model_of_serial;
  std::string known;
  for (const geometry::CameraCalibration& camera : cameras) {
    if (camera.serial_number.empty()) continue;
    model_of_serial.emplace(camera.serial_number, &camera.model);
    known += (known.empty() ? "" : ", ") + camera.serial_number;
  }
  CsvReader csv(path);
  const int uid = csv.RequireColumn("uid");
  const int timestamp = csv.RequireColumn("frame_tracking_timestamp_us");
  const int serial = csv.RequireColumn("camera_serial");
  const int u = csv.RequireColumn("u");
  const int v = csv.RequireColumn("v");

  Observations observations;
  std::unordered_map<std::string, uint16_t> camera_of;
  while (csv.Next()) {
    Observations::Row row;
    row.uid = csv.UInt64(uid);
    row.timestamp_us = csv.Int64(timestamp);
    const std::string camera(csv.String(serial));
    auto it = camera_of.find(camera);
    if (it == camera_of.end()) {
      if (observations.camera_serials.size() >= 0xFFFF)
        csv.Fail(serial, "too many distinct cameras");
      it = camera_of.emplace(camera, static_cast<uint16_t>(observations.camera_serials.size()))
               .first;
      observations.camera_serials.push_back(camera);
    }
    row.camera = it->second;
    const geometry::CameraModel* model = nullptr;
    if (!model_of_serial.empty()) {
      const auto found = model_of_serial.find(camera);
      if (found == model_of_serial.end())
        csv.Fail(serial, "camera '" + camera + "' is not in the calibration (" + known + ")");
      model = found->second;
    }
    const auto pixel = [&](int column, int size) {
      const double value = csv.Double(column);
      if (!std::isfinite(value)) csv.Fail(column, "non-finite pixel coordinate");
      if (model != nullptr && (value < -0.5 || value > size - 0.5))
        csv.Fail(column,
                 std::to_string(value) + " is outside the " + std::to_string(model->width()) +
                     " x " + std::to_string(model->height()) + " image of camera '" + camera + "'");
      return static_cast<float>(value);
    };
    row.u = pixel(u, model != nullptr ? model->width() : 0);
    row.v = pixel(v, model != nullptr ? model->height() : 0);
    observations.rows.push_back(row);
  }
  std::sort(observations.rows.begin(), observations.rows.end(), [](const auto& a, const auto& b) {
    return std::tie(a.timestamp_us, a.uid, a.camera) < std::tie(b.timestamp_us, b.uid, b.camera);
  });
  return observations;
}

}  // namespace nbv::aria
