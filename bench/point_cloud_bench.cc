// SPDX-License-Identifier: Apache-2.0
// nbv_bench_points: PCL against the project's own code on point clouds (docs/dependencies.md).
//  - nearest-neighbour queries: oracle::PointCloudTree (the hand-written k-d tree behind the
//    planner's recall / F-score, queried with degenerate triangles) against PCL's KdTreeFLANN, on
//    several clouds: each scene's semi-dense points queried at its mesh's face centroids, and
//    uniform random clouds; both give the same distances (checked);
//  - the semi-dense filters (snippets.filter.*) on each scene's points;
//  - writing a cloud with three per-point fields as PLY and as binary PCD.
// Prints one line per case.
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>

#include "aria/point_filter.h"
#include "aria/scene.h"
#include "geometry/ply_io.h"
#include "geometry/point_cloud_io/point_cloud_io.h"
#include "oracle/point_cloud_tree.h"
#include "scene_gen/scene_generator.h"
#include "util/errors.h"

namespace nbv {
namespace {

using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point since) {
  return std::chrono::duration<double, std::milli>(Clock::now() - since).count();
}

void CompareNearest(const std::string& name,
                    const std::vector<Eigen::Vector3f>& points,
                    const std::vector<Eigen::Vector3f>& queries) {
  auto start = Clock::now();
  const oracle::PointCloudTree tree(points);
  const double own_build = Ms(start);
  start = Clock::now();
  std::vector<double> own(queries.size());
  for (size_t q = 0; q < queries.size(); ++q) {
    const Eigen::Vector3d p = queries[q].cast<double>();
    own[q] = tree.NearestSquaredDistance(p, p, p);
  }
  const double own_query = Ms(start);

  start = Clock::now();
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->reserve(points.size());
  for (const Eigen::Vector3f& p : points) cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  pcl::KdTreeFLANN<pcl::PointXYZ> flann;
  flann.setInputCloud(cloud);
  const double pcl_build = Ms(start);
  start = Clock::now();
  std::vector<double> theirs(queries.size());
  pcl::Indices index(1);
  std::vector<float> distance(1);
  for (size_t q = 0; q < queries.size(); ++q) {
    const pcl::PointXYZ query(queries[q].x(), queries[q].y(), queries[q].z());
    flann.nearestKSearch(query, 1, index, distance);
    // The distance in double from the point PCL found, as the tree computes it.
    theirs[q] = (points[index[0]].cast<double>() - queries[q].cast<double>()).squaredNorm();
  }
  const double pcl_query = Ms(start);
  size_t differ = 0;
  for (size_t q = 0; q < queries.size(); ++q)
    differ += std::abs(own[q] - theirs[q]) > 1e-9 * std::max(1.0, own[q]) ? 1 : 0;
  std::printf(
      "nearest  %-26s %8zu points %8zu queries: PointCloudTree build %7.1f ms + query %7.1f ms "
      "| PCL KdTreeFLANN build %7.1f ms + query %7.1f ms | total ratio PCL/own %.2f | %zu "
      "distances differ\n",
      name.c_str(),
      points.size(),
      queries.size(),
      own_build,
      own_query,
      pcl_build,
      pcl_query,
      (pcl_build + pcl_query) / (own_build + own_query),
      differ);
}

void TimeFilters(const std::string& name, const std::vector<aria::SemidensePoint>& points) {
  struct Case {
    const char* what;
    aria::PointFilterOptions options;
  };
  std::vector<Case> cases(4);
  cases[0].what = "confidence 0.005/0.01";
  cases[0].options.max_inv_dist_std = 0.005;
  cases[0].options.max_dist_std = 0.01;
  cases[1].what = "statistical k=20";
  cases[1].options.statistical_k = 20;
  cases[2].what = "radius 5 cm, 2";
  cases[2].options.radius_m = 0.05;
  cases[3].what = "voxel 2 cm";
  cases[3].options.voxel_m = 0.02;
  for (const Case& c : cases) {
    aria::PointFilterReport report;
    const auto start = Clock::now();
    aria::FilterSemidensePoints(points, c.options, &report);
    std::printf("filter   %-26s %8zu points: %-22s %8.1f ms, removed %lld\n",
                name.c_str(),
                points.size(),
                c.what,
                Ms(start),
                static_cast<long long>(report.input - report.kept()));
  }
}

void TimeWriters(const std::string& name,
                 const std::vector<Eigen::Vector3f>& points,
                 const std::string& dir) {
  const std::vector<geometry::PointAttribute> attributes = {
      {"inv_dist_std", std::vector<float>(points.size(), 0.001f)},
      {"dist_std", std::vector<float>(points.size(), 0.01f)},
      {"num_observations", std::vector<float>(points.size(), 3.0f)}};
  for (const char* extension : {".ply", ".pcd"}) {
    const std::string path = dir + "/cloud" + extension;
    const auto start = Clock::now();
    geometry::WritePointCloud(path, points, attributes);
    std::printf("write    %-26s %8zu points: %s %8.1f ms, %.1f MB\n",
                name.c_str(),
                points.size(),
                extension,
                Ms(start),
                std::filesystem::file_size(path) / 1e6);
  }
}

std::vector<Eigen::Vector3f> Uniform(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 10.0f);
  std::vector<Eigen::Vector3f> points(n);
  for (Eigen::Vector3f& p : points) p = Eigen::Vector3f(u(rng), u(rng), 0.3f * u(rng));
  return points;
}

}  // namespace
}  // namespace nbv

int main(int argc, char** argv) {
  using namespace nbv;
  CLI::App app{"PCL against the project's own point cloud code: nearest neighbours, filters, PCD."};
  std::string dir = (std::filesystem::temp_directory_path() / "nbv_bench_points").string();
  app.add_option("--dir", dir, "Work directory (generated scenes are kept there)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    std::filesystem::create_directories(dir);
    for (const scene_gen::BenchmarkScene& kind : scene_gen::BenchmarkScenes()) {
      const std::string& name = kind.name;
      const std::string scene_dir = dir + "/" + name;
      if (!std::filesystem::exists(scene_dir + "/trajectory.csv"))
        scene_gen::GenerateScene(kind.options, kind.seed, scene_dir);
      const aria::AriaScene scene = aria::LoadAriaScene(scene_dir);
      std::vector<Eigen::Vector3f> points;
      for (const aria::SemidensePoint& p : scene.points) points.push_back(p.p_world.cast<float>());
      const geometry::TriangleMesh mesh = geometry::ReadPly(*scene.mesh_path);
      std::vector<Eigen::Vector3f> centroids;
      for (const auto& face : mesh.faces) {
        centroids.push_back(
            (mesh.vertices[face[0]] + mesh.vertices[face[1]] + mesh.vertices[face[2]]) / 3.0f);
      }
      CompareNearest(name, points, centroids);
      TimeFilters(name, scene.points);
      TimeWriters(name, points, dir);
    }
    for (const size_t n : {size_t{10000}, size_t{1000000}})
      CompareNearest("uniform " + std::to_string(n), Uniform(n, 1), Uniform(100000, 2));
  } catch (const std::exception& error) {
    std::fprintf(stderr, "nbv_bench_points: error: %s\n", error.what());
    return 1;
  }
  return 0;
}
