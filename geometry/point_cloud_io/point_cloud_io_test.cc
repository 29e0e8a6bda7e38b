// SPDX-License-Identifier: Apache-2.0
#include "geometry/point_cloud_io/point_cloud_io.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <catch2/catch.hpp>
#include <cstring>
#include <filesystem>

#include "tests/support/temp_dir.h"
#include "util/atomic_file.h"
#include "util/errors.h"

namespace nbv::geometry {
namespace {

TEST_CASE("WritePointCloud: a PCD that PCL's own reader loads with every field and value",
          "[geometry]") {
  testing::TempDir dir;
  const std::vector<Eigen::Vector3f> points = {{1.5f, -2.0f, 3.25f}, {0.f, 1e-7f, -4.f}, {7, 8, 9}};
  const std::vector<PointAttribute> attributes = {{"inv_dist_std", {0.001f, 0.02f, 0.5f}},
                                                  {"num_observations", {3, 12, 1}}};
  const std::string path = dir.File("cloud.pcd");
  WritePointCloud(path, points, attributes);

  pcl::PCLPointCloud2 cloud;
  REQUIRE(pcl::io::loadPCDFile(path, cloud) == 0);
  REQUIRE(cloud.width == 3);
  CHECK(cloud.height == 1);
  REQUIRE(cloud.fields.size() == 5);
  const char* names[] = {"x", "y", "z", "inv_dist_std", "num_observations"};
  for (size_t f = 0; f < 5; ++f) {
    CHECK(cloud.fields[f].name == names[f]);
    CHECK(cloud.fields[f].datatype == pcl::PCLPointField::FLOAT32);
  }
  for (size_t i = 0; i < points.size(); ++i) {
    float values[5];
    std::memcpy(values, cloud.data.data() + i * cloud.point_step, sizeof(values));
    CHECK(values[0] == points[i].x());
    CHECK(values[1] == points[i].y());
    CHECK(values[2] == points[i].z());
    CHECK(values[3] == attributes[0].second[i]);
    CHECK(values[4] == attributes[1].second[i]);
  }
  // A typed PCL program reads the same xyz.
  pcl::PointCloud<pcl::PointXYZ> xyz;
  REQUIRE(pcl::io::loadPCDFile(path, xyz) == 0);
  REQUIRE(xyz.size() == 3);
  CHECK(xyz[2].z == 9.0f);
  CHECK(ReadFile(path).rfind("# .PCD v0.7", 0) == 0);
  CHECK(ReadFile(path).find("DATA binary") != std::string::npos);

  // Same input, same bytes.
  WritePointCloud(dir.File("again.pcd"), points, attributes);
  CHECK(ReadFile(dir.File("again.pcd")) == ReadFile(path));
  // An empty cloud is a valid file too.
  WritePointCloud(dir.File("empty.pcd"), {}, {{"dist_std", {}}});
  pcl::PCLPointCloud2 empty;
  REQUIRE(pcl::io::loadPCDFile(dir.File("empty.pcd"), empty) == 0);
  CHECK(empty.width == 0);
}

TEST_CASE("WritePointCloud: the extension picks the format; others are refused, nothing written",
          "[geometry]") {
  testing::TempDir dir;
  WritePointCloud(dir.File("cloud.ply"), {{1, 2, 3}}, {{"rri", {0.5f}}});
  CHECK(ReadFile(dir.File("cloud.ply")).rfind("ply\n", 0) == 0);
  CHECK_THROWS_AS(WritePointCloud(dir.File("cloud.xyz"), {{1, 2, 3}}), ConfigError);
  CHECK_FALSE(std::filesystem::exists(dir.File("cloud.xyz")));
  CHECK(PointCloudFormatNames().Parse("pcd") == PointCloudFormat::kPcd);
  CHECK(PointCloudExtension(PointCloudFormat::kPly) == ".ply");
}

}  // namespace
}  // namespace nbv::geometry
