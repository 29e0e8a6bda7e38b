// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "geometry/ply_io.h"  // PointAttribute
#include "util/enum_names.h"

namespace nbv::geometry {

// The formats a tool writes point clouds in: PLY (any mesh viewer) or binary PCD, the Point Cloud
// Library's format (pcl_viewer, CloudCompare, PCL programs). Both carry the same per-point fields.
enum class PointCloudFormat { kPly, kPcd };
const EnumNames<PointCloudFormat>& PointCloudFormatNames();  // "ply", "pcd"

// The file extension of a format, with the dot (".ply", ".pcd").
std::string PointCloudExtension(PointCloudFormat format);

// Writes points with their per-point float fields (each as long as `points`) atomically, in the
// format that the path's extension names (.ply or .pcd; anything else is a ConfigError naming the
// path). PCD: binary, fields x y z then the attributes in order, all float32 (counts up to 2^24
// are exact), an unorganised cloud (height 1) written with pcl::io's header, origin 0 and
// identity orientation. Deterministic bytes for the same input.
void WritePointCloud(const std::string& path,
                     const std::vector<Eigen::Vector3f>& points,
                     const std::vector<PointAttribute>& attributes = {});

}  // namespace nbv::geometry
