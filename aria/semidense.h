// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "geometry/camera_model.h"
#include "geometry/rig_frames.h"

namespace nbv::aria {

// One semi-dense SLAM point (MPS semidense_points.csv.gz; ASE ships the same schema).
struct SemidensePoint {
  static constexpr int32_t kUnknownObservations = -1;

  uint64_t uid = 0;
  Eigen::Vector3d p_world = Eigen::Vector3d::Zero();  // m, world frame of the trajectory
  float inv_dist_std = 0.0f;                          // 1/m
  float dist_std = 0.0f;                              // m
  int32_t num_observations = kUnknownObservations;    // optional column num_observations
};

// Reads semidense_points.csv(.gz) or its old name global_points.csv(.gz). Columns by name:
// uid, px_world, py_world, pz_world, inv_dist_std, dist_std; optional num_observations; others
// (graph_uid) are ignored. Throws ParseError with file, line and column on bad input, for
// non-finite coordinates, and for a duplicate uid.
std::vector<SemidensePoint> ReadSemidensePoints(
    const std::string& path, double world_bound_m = geometry::kMaxWorldCoordinateM);

// Observations of semi-dense points: which camera saw which point when, and where.
struct Observations {
  struct Row {
    uint64_t uid = 0;
    int64_t timestamp_us = 0;  // frame_tracking_timestamp_us: centre of exposure
    uint16_t camera = 0;       // index into camera_serials
    float u = 0.0f, v = 0.0f;  // pixels in the raw (distorted, unrotated) image
  };
  std::vector<std::string> camera_serials;  // distinct serials in order of first appearance
  std::vector<Row> rows;                    // sorted by (timestamp_us, uid, camera) on load

  bool empty() const { return rows.empty(); }
};

// Reads semidense_observations.csv(.gz): uid, frame_tracking_timestamp_us, camera_serial, u, v.
// When `cameras` name serials (MPS online calibration, the generator's calibration.json), every
// row's camera_serial must be one of them and (u, v) must lie inside that camera's image,
// [-0.5, W - 0.5] x [-0.5, H - 0.5]; otherwise a ParseError names the file, line and column.
// Without serials (ASE's fixed RGB calibration) the rows are not checked against the cameras.
Observations ReadSemidenseObservations(
    const std::string& path, const std::vector<geometry::CameraCalibration>& cameras = {});

}  // namespace nbv::aria
