// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include "geometry/rig_frames.h"
#include "geometry/triangle_mesh.h"

namespace nbv::oracle {

// Mesh preprocessing of the oracle (paper VI-A; original mesh_cache.load_or_process_mesh): optional
// quadric decimation, cached on disk by content hash (each entry checked against the SHA-256
// recorded beside it on every load), before collision checks, rendering and Chamfer all use the
// same mesh.
struct MeshOptions {
  bool decimate = true;     // Garland-Heckbert quadric decimation (CGAL)
  double keep_ratio = 0.1;  // of the edges (~ faces) to keep, (0, 1] (original: 10 % of faces)
  // Decimated meshes are cached here by SHA-256 of the mesh file and these options; empty:
  // $NBV_CACHE_DIR, else $XDG_CACHE_HOME/nbv, else ~/.cache/nbv (under meshes/).
  std::string cache_dir;

  bool Check(std::string* error) const;
};

struct PreparedMesh {
  geometry::TriangleMesh mesh;
  size_t source_faces = 0;
  bool from_cache = false;
  // A cache entry was found but its bytes no longer match the SHA-256 recorded when it was
  // written (or the digest is missing): it was ignored and rebuilt.
  bool rejected_cache_entry = false;
  std::string cache_path;  // empty when not decimated; its digest is cache_path + ".sha256"
};

// Reads the mesh at `path` and prepares it. Throws ParseError for an unreadable mesh or one without
// a usable (non-degenerate) face.
PreparedMesh PrepareMesh(const std::string& path,
                         const MeshOptions& options,
                         double world_bound_m = geometry::kMaxWorldCoordinateM);
// Prepares a mesh already in memory. The cache key is the SHA-256 of its vertex and face arrays
// and the options, so a mesh read from a file and the same mesh received over DDS share it.
PreparedMesh PrepareMesh(const geometry::TriangleMesh& source, const MeshOptions& options);

// Quadric edge-collapse decimation keeping about keep_ratio of the edges. The input may be a
// polygon soup: it is repaired and oriented into a manifold mesh first. Deterministic.
geometry::TriangleMesh DecimateMesh(const geometry::TriangleMesh& mesh, double keep_ratio);

}  // namespace nbv::oracle
