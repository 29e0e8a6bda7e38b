// SPDX-License-Identifier: Apache-2.0
// Point clouds the tools write as binary PCD, read back by PCL's own reader, and the semi-dense
// point filters as the tools report and record them.
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include <catch2/catch.hpp>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "geometry/ply_io.h"
#include "tests/support/synthetic_scene.h"
#include "tests/support/temp_dir.h"
#include "util/atomic_file.h"

namespace nbv {
namespace {

using testing::RunCommand;
using testing::TempDir;

pcl::PCLPointCloud2 LoadPcd(const std::string& path) {
  pcl::PCLPointCloud2 cloud;
  REQUIRE(pcl::io::loadPCDFile(path, cloud) == 0);
  return cloud;
}

std::vector<std::string> FieldNames(const pcl::PCLPointCloud2& cloud) {
  std::vector<std::string> names;
  for (const pcl::PCLPointField& field : cloud.fields) names.push_back(field.name);
  return names;
}

float Value(const pcl::PCLPointCloud2& cloud, size_t point, size_t field) {
  float value;
  std::memcpy(&value,
              cloud.data.data() + point * cloud.point_step + cloud.fields[field].offset,
              sizeof(value));
  return value;
}

TEST_CASE("PCD output: nbv_scene, nbv_label --dump and nbv_store export write clouds PCL reads",
          "[cli]") {
  TempDir out;
  const std::string scene = testing::SmallSyntheticScene();
  const std::string bin = testing::BinDir();
  std::string output;

  // nbv_scene snippet: the PCD holds the PLY's points and the per-point fields.
  REQUIRE(RunCommand(bin + "/nbv_scene snippet " + scene + " --index 1 --out " + out.File("p.pcd"),
                     &output) == 0);
  REQUIRE(RunCommand(bin + "/nbv_scene snippet " + scene + " --index 1 --out " + out.File("p.ply"),
                     &output) == 0);
  const pcl::PCLPointCloud2 snippet = LoadPcd(out.File("p.pcd"));
  CHECK(FieldNames(snippet) ==
        std::vector<std::string>{"x", "y", "z", "inv_dist_std", "dist_std", "num_observations"});
  const geometry::TriangleMesh ply = geometry::ReadPly(out.File("p.ply"));
  REQUIRE(ply.vertices.size() == snippet.width);
  REQUIRE(snippet.width > 0);
  for (size_t i = 0; i < snippet.width; ++i) {
    CHECK(Value(snippet, i, 0) == ply.vertices[i].x());
    CHECK(Value(snippet, i, 2) == ply.vertices[i].z());
    CHECK(Value(snippet, i, 5) >= 1.0f);  // every point of P_t was observed in the snippet
  }
  CHECK(RunCommand(bin + "/nbv_scene snippet " + scene + " --index 1 --out " + out.File("p.xyz"),
                   &output) != 0);
  CHECK(output.find("p.xyz") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(out.File("p.xyz")));

  // nbv_label --dump and --store with depths; nbv_store export of P_t and the candidates' clouds.
  REQUIRE(RunCommand(bin + "/nbv_label --scene " + scene + " --snippets 1:2 --set mesh.cache_dir=" +
                         out.File("cache") + " --dump " + out.File("dump") +
                         " --dump-cloud-format pcd --out " + out.File("labels.jsonl") +
                         " --store " + out.File("store") + " --store-blocks depths",
                     &output) == 0);
  CHECK(LoadPcd(out.File("dump/points_000001.pcd")).width == snippet.width);
  const std::string key = std::filesystem::path(scene).filename().string() + "_000001";
  REQUIRE(RunCommand(bin + "/nbv_store export " + out.File("store") + " --key " + key + " --out " +
                         out.File("x") + " --cloud-format pcd --candidate-clouds",
                     &output) == 0);
  CHECK(LoadPcd(out.File("x/" + key + "_points.pcd")).width == snippet.width);
  std::ifstream labels_file(out.File("labels.jsonl"));
  std::string line;
  std::getline(labels_file, line);
  const nlohmann::json labels = nlohmann::json::parse(line);
  const nlohmann::json& candidates = labels.at("candidates");
  const pcl::PCLPointCloud2 centres = LoadPcd(out.File("x/" + key + "_candidates.pcd"));
  REQUIRE(centres.width == candidates.size());
  CHECK(FieldNames(centres) == std::vector<std::string>{"x", "y", "z", "rri"});
  for (size_t c = 0; c < candidates.size(); ++c) {
    // Every rendered pixel comes back (backprojection stride 1): |P_q| points.
    const pcl::PCLPointCloud2 cloud =
        LoadPcd(out.File("x/" + key + "_candidate_" + std::to_string(c) + ".pcd"));
    CHECK(cloud.width == candidates[c].at("num_points").get<size_t>());
    if (candidates[c].at("valid").get<bool>())
      CHECK(Value(centres, c, 3) == Approx(candidates[c].at("rri").get<double>()));
  }

  // A store without depths: candidate clouds are refused naming the key, nothing is written.
  REQUIRE(RunCommand(bin + "/nbv_label --scene " + scene + " --snippets 1:2 --set mesh.cache_dir=" +
                         out.File("cache") + " --store " + out.File("minimal"),
                     &output) == 0);
  CHECK(RunCommand(bin + "/nbv_store export " + out.File("minimal") + " --key " + key + " --out " +
                       out.File("y") + " --candidate-clouds",
                   &output) != 0);
  CHECK(output.find(key) != std::string::npos);
  CHECK(output.find("depths") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(out.File("y")));
}

TEST_CASE("Point filters: nbv_scene info and the store's manifest record what was removed",
          "[cli]") {
  TempDir out;
  const std::string scene = testing::SmallSyntheticScene();
  const std::string bin = testing::BinDir();
  const std::string filters =
      " --set snippets.filter.max_dist_std=0.05 --set snippets.filter.statistical_k=10 "
      "--set snippets.filter.radius_m=0.1 --set snippets.filter.voxel_m=0.05";
  std::string output;
  REQUIRE(RunCommand(bin + "/nbv_scene info " + scene + filters, &output, false) == 0);
  const nlohmann::json info = nlohmann::json::parse(output);
  const nlohmann::json& report = info.at("point_filter");
  CHECK(report.at("input") == info.at("points"));
  for (const char* stage : {"removed_dist_std", "removed_statistical", "removed_voxel"})
    CHECK(report.at(stage).get<int>() > 0);
  CHECK(info.at("warnings").dump().find("point filters removed") != std::string::npos);
  REQUIRE(RunCommand(bin + "/nbv_scene info " + scene, &output, false) == 0);
  CHECK(nlohmann::json::parse(output).at("point_filter").is_null());

  REQUIRE(RunCommand(bin + "/nbv_label --scene " + scene + " --snippets 0:3 --set mesh.cache_dir=" +
                         out.File("cache") + filters + " --out " + out.File("f/labels.jsonl") +
                         " --store " + out.File("filtered"),
                     &output) == 0);
  REQUIRE(RunCommand(bin + "/nbv_label --scene " + scene +
                         " --snippets 0:3 --set mesh.cache_dir=" + out.File("cache") + " --out " +
                         out.File("raw/labels.jsonl") + " --store " + out.File("raw"),
                     &output) == 0);
  const nlohmann::json manifest =
      nlohmann::json::parse(nbv::ReadFile(out.File("filtered/manifest.json")));
  const std::string scene_id = std::filesystem::path(scene).filename().string();
  CHECK(manifest.at("scene_point_filter").at(scene_id) == report);
  CHECK_FALSE(nlohmann::json::parse(nbv::ReadFile(out.File("raw/manifest.json")))
                  .contains("scene_point_filter"));
  CHECK(RunCommand(bin + "/nbv_store verify " + out.File("filtered"), &output) == 0);
  // Every labels line carries the report; filtered snippets have fewer points than raw ones.
  std::ifstream filtered_lines(out.File("f/labels.jsonl")), raw_lines(out.File("raw/labels.jsonl"));
  std::string filtered_line, raw_line;
  int lines = 0;
  while (std::getline(filtered_lines, filtered_line) && std::getline(raw_lines, raw_line)) {
    const nlohmann::json filtered = nlohmann::json::parse(filtered_line);
    const nlohmann::json raw = nlohmann::json::parse(raw_line);
    CHECK(filtered.at("point_filter") == report);
    CHECK_FALSE(raw.contains("point_filter"));
    CHECK(filtered.at("num_semidense_points").get<int>() <
          raw.at("num_semidense_points").get<int>());
    ++lines;
  }
  CHECK(lines == 3);
  // A bad filter value is refused naming the parameter.
  CHECK(RunCommand(bin + "/nbv_scene info " + scene + " --set snippets.filter.voxel_m=-1",
                   &output) != 0);
  CHECK(output.find("voxel_m") != std::string::npos);
}

}  // namespace
}  // namespace nbv
