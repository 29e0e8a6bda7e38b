// SPDX-License-Identifier: Apache-2.0
#include "aria/point_filter.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "aria/snippetizer.h"
#include "tests/support/aria_fixtures.h"
#include "tests/support/temp_dir.h"
#include "util/errors.h"

namespace nbv::aria {
namespace {

SemidensePoint Point(
    uint64_t uid, double x, double y, double z, float inv = 1e-3f, float d = 1e-3f) {
  SemidensePoint p;
  p.uid = uid;
  p.p_world = Eigen::Vector3d(x, y, z);
  p.inv_dist_std = inv;
  p.dist_std = d;
  return p;
}

// A 10 x 10 grid of points 1 cm apart on z = 0, uids 0..99.
std::vector<SemidensePoint> Grid() {
  std::vector<SemidensePoint> points;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) points.push_back(Point(points.size(), 0.01 * i, 0.01 * j, 0.0));
  return points;
}

int64_t Count(const std::vector<PointFilterStage>& stage, PointFilterStage s) {
  return std::count(stage.begin(), stage.end(), s);
}

TEST_CASE("Point filters: off by default, every point kept and nothing reported", "[aria]") {
  PointFilterReport report;
  const auto stage = FilterSemidensePoints(Grid(), PointFilterOptions(), &report);
  CHECK(Count(stage, PointFilterStage::kKept) == 100);
  CHECK(report == PointFilterReport());
}

TEST_CASE("Point filters: confidence thresholds remove what is above them, first rule first",
          "[aria]") {
  std::vector<SemidensePoint> points = Grid();
  points[3].inv_dist_std = 0.006f;  // above 0.005
  points[4].dist_std = 0.02f;       // above 0.01
  points[5].inv_dist_std = 0.01f;   // above both: counted once, as inv_dist_std
  points[5].dist_std = 0.02f;
  points[6].inv_dist_std = 0.005f;  // on the threshold: kept
  PointFilterOptions options;
  options.max_inv_dist_std = 0.005;
  options.max_dist_std = 0.01;
  PointFilterReport report;
  const auto stage = FilterSemidensePoints(points, options, &report);
  CHECK(stage[3] == PointFilterStage::kInvDistStd);
  CHECK(stage[4] == PointFilterStage::kDistStd);
  CHECK(stage[5] == PointFilterStage::kInvDistStd);
  CHECK(stage[6] == PointFilterStage::kKept);
  CHECK(report.input == 100);
  CHECK(report.removed_inv_dist_std == 2);
  CHECK(report.removed_dist_std == 1);
  CHECK(report.kept() == 97);
  CHECK(PointFilterReportFromJson(PointFilterReportJson(report)) == report);
  nlohmann::json bad = PointFilterReportJson(report);
  bad["kept"] = 5;
  CHECK_THROWS_AS(PointFilterReportFromJson(bad), ConfigError);
}

TEST_CASE("Point filters: PCL's statistical and radius outlier removal drop isolated points",
          "[aria]") {
  std::vector<SemidensePoint> points = Grid();
  points.push_back(Point(100, 0.05, 0.05, 1.0));  // 1 m above the grid
  points.push_back(Point(101, 3.0, 0.0, 0.0));    // 3 m away
  SECTION("statistical") {
    PointFilterOptions options;
    options.statistical_k = 8;
    options.statistical_stddev_mult = 3.0;
    PointFilterReport report;
    const auto stage = FilterSemidensePoints(points, options, &report);
    CHECK(stage[100] == PointFilterStage::kStatistical);
    CHECK(stage[101] == PointFilterStage::kStatistical);
    CHECK(report.removed_statistical == 2);
    CHECK(Count(stage, PointFilterStage::kKept) == 100);
  }
  SECTION("radius, after the thresholds") {
    points[0].dist_std = 1.0f;  // removed by the threshold, so not counted again
    PointFilterOptions options;
    options.max_dist_std = 0.01;
    options.radius_m = 0.05;
    options.radius_min_neighbors = 3;
    PointFilterReport report;
    const auto stage = FilterSemidensePoints(points, options, &report);
    CHECK(stage[0] == PointFilterStage::kDistStd);
    CHECK(stage[100] == PointFilterStage::kRadius);
    CHECK(stage[101] == PointFilterStage::kRadius);
    CHECK(report.removed_dist_std == 1);
    CHECK(report.removed_radius == 2);
    CHECK(report.kept() == 99);
  }
}

TEST_CASE("Point filters: the voxel grid keeps the real point nearest each voxel's centroid",
          "[aria]") {
  // Voxels of 10 cm from the origin: three points in the first, one in the second.
  std::vector<SemidensePoint> points = {Point(7, 0.01, 0.01, 0.01),
                                        Point(8, 0.05, 0.05, 0.05),
                                        Point(9, 0.08, 0.08, 0.08),
                                        Point(3, 0.15, 0.05, 0.05)};
  PointFilterOptions options;
  options.voxel_m = 0.1;
  PointFilterReport report;
  const auto stage = FilterSemidensePoints(points, options, &report);
  // Centroid of the first voxel: (0.0467, ...): uid 8 is nearest.
  CHECK(stage[0] == PointFilterStage::kVoxel);
  CHECK(stage[1] == PointFilterStage::kKept);
  CHECK(stage[2] == PointFilterStage::kVoxel);
  CHECK(stage[3] == PointFilterStage::kKept);
  CHECK(report.removed_voxel == 2);
  // Two points equally near the centroid: the smaller uid stays, whatever their order.
  // (Binary fractions, so the float distances are equal exactly.)
  options.voxel_m = 1.0;
  const std::vector<SemidensePoint> tie = {Point(5, 0.25, 0.5, 0.5), Point(4, 0.75, 0.5, 0.5)};
  const auto tied = FilterSemidensePoints(tie, options, &report);
  CHECK(tied[0] == PointFilterStage::kVoxel);
  CHECK(tied[1] == PointFilterStage::kKept);
}

TEST_CASE("Point filters: options are checked, naming the field", "[aria]") {
  PointFilterOptions options;
  options.voxel_m = 1e-5;
  std::string error;
  CHECK_FALSE(options.Check(&error));
  CHECK(error.find("PointFilterOptions::voxel_m") != std::string::npos);
  options = PointFilterOptions();
  options.max_dist_std = -1;
  CHECK_FALSE(options.Check(&error));
  CHECK(error.find("max_dist_std") != std::string::npos);
}

TEST_CASE("Snippetizer: filtered points leave every snippet, the scene's report rides along",
          "[aria]") {
  testing::TempDir dir;
  testing::WriteAseFixture(dir.File("7"));
  const AriaScene scene = LoadAriaScene(dir.File("7"));
  const Snippet raw = Snippetizer(scene, SnippetOptions{}).Make(0);
  SnippetOptions options;
  options.filter.max_inv_dist_std = 0.003;  // the fixture's points have 0.001 to 0.005
  const Snippetizer filtered(scene, options);
  const Snippet snippet = filtered.Make(0);
  CHECK(filtered.point_filter_report().input == static_cast<int64_t>(scene.points.size()));
  CHECK(filtered.point_filter_report().removed_inv_dist_std > 0);
  CHECK(snippet.point_filter == filtered.point_filter_report());
  CHECK(raw.point_filter == PointFilterReport());
  for (size_t i = 0; i < snippet.num_points(); ++i) CHECK(snippet.inv_dist_std[i] <= 0.003f);
  CHECK(snippet.num_points() < raw.num_points());
  CHECK(std::count(snippet.inv_dist_std.begin(), snippet.inv_dist_std.end(), 0.003f) > 0);
}

}  // namespace
}  // namespace nbv::aria
