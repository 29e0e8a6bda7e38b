// SPDX-License-Identifier: Apache-2.0
// ATEK-EFM shards written by Debian's python3-torch following ATEK's own writer
// (tests/support/write_atek_shards.py), read by nbv_scene and nbv_label.
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/support/synthetic_scene.h"
#include "tests/support/temp_dir.h"

namespace nbv {
namespace {

using testing::RunCommand;
using testing::TempDir;

// Packs `scene` as ATEK shards in `out` (named like the scene: ids seed the candidates).
std::string WriteShards(const std::string& scene,
                        const std::string& out,
                        const char* corrupt = "") {
  const std::string dir = out + "/" + std::filesystem::path(scene).filename().string();
  std::string output;
  const int code = RunCommand("/usr/bin/python3 " + std::string(NBV_SOURCE_DIR) +
                                  "/tests/support/write_atek_shards.py " + scene + " " + dir +
                                  (*corrupt ? std::string(" --corrupt ") + corrupt : ""),
                              &output);
  INFO(output);
  REQUIRE(code == 0);
  return dir;
}

// A snippet's points as sorted rows (x, y, z, inv_dist_std, dist_std, num_observations).
std::vector<std::array<float, 6>> SnippetRows(const std::string& dir, const std::string& pcd) {
  std::string output;
  REQUIRE(RunCommand(testing::BinDir() + "/nbv_scene snippet " + dir + " --index 1 --out " + pcd,
                     &output) == 0);
  pcl::PCLPointCloud2 cloud;
  REQUIRE(pcl::io::loadPCDFile(pcd, cloud) == 0);
  REQUIRE(cloud.point_step == sizeof(std::array<float, 6>));
  std::vector<std::array<float, 6>> rows(cloud.width);
  std::memcpy(rows.data(), cloud.data.data(), cloud.data.size());
  std::sort(rows.begin(), rows.end());
  return rows;
}

std::vector<nlohmann::json> Lines(const std::string& path) {
  std::vector<nlohmann::json> lines;
  std::ifstream stream(path);
  for (std::string line; std::getline(stream, line);) lines.push_back(nlohmann::json::parse(line));
  return lines;
}

TEST_CASE("ATEK shards: nbv_scene and nbv_label read them, and label them as the ASE scene",
          "[cli]") {
  TempDir out;
  const std::string scene = testing::SmallSyntheticScene();
  const std::string atek = WriteShards(scene, out.File("atek"));
  const std::string mesh = " --mesh " + scene + "/scene_ply_" +
                           std::filesystem::path(scene).filename().string() + ".ply";
  std::string output;
  REQUIRE(RunCommand(testing::BinDir() + "/nbv_scene info " + atek + mesh, &output, false) == 0);
  const nlohmann::json info = nlohmann::json::parse(output);
  REQUIRE(RunCommand(testing::BinDir() + "/nbv_scene info " + scene, &output, false) == 0);
  const nlohmann::json ase = nlohmann::json::parse(output);
  CHECK(info.at("layout") == "atek");
  CHECK(info.at("snippets") == ase.at("snippets"));
  CHECK(info.at("frames") == ase.at("frames"));
  CHECK(info.at("point_source") == "observations");
  CHECK(info.at("cameras").at(0).at("width") == 240);
  // The EFM ground-truth boxes: the scene's objects, each class as often.
  REQUIRE(ase.at("entities").at("count").get<int>() > 0);
  CHECK(info.at("entities") == ase.at("entities"));

  // P_t: the same points with the same fields and observation counts.
  const auto ase_rows = SnippetRows(scene, out.File("ase.pcd"));
  const auto atek_rows = SnippetRows(atek, out.File("atek.pcd"));
  REQUIRE(ase_rows.size() > 100);
  CHECK(atek_rows == ase_rows);

  // Labels: the same candidates kept and rejected; RRIs equal up to ATEK's float32 poses.
  const std::string label =
      testing::BinDir() + "/nbv_label --set mesh.cache_dir=" + out.File("cache") + " --scene ";
  REQUIRE(RunCommand(label + scene + " --out " + out.File("ase.jsonl"), &output) == 0);
  REQUIRE(RunCommand(label + atek + mesh + " --out " + out.File("atek.jsonl"), &output) == 0);
  const auto ase_labels = Lines(out.File("ase.jsonl"));
  const auto atek_labels = Lines(out.File("atek.jsonl"));
  REQUIRE(ase_labels.size() == atek_labels.size());
  REQUIRE_FALSE(ase_labels.empty());
  for (size_t s = 0; s < ase_labels.size(); ++s) {
    const nlohmann::json& a = ase_labels[s];
    const nlohmann::json& b = atek_labels[s];
    CHECK(a.at("num_semidense_points") == b.at("num_semidense_points"));
    CHECK(a.at("valid") == b.at("valid"));
    CHECK(a.at("shell") == b.at("shell"));
    REQUIRE(a.at("candidates").size() == b.at("candidates").size());
    for (size_t c = 0; c < a.at("candidates").size(); ++c) {
      const nlohmann::json& ca = a.at("candidates")[c];
      const nlohmann::json& cb = b.at("candidates")[c];
      CHECK(ca.at("shell_index") == cb.at("shell_index"));
      if (ca.at("valid").get<bool>())
        CHECK(cb.at("rri").get<double>() ==
              Approx(ca.at("rri").get<double>()).epsilon(1e-3).margin(1e-6));
    }
  }
}

TEST_CASE("ATEK shards: a corrupt shard is refused naming the shard, the sample and the field",
          "[cli]") {
  TempDir out;
  const std::string scene = testing::SmallSyntheticScene();
  const std::vector<std::pair<const char*, const char*>> cases = {
      {"missing", "mtd#ts_world_device.pth"},
      {"dtype", "mtd#capture_timestamps_ns.pth"},
      {"shape", "msdpd#points_world_lengths.pth"},
      {"nan_pose", "mtd#ts_world_device.pth"},
      {"truncate", ""}};
  for (const auto& [kind, field] : cases) {
    INFO(kind);
    const std::string atek = WriteShards(scene, out.File(kind), kind);
    std::string output;
    CHECK(RunCommand(testing::BinDir() + "/nbv_scene info " + atek, &output) != 0);
    INFO(output);
    CHECK(output.find("shards-0000.tar") != std::string::npos);
    if (*field != '\0') {
      CHECK(output.find("AtekDataSample_000000") != std::string::npos);
      CHECK(output.find(field) != std::string::npos);
    }
  }
}

}  // namespace
}  // namespace nbv
