// SPDX-License-Identifier: Apache-2.0
#include "oracle/mesh_preparation.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "geometry/ply_io.h"
#include "util/atomic_file.h"
#include "util/errors.h"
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

PreparedMesh PrepareMesh(const std::string& path,
                         const MeshOptions& options,
                         double world_bound_m) {
  geometry::PlyReadSummary summary;
  const geometry::TriangleMesh mesh = geometry::ReadPly(path, &summary, world_bound_m);
  if (mesh.num_faces() == 0) {
    // Every snippet would be labeled invalid: say why once, up front.
    throw ParseError(path,
                     0,
                     "face",
                     "the mesh has no usable face (" +
                         std::to_string(summary.degenerate_faces_dropped) + " degenerate dropped)");
  }
  return PrepareMesh(mesh, options);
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
  key.Update(geometry::ContentSha256(source) + "|" + kDecimationVersion + "|keep_ratio=" + ratio);
  const std::string directory = options.cache_dir.empty() ? DefaultCacheDir() : options.cache_dir;
  prepared.cache_path = directory + "/" + key.HexDigest() + ".ply";
  // An entry is used only if its bytes still have the SHA-256 recorded beside it when it was
  // written: a changed byte in a cached mesh would otherwise change every RRI silently.
  const std::string digest_path = prepared.cache_path + ".sha256";
  if (fs::is_regular_file(prepared.cache_path)) {
    if (fs::is_regular_file(digest_path) &&
        ReadFile(digest_path) == Sha256OfFile(prepared.cache_path) + "\n") {
      prepared.mesh = geometry::ReadPly(prepared.cache_path);
      prepared.from_cache = true;
      return prepared;
    }
    prepared.rejected_cache_entry = true;  // rebuilt below (decimation is deterministic)
  }
  prepared.mesh = DecimateMesh(source, options.keep_ratio);
  fs::create_directories(directory);
  // Both atomic, mesh first: concurrent writers write the same bytes, and a reader never trusts
  // a mesh whose digest is not there yet.
  geometry::WritePly(prepared.cache_path, prepared.mesh);
  WriteFileAtomically(digest_path, Sha256OfFile(prepared.cache_path) + "\n");
  return prepared;
}

}  // namespace nbv::oracle
