// SPDX-License-Identifier: Apache-2.0
// nbv_bench_clearance: the point rules' clearance (mapping::PointMap: the exact distance to the
// window's points in the project's k-d tree, plus the occupied leaves near the centre) against
// OctoMap's distance map, DynamicEDT3D (DynamicEDTOctomap, kept up to date incrementally from the
// octree's changed keys), on the benchmark scenes (one room, several rooms, dense clutter). Each
// snippet at 1 Hz is inserted into both maps, then the clearance of every draw of its candidate
// shell is asked of both. Per scene: the time to keep each map current per update, the time per
// clearance query, how often the two answers differ, and the memory each needs (docs/guidance.md,
// "Clearance: DynamicEDT3D or the points").
//   nbv_bench_clearance [--dir DIR] [--max-snippets N]
#include <dynamicEDT3D/dynamicEDTOctomap.h>
#include <octomap/OcTree.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <set>

#include "aria/scene.h"
#include "aria/snippetizer.h"
#include "geometry/rig_frames.h"
#include "mapping/point_map.h"
#include "oracle/candidate_generator.h"
#include "scene_gen/scene_generator.h"

namespace nbv {
namespace {

using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point since) {
  return std::chrono::duration<double, std::milli>(Clock::now() - since).count();
}

octomap::point3d ToOcto(const Eigen::Vector3d& p) {
  return octomap::point3d(
      static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
}

struct Figures {
  int updates = 0, queries = 0;
  double point_map_ms = 0, octree_ms = 0, edt_ms = 0;  // keeping the maps current
  double point_query_ms = 0, edt_query_ms = 0;
  int points_reject = 0, edt_reject = 0;
  int only_points_reject = 0, only_edt_reject = 0;  // the answers that differ
};

void BenchScene(const std::string& name, const std::string& scene_dir, int max_snippets) {
  const aria::AriaScene scene = aria::LoadAriaScene(scene_dir);
  const aria::Snippetizer snippetizer(scene, aria::SnippetOptions{});
  const oracle::CandidateOptions candidates;
  const oracle::PointPruningOptions& options = candidates.points;
  const double clearance = options.min_clearance_m;

  mapping::PointMap point_map(options);
  // The distance map covers a fixed box, allocated densely up front: here the scene's whole point
  // extent grown by a metre, which a live device does not know in advance.
  Eigen::AlignedBox3d extent;
  for (const aria::SemidensePoint& p : scene.points) extent.extend(p.p_world);
  const Eigen::Vector3d margin = Eigen::Vector3d::Constant(1.0);
  octomap::OcTree tree(options.map_resolution_m);
  DynamicEDTOctomap edt(static_cast<float>(2 * clearance),
                        &tree,
                        ToOcto(extent.min() - margin),
                        ToOcto(extent.max() + margin),
                        false);
  // DynamicEDT3D's cell: a float distance, the nearest obstacle's cell (3 ints), the squared
  // distance (int), two flags: 24 bytes, for every leaf-sized cell of the box.
  const Eigen::Vector3d cells =
      ((extent.sizes() + 2 * margin) / options.map_resolution_m).array().ceil();
  const double edt_mb = cells.prod() * 24 / 1e6;

  Figures f;
  std::set<uint64_t> inserted;
  const int count = std::min(max_snippets, snippetizer.num_snippets());
  for (int index = 0; index < count; ++index) {
    const aria::Snippet snippet = snippetizer.Make(index);
    auto start = Clock::now();
    point_map.Insert(snippet);
    f.point_map_ms += Ms(start);

    // The same rays into the octree the point map builds: each new point from the nearest
    // camera of its snippet.
    start = Clock::now();
    std::vector<Eigen::Vector3d> cameras;
    for (const geometry::Rigid3d& T_world_rig : snippet.T_world_rig)
      cameras.push_back((T_world_rig * snippet.T_rig_rgb).translation);
    std::vector<octomap::Pointcloud> clouds(cameras.size());
    for (size_t i = 0; i < snippet.points_world.size(); ++i) {
      if (!inserted.insert(snippet.point_uids[i]).second) continue;
      const Eigen::Vector3d q = snippet.points_world[i].cast<double>();
      size_t nearest = 0;
      for (size_t c = 1; c < cameras.size(); ++c) {
        if ((cameras[c] - q).squaredNorm() < (cameras[nearest] - q).squaredNorm()) nearest = c;
      }
      clouds[nearest].push_back(ToOcto(q));
    }
    for (size_t c = 0; c < cameras.size(); ++c) {
      if (clouds[c].size() > 0)
        tree.insertPointCloud(clouds[c], ToOcto(cameras[c]), options.map_max_range_m);
    }
    f.octree_ms += Ms(start);
    start = Clock::now();
    edt.update();
    f.edt_ms += Ms(start);

    const oracle::CandidateSet shell =
        oracle::GenerateSnippetCandidates(snippet, oracle::CandidateRules{}, candidates);
    for (const oracle::Candidate& c : shell.shell) {
      const Eigen::Vector3d& centre = c.T_world_cam.translation;
      start = Clock::now();
      const bool points_keep =
          point_map.SquaredDistanceToPoints(centre, centre, clearance * clearance) >=
              clearance * clearance &&
          !point_map.OccupiedNear(centre, clearance);
      f.point_query_ms += Ms(start);
      start = Clock::now();
      // Outside the box (-1) is unknown: rejected, as the point rules reject unobserved space.
      const float distance = edt.getDistance(ToOcto(centre));
      const bool edt_keep = distance > clearance;
      f.edt_query_ms += Ms(start);
      ++f.queries;
      f.points_reject += !points_keep;
      f.edt_reject += !edt_keep;
      f.only_points_reject += !points_keep && edt_keep;
      f.only_edt_reject += points_keep && !edt_keep;
    }
    ++f.updates;
  }
  const double per_update = 1.0 / std::max(1, f.updates), per_query = 1e3 / std::max(1, f.queries);
  std::printf(
      "%-14s %4d updates %6d queries | keep current per update: point map %6.2f ms (octree and "
      "window), octree alone %6.2f ms, + EDT %6.2f ms | per query: points %5.2f us, EDT %5.2f us | "
      "rejected: points %5.1f %%, EDT %5.1f %%; only the points reject %4.1f %%, only the EDT "
      "%4.1f "
      "%% | memory: point map %5.1f MB, EDT array %6.1f MB (box %.0f x %.0f x %.0f m)\n",
      name.c_str(),
      f.updates,
      f.queries,
      f.point_map_ms * per_update,
      f.octree_ms * per_update,
      f.edt_ms * per_update,
      f.point_query_ms * per_query,
      f.edt_query_ms * per_query,
      100.0 * f.points_reject / std::max(1, f.queries),
      100.0 * f.edt_reject / std::max(1, f.queries),
      100.0 * f.only_points_reject / std::max(1, f.queries),
      100.0 * f.only_edt_reject / std::max(1, f.queries),
      point_map.memory_bytes() / 1e6,
      edt_mb,
      extent.sizes().x() + 2,
      extent.sizes().y() + 2,
      extent.sizes().z() + 2);
}

}  // namespace
}  // namespace nbv

int main(int argc, char** argv) {
  CLI::App app{
      "Clearance for the point rules: the project's point map against DynamicEDT3D, per scene."};
  std::string dir = (std::filesystem::temp_directory_path() / "nbv_bench_clearance").string();
  int max_snippets = 1000;
  app.add_option("--dir", dir, "Where the benchmark scenes are generated (and kept)")
      ->capture_default_str();
  app.add_option("--max-snippets", max_snippets, "Snippets per scene at most")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    std::filesystem::create_directories(dir);
    for (const nbv::scene_gen::BenchmarkScene& kind : nbv::scene_gen::BenchmarkScenes()) {
      const std::string scene_dir = dir + "/" + kind.name;
      if (!std::filesystem::exists(scene_dir + "/trajectory.csv"))
        nbv::scene_gen::GenerateScene(kind.options, kind.seed, scene_dir);
      nbv::BenchScene(kind.name, scene_dir, max_snippets);
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "nbv_bench_clearance: error: %s\n", error.what());
    return 1;
  }
  return 0;
}
