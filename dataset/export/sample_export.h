// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include "geometry/point_cloud_io/point_cloud_io.h"
#include "store/store_reader.h"

namespace nbv::dataset {

struct ExportOptions {
  geometry::PointCloudFormat cloud_format = geometry::PointCloudFormat::kPly;
  // Also each candidate's point cloud P_q, backprojected from the stored depth maps (the sample
  // must hold the depths block: `--store-blocks depths`).
  bool candidate_clouds = false;
};

// Writes one stored sample for inspection (`nbv_store export`), each file atomically:
//   <key>_points.<ext>       P_t with inv_dist_std, dist_std, num_observations
//   <key>_candidates.<ext>   the kept candidates' camera centres with rri
//   <key>_candidate_<c>.<ext> with candidate_clouds: candidate c's depth backprojected to world
//                            points, point = T_world_cam * (ray * z / ray.z), ray =
//                            CameraModel::Unproject of each valid pixel centre (every pixel; the
//                            depths are float32, so within float rounding of the labeler's P_q)
//   <key>_meta.json
// Reading the sample checks its SHA-256; a candidate_clouds request on a sample without depths is
// a ConfigError naming the key, raised before anything is written.
void ExportSample(const store::StoreReader& reader,
                  const std::string& key,
                  const std::string& out_dir,
                  const ExportOptions& options = {});

}  // namespace nbv::dataset
