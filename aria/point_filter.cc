// SPDX-License-Identifier: Apache-2.0
#include "aria/point_filter.h"

#include <pcl/filters/radius_outlier_removal.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <limits>
#include <nlohmann/json.hpp>

#include "util/errors.h"
#include "util/options_check.h"
#include "util/parameters.h"

namespace nbv::aria {
namespace {

// The points still kept, as a PCL cloud, with their positions in `points`.
pcl::PointCloud<pcl::PointXYZ>::Ptr KeptCloud(const std::vector<SemidensePoint>& points,
                                              const std::vector<PointFilterStage>& stage,
                                              std::vector<size_t>* positions) {
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  positions->clear();
  for (size_t i = 0; i < points.size(); ++i) {
    if (stage[i] != PointFilterStage::kKept) continue;
    const Eigen::Vector3f p = points[i].p_world.cast<float>();
    cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
    positions->push_back(i);
  }
  return cloud;
}

// Marks the kept points that a PCL index filter did not keep as removed by `removed_by`.
template <typename Filter>
int64_t ApplyIndexFilter(Filter* filter,
                         const std::vector<SemidensePoint>& points,
                         PointFilterStage removed_by,
                         std::vector<PointFilterStage>* stage) {
  std::vector<size_t> positions;
  const auto cloud = KeptCloud(points, *stage, &positions);
  if (cloud->empty()) return 0;
  filter->setInputCloud(cloud);
  pcl::Indices kept;
  filter->filter(kept);
  std::vector<bool> keep(positions.size(), false);
  for (const pcl::index_t k : kept) keep[static_cast<size_t>(k)] = true;
  int64_t removed = 0;
  for (size_t j = 0; j < positions.size(); ++j) {
    if (keep[j]) continue;
    (*stage)[positions[j]] = removed_by;
    ++removed;
  }
  return removed;
}

int64_t ApplyVoxelGrid(double leaf_m,
                       const std::vector<SemidensePoint>& points,
                       std::vector<PointFilterStage>* stage) {
  std::vector<size_t> positions;
  const auto cloud = KeptCloud(points, *stage, &positions);
  if (cloud->empty()) return 0;
  pcl::VoxelGrid<pcl::PointXYZ> grid;
  const float leaf = static_cast<float>(leaf_m);
  grid.setLeafSize(leaf, leaf, leaf);
  grid.setSaveLeafLayout(true);
  grid.setInputCloud(cloud);
  pcl::PointCloud<pcl::PointXYZ> centroids;
  grid.filter(centroids);
  // Per voxel, the point nearest its centroid (ties: the smaller uid) stays.
  std::vector<int64_t> best(centroids.size(), -1);
  std::vector<float> best_distance(centroids.size(), std::numeric_limits<float>::infinity());
  std::vector<int> voxel(positions.size(), -1);
  for (size_t j = 0; j < positions.size(); ++j) {
    const int v = grid.getCentroidIndex((*cloud)[j]);
    if (v < 0 || static_cast<size_t>(v) >= centroids.size()) continue;  // PCL skipped it
    voxel[j] = v;
    const float d = ((*cloud)[j].getVector3fMap() - centroids[v].getVector3fMap()).squaredNorm();
    const bool better =
        best[v] < 0 || d < best_distance[v] ||
        (d == best_distance[v] && points[positions[j]].uid < points[positions[best[v]]].uid);
    if (better) {
      best[v] = static_cast<int64_t>(j);
      best_distance[v] = d;
    }
  }
  int64_t removed = 0;
  for (size_t j = 0; j < positions.size(); ++j) {
    if (voxel[j] >= 0 && best[voxel[j]] == static_cast<int64_t>(j)) continue;
    (*stage)[positions[j]] = PointFilterStage::kVoxel;
    ++removed;
  }
  return removed;
}

}  // namespace

bool PointFilterOptions::enabled() const {
  return max_inv_dist_std > 0 || max_dist_std > 0 || statistical_k > 0 || radius_m > 0 ||
         voxel_m > 0;
}

bool PointFilterOptions::Check(std::string* error) const {
  return OptionsCheck("PointFilterOptions", error)
      .Require(max_inv_dist_std >= 0,
               "max_inv_dist_std",
               "max_inv_dist_std >= 0 (0: off)",
               max_inv_dist_std)
      .Require(max_dist_std >= 0, "max_dist_std", "max_dist_std >= 0 (0: off)", max_dist_std)
      .Require(statistical_k >= 0, "statistical_k", "statistical_k >= 0 (0: off)", statistical_k)
      .Require(statistical_stddev_mult > 0,
               "statistical_stddev_mult",
               "statistical_stddev_mult > 0",
               statistical_stddev_mult)
      .Require(radius_m >= 0, "radius_m", "radius_m >= 0 (0: off)", radius_m)
      .Require(radius_min_neighbors >= 1,
               "radius_min_neighbors",
               "radius_min_neighbors >= 1",
               radius_min_neighbors)
      // PCL's voxel grid indexes voxels with 32-bit integers: leaves under 1 mm overflow it on
      // room-sized scenes.
      .Require(voxel_m == 0 || voxel_m >= 1e-3, "voxel_m", "voxel_m = 0 (off) or >= 0.001", voxel_m)
      .ok();
}

void RegisterParameters(const std::string& prefix, PointFilterOptions* o, ParameterSet* p) {
  p->Add(prefix + ".max_inv_dist_std",
         &o->max_inv_dist_std,
         "remove points with inv_dist_std above this, 1/m (0: off; Aria's nominal 0.005)");
  p->Add(prefix + ".max_dist_std",
         &o->max_dist_std,
         "remove points with dist_std above this, m (0: off; Aria's nominal 0.01)");
  p->Add(prefix + ".statistical_k",
         &o->statistical_k,
         "PCL statistical outlier removal: neighbours k (0: off)");
  p->Add(prefix + ".statistical_stddev_mult",
         &o->statistical_stddev_mult,
         "PCL statistical outlier removal: standard deviations above the mean distance");
  p->Add(prefix + ".radius_m", &o->radius_m, "PCL radius outlier removal: radius, m (0: off)");
  p->Add(prefix + ".radius_min_neighbors",
         &o->radius_min_neighbors,
         "PCL radius outlier removal: fewest neighbours within the radius");
  p->Add(prefix + ".voxel_m",
         &o->voxel_m,
         "PCL voxel grid: keep the point nearest each voxel's centroid, leaf m (0: off)");
}

int64_t PointFilterReport::kept() const {
  return input - removed_inv_dist_std - removed_dist_std - removed_statistical - removed_radius -
         removed_voxel;
}

bool PointFilterReport::Consistent() const {
  if (input < 0) return false;
  int64_t left = input;
  for (const int64_t removed : {removed_inv_dist_std,
                                removed_dist_std,
                                removed_statistical,
                                removed_radius,
                                removed_voxel}) {
    if (removed < 0 || removed > left) return false;
    left -= removed;
  }
  return true;
}

bool PointFilterReport::operator==(const PointFilterReport& o) const {
  return input == o.input && removed_inv_dist_std == o.removed_inv_dist_std &&
         removed_dist_std == o.removed_dist_std && removed_statistical == o.removed_statistical &&
         removed_radius == o.removed_radius && removed_voxel == o.removed_voxel;
}

nlohmann::json PointFilterReportJson(const PointFilterReport& r) {
  return {{"input", r.input},
          {"removed_inv_dist_std", r.removed_inv_dist_std},
          {"removed_dist_std", r.removed_dist_std},
          {"removed_statistical", r.removed_statistical},
          {"removed_radius", r.removed_radius},
          {"removed_voxel", r.removed_voxel},
          {"kept", r.kept()}};
}

PointFilterReport PointFilterReportFromJson(const nlohmann::json& json) {
  PointFilterReport r;
  r.input = json.at("input").get<int64_t>();
  r.removed_inv_dist_std = json.at("removed_inv_dist_std").get<int64_t>();
  r.removed_dist_std = json.at("removed_dist_std").get<int64_t>();
  r.removed_statistical = json.at("removed_statistical").get<int64_t>();
  r.removed_radius = json.at("removed_radius").get<int64_t>();
  r.removed_voxel = json.at("removed_voxel").get<int64_t>();
  const int64_t kept = json.at("kept").get<int64_t>();
  if (!r.Consistent() || kept != r.kept())
    throw ConfigError("point_filter: input " + std::to_string(r.input) + " minus the removed is " +
                      std::to_string(r.kept()) + ", not kept = " + std::to_string(kept));
  return r;
}

std::vector<PointFilterStage> FilterSemidensePoints(const std::vector<SemidensePoint>& points,
                                                    const PointFilterOptions& options,
                                                    PointFilterReport* report) {
  *report = PointFilterReport();
  std::vector<PointFilterStage> stage(points.size(), PointFilterStage::kKept);
  if (!options.enabled()) return stage;
  report->input = static_cast<int64_t>(points.size());
  // Compared in float, the values' own type: a point stored as exactly the threshold stays.
  const float max_inv_dist_std = static_cast<float>(options.max_inv_dist_std);
  const float max_dist_std = static_cast<float>(options.max_dist_std);
  for (size_t i = 0; i < points.size(); ++i) {
    if (max_inv_dist_std > 0 && points[i].inv_dist_std > max_inv_dist_std) {
      stage[i] = PointFilterStage::kInvDistStd;
      ++report->removed_inv_dist_std;
    } else if (max_dist_std > 0 && points[i].dist_std > max_dist_std) {
      stage[i] = PointFilterStage::kDistStd;
      ++report->removed_dist_std;
    }
  }
  if (options.statistical_k > 0) {
    pcl::StatisticalOutlierRemoval<pcl::PointXYZ> filter;
    filter.setMeanK(options.statistical_k);
    filter.setStddevMulThresh(options.statistical_stddev_mult);
    report->removed_statistical =
        ApplyIndexFilter(&filter, points, PointFilterStage::kStatistical, &stage);
  }
  if (options.radius_m > 0) {
    pcl::RadiusOutlierRemoval<pcl::PointXYZ> filter;
    filter.setRadiusSearch(options.radius_m);
    filter.setMinNeighborsInRadius(options.radius_min_neighbors);
    report->removed_radius = ApplyIndexFilter(&filter, points, PointFilterStage::kRadius, &stage);
  }
  if (options.voxel_m > 0) report->removed_voxel = ApplyVoxelGrid(options.voxel_m, points, &stage);
  return stage;
}

}  // namespace nbv::aria
