// SPDX-License-Identifier: Apache-2.0
#include "geometry/point_cloud_io/point_cloud_io.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include <cstring>
#include <filesystem>

#include "util/atomic_file.h"
#include "util/check.h"
#include "util/errors.h"

namespace nbv::geometry {
namespace {

void WritePointCloudPcd(const std::string& path,
                        const std::vector<Eigen::Vector3f>& points,
                        const std::vector<PointAttribute>& attributes) {
  for (const PointAttribute& attribute : attributes) {
    NBV_CHECK_EQ(attribute.second.size(), points.size())
        << "WritePointCloud: attribute '" << attribute.first << "'";
  }
  pcl::PCLPointCloud2 cloud;
  cloud.width = static_cast<uint32_t>(points.size());
  cloud.height = 1;
  cloud.is_dense = true;
  std::vector<std::string> names = {"x", "y", "z"};
  for (const PointAttribute& attribute : attributes) names.push_back(attribute.first);
  for (size_t f = 0; f < names.size(); ++f) {
    pcl::PCLPointField field;
    field.name = names[f];
    field.offset = static_cast<uint32_t>(f * sizeof(float));
    field.datatype = pcl::PCLPointField::FLOAT32;
    field.count = 1;
    cloud.fields.push_back(field);
  }
  cloud.point_step = static_cast<uint32_t>(names.size() * sizeof(float));
  cloud.row_step = cloud.point_step * cloud.width;
  cloud.data.resize(static_cast<size_t>(cloud.row_step));
  float* out = reinterpret_cast<float*>(cloud.data.data());
  for (size_t i = 0; i < points.size(); ++i) {
    *out++ = points[i].x();
    *out++ = points[i].y();
    *out++ = points[i].z();
    for (const PointAttribute& attribute : attributes) *out++ = attribute.second[i];
  }
  // pcl::io writes the header; then, as PCDWriter::writeBinary does, the DATA line and the packed
  // points. Written through AtomicFile (writeBinary writes in place: a crash leaves half a file).
  const std::string header = pcl::PCDWriter().generateHeaderBinary(
                                 cloud, Eigen::Vector4f::Zero(), Eigen::Quaternionf::Identity()) +
                             "DATA binary\n";
  AtomicFile file(path);
  file.Write(header);
  file.Write(cloud.data.data(), cloud.data.size());
  file.Commit();
}

}  // namespace

const EnumNames<PointCloudFormat>& PointCloudFormatNames() {
  static const EnumNames<PointCloudFormat> names(
      "point cloud format", {{PointCloudFormat::kPly, "ply"}, {PointCloudFormat::kPcd, "pcd"}});
  return names;
}

std::string PointCloudExtension(PointCloudFormat format) {
  return "." + PointCloudFormatNames().Name(format);
}

void WritePointCloud(const std::string& path,
                     const std::vector<Eigen::Vector3f>& points,
                     const std::vector<PointAttribute>& attributes) {
  const std::string extension = std::filesystem::path(path).extension().string();
  if (extension == PointCloudExtension(PointCloudFormat::kPly)) {
    WritePointCloudPly(path, points, attributes);
  } else if (extension == PointCloudExtension(PointCloudFormat::kPcd)) {
    WritePointCloudPcd(path, points, attributes);
  } else {
    throw ConfigError(path + ": a point cloud is written as .ply or .pcd, not '" + extension + "'");
  }
}

}  // namespace nbv::geometry
