// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "aria/semidense.h"

namespace nbv {
class ParameterSet;
}

namespace nbv::aria {

// Filters for real MPS semi-dense points, applied once per scene before any snippet is cut, in
// this order, each on what the previous ones kept. All off by default: the paper labels the raw
// points. A value of 0 turns a filter off.
struct PointFilterOptions {
  // Confidence thresholds as the Aria documentation applies them (nominal: inv_dist_std <= 0.005
  // 1/m and dist_std <= 0.01 m): points above either are removed.
  double max_inv_dist_std = 0.0;
  double max_dist_std = 0.0;
  // PCL's StatisticalOutlierRemoval: a point whose mean distance to its k nearest neighbours is
  // more than stddev_mult standard deviations above the mean of those distances is removed.
  int statistical_k = 0;
  double statistical_stddev_mult = 1.0;
  // PCL's RadiusOutlierRemoval: a point with fewer than radius_min_neighbors other points within
  // radius_m is removed.
  double radius_m = 0.0;
  int radius_min_neighbors = 2;
  // PCL's VoxelGrid of this leaf size: one point per occupied voxel, the real point nearest the
  // voxel's centroid (ties: the smaller uid), so every kept point keeps its uid, uncertainties and
  // observations.
  double voxel_m = 0.0;

  bool enabled() const;
  bool Check(std::string* error) const;
};

// Registers every field under `prefix` ("snippets.filter.max_inv_dist_std", ...).
void RegisterParameters(const std::string& prefix,
                        PointFilterOptions* options,
                        ParameterSet* parameters);

// Why a point was removed; kKept for a point that stays.
enum class PointFilterStage : uint8_t {
  kKept = 0,
  kInvDistStd,
  kDistStd,
  kStatistical,
  kRadius,
  kVoxel,
};

// What the filters did to one scene's points: reported by `nbv_scene info` and recorded in the
// store's manifest. All zero when no filter is enabled.
struct PointFilterReport {
  int64_t input = 0;
  int64_t removed_inv_dist_std = 0;
  int64_t removed_dist_std = 0;
  int64_t removed_statistical = 0;
  int64_t removed_radius = 0;
  int64_t removed_voxel = 0;
  int64_t kept() const;  // only for a Consistent() report
  // Every count non-negative and together at most `input` (checked without overflow: reports come
  // from files and messages).
  bool Consistent() const;
  bool operator==(const PointFilterReport& other) const;
};

// {"input", "removed_inv_dist_std", ..., "kept"}: the one JSON form (nbv_scene info, meta.json,
// the store's manifest).
nlohmann::json PointFilterReportJson(const PointFilterReport& report);
// The inverse; throws nlohmann::json::exception for a missing or mistyped field and ConfigError
// when the counts do not add up.
PointFilterReport PointFilterReportFromJson(const nlohmann::json& json);

// The stage that removed each point (kKept for the others), in the order of `points`, and the
// counts. Deterministic: the same points and options give the same result (PCL's filters are
// single-threaded and use exact neighbour searches).
std::vector<PointFilterStage> FilterSemidensePoints(const std::vector<SemidensePoint>& points,
                                                    const PointFilterOptions& options,
                                                    PointFilterReport* report);

}  // namespace nbv::aria
