// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "geometry/rig_frames.h"
#include "geometry/triangle_mesh.h"

namespace nbv::geometry {

// What ReadPly had to change while reading.
struct PlyReadSummary {
  int64_t polygons_triangulated = 0;     // faces with more than 3 vertices, fanned into triangles
  int64_t degenerate_faces_dropped = 0;  // repeated indices or zero area
};

// Reads a PLY triangle mesh (or point cloud: a file without a face element gives no faces).
// Accepts ascii, binary_little_endian and binary_big_endian; x, y, z of any scalar type (float
// and double in practice); faces as a list named vertex_indices or vertex_index with any integer
// count and index types; other elements and properties are skipped. Polygons are fanned into
// triangles, degenerate faces dropped and counted. A malformed file throws ParseError naming
// the file and what is wrong (header line, element, or the face that indexes a missing vertex).
TriangleMesh ReadPly(const std::string& path,
                     PlyReadSummary* summary = nullptr,
                     double world_bound_m = kMaxWorldCoordinateM);

// Writes a mesh as binary_little_endian PLY (float x y z; uchar count, uint32 vertex_indices),
// atomically. Deterministic bytes for the same mesh.
void WritePly(const std::string& path, const TriangleMesh& mesh);

// A named per-point float attribute for WritePointCloudPly.
using PointAttribute = std::pair<std::string, std::vector<float>>;

// Writes points (and optional per-point float attributes of the same length) as a binary PLY
// point cloud, atomically, for inspection in any viewer.
void WritePointCloudPly(const std::string& path,
                        const std::vector<Eigen::Vector3f>& points,
                        const std::vector<PointAttribute>& attributes = {});

}  // namespace nbv::geometry
