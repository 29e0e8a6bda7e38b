// SPDX-License-Identifier: Apache-2.0
#include "oracle/mesh_preparation.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "geometry/ply_io.h"
#include "util/options_check.h"
#include "util/sha256.h"

namespace nbv::oracle {
namespace {

namespace fs = std::filesystem;

constexpr char kDecimationVersion[] = "cgal-gh-plane-v1";

std::string DefaultCacheDir() {
  if (const char* dir = std::getenv("NBV_CACHE_DIR")) return std::string(dir) + "/meshes";
  if (const char* xdg = std::getenv("XDG_CACHE_HOME")) return std::string(xdg) + "/nbv/meshes";
  if (const char* home = std::getenv("HOME")) return std::string(home) + "/.cache/nbv/meshes";
  return ".nbv_cache/meshes";
}

}  // namespace

bool MeshOptions::Check(std::string* error) const {
  return OptionsCheck("MeshOptions", error)
      .Require(keep_ratio > 0 && keep_ratio <= 1, "keep_ratio", "0 < keep_ratio <= 1", keep_ratio)
      .ok();
}

PreparedMesh PrepareMesh(const std::string& path, const MeshOptions& options) {
  return PrepareMesh(geometry::ReadPly(path), options);
}

PreparedMesh PrepareMesh(const geometry::TriangleMesh& source, const MeshOptions& options) {
  PreparedMesh prepared;
  prepared.source_faces = source.num_faces();
  if (!options.decimate) {
    prepared.mesh = source;
    return prepared;
  }
  char ratio[32];
  std::snprintf(ratio, sizeof(ratio), "%.9g", options.keep_ratio);
  Sha256 key;
  key.Update(source.vertices.data(), source.vertices.size() * sizeof(Eigen::Vector3f));
  key.Update(source.faces.data(), source.faces.size() * sizeof(geometry::TriangleMesh::Face));
  key.Update(std::string("|") + kDecimationVersion + "|keep_ratio=" + ratio);
  const std::string directory = options.cache_dir.empty() ? DefaultCacheDir() : options.cache_dir;
  prepared.cache_path = directory + "/" + key.HexDigest() + ".ply";
  if (fs::is_regular_file(prepared.cache_path)) {
    prepared.mesh = geometry::ReadPly(prepared.cache_path);
    prepared.from_cache = true;
    return prepared;
  }
  prepared.mesh = DecimateMesh(source, options.keep_ratio);
  fs::create_directories(directory);
  geometry::WritePly(prepared.cache_path, prepared.mesh);  // atomic: concurrent writers are safe
  return prepared;
}

}  // namespace nbv::oracle
