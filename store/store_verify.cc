// SPDX-License-Identifier: Apache-2.0
#include "store/store_verify.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "store/sample.h"
#include "store/sample_schema.h"
#include "store/store_reader.h"
#include "util/atomic_file.h"
#include "util/npy.h"
#include "util/sha256.h"
#include "util/tar_io.h"

namespace nbv::store {
namespace {

namespace fs = std::filesystem;

// Checks one sample's members against the schema; sizes N, C, F, H, W must agree across fields.
// Each member must be in the form the store's compression gives its block (StoredAsZstd).
void CheckSample(const std::string& shard,
                 const std::string& key,
                 const std::map<std::string, std::string>& members,
                 const std::vector<std::string>& blocks,
                 StoreCompression compression,
                 const nlohmann::json& scene_meshes,
                 const nlohmann::json& scene_point_filters,
                 std::vector<StoreProblem>* problems) {
  std::map<std::string, int64_t> sizes;
  for (const FieldSpec& field : SampleFields()) {
    const bool optional = IsOptionalBlock(field.block);
    const bool declared =
        !optional || std::find(blocks.begin(), blocks.end(), field.block) != blocks.end();
    const bool zstd = StoredAsZstd(field, compression);
    const std::string member = NpyMemberName(field.name, zstd);
    const std::string other = NpyMemberName(field.name, !zstd);
    if (members.count(other) > 0) {
      problems->push_back({shard,
                           key,
                           "member " + key + "." + other + ": the store's compression (" +
                               ToString(compression) + ") stores it as " + member});
      continue;
    }
    if (members.count(member) == 0) {
      if (declared) problems->push_back({shard, key, "missing member " + key + "." + member});
      continue;
    }
    try {
      const NpyArray array =
          ParseNpy(*NpyMemberBytes(members, field.name, key), key + "." + field.name + ".npy");
      if (array.descriptor != field.dtype) {
        problems->push_back(
            {shard,
             key,
             field.name + ": dtype " + array.descriptor + ", schema says " + field.dtype});
        continue;
      }
      if (array.shape.size() != field.shape.size()) {
        problems->push_back({shard,
                             key,
                             field.name + ": rank " + std::to_string(array.shape.size()) +
                                 ", schema says " + std::to_string(field.shape.size())});
        continue;
      }
      for (size_t d = 0; d < field.shape.size(); ++d) {
        const std::string& symbol = field.shape[d];
        const bool literal = std::isdigit(static_cast<unsigned char>(symbol[0])) != 0;
        const int64_t expected =
            literal ? std::stoll(symbol) : sizes.emplace(symbol, array.shape[d]).first->second;
        if (array.shape[d] != expected) {
          problems->push_back({shard,
                               key,
                               field.name + ": dimension " + symbol + " is " +
                                   std::to_string(array.shape[d]) + ", expected " +
                                   std::to_string(expected)});
        }
      }
    } catch (const std::exception& error) {
      problems->push_back({shard, key, error.what()});
    }
  }
  const auto meta = members.find("meta.json");
  if (meta == members.end()) {
    problems->push_back({shard, key, "missing member " + key + ".meta.json"});
    return;
  }
  const nlohmann::json parsed = nlohmann::json::parse(meta->second, nullptr, false);
  if (parsed.is_discarded() || !parsed.is_object()) {
    problems->push_back({shard, key, "meta.json is not valid JSON"});
  } else {
    const std::string scene_id = parsed.value("scene_id", "");
    if (!scene_meshes.contains(scene_id) ||
        scene_meshes.at(scene_id) != parsed.value("mesh_sha256", "")) {
      problems->push_back({shard,
                           key,
                           "labeled on a mesh other than the manifest's for scene '" + scene_id +
                               "' (scene_mesh_sha256)"});
    }
    const nlohmann::json no_filter;  // null: the filters were off
    const nlohmann::json& recorded =
        scene_point_filters.contains(scene_id) ? scene_point_filters.at(scene_id) : no_filter;
    if (parsed.value("point_filter", no_filter) != recorded) {
      problems->push_back({shard,
                           key,
                           "point_filter differs from the manifest's for scene '" + scene_id +
                               "' (scene_point_filter)"});
    }
  }
}

// The hash chain's split branch and every count the manifest states: each split file matches its
// SHA-256 in the manifest and lists exactly the index's keys of that split, and the manifest's
// sample and split counts are the index's.
void CheckSplitFiles(const std::string& directory,
                     const StoreReader& reader,
                     std::vector<StoreProblem>* problems) {
  const nlohmann::json& manifest = reader.manifest();
  std::map<std::string, std::string> listed;
  for (const IndexRecord& record : reader.records()) listed[record.split] += record.key + "\n";
  for (const char* split : {"train", "val", "test"}) {
    const std::string file = std::string("splits/") + split + ".txt";
    std::string content;
    try {
      content = ReadFile(directory + "/" + file);
    } catch (const std::exception&) {
      problems->push_back({"", "", file + " is missing"});
      continue;
    }
    const nlohmann::json entry = manifest.value("split_files", nlohmann::json::object())
                                     .value(split, nlohmann::json::object());
    if (Sha256Hex(content) != entry.value("sha256", ""))
      problems->push_back({"", "", file + " does not match its SHA-256 in the manifest"});
    if (content != listed[split])
      problems->push_back({"", "", file + " does not list the index's " + split + " keys"});
    const size_t in_index = std::count(listed[split].begin(), listed[split].end(), '\n');
    const nlohmann::json stated = manifest.at("splits").value(split, nlohmann::json(0));
    if (stated != in_index) {
      problems->push_back({"",
                           "",
                           std::string("the manifest counts ") + stated.dump() + " " + split +
                               " samples, the index " + std::to_string(in_index)});
    }
  }
  if (manifest.value("samples", nlohmann::json()) != reader.records().size()) {
    problems->push_back({"",
                         "",
                         "the manifest counts " +
                             manifest.value("samples", nlohmann::json()).dump() +
                             " samples, the index " + std::to_string(reader.records().size())});
  }
}

}  // namespace

std::vector<StoreProblem> VerifyStore(const std::string& directory) {
  std::vector<StoreProblem> problems;
  std::unique_ptr<StoreReader> reader;
  try {
    reader = std::make_unique<StoreReader>(directory);
  } catch (const std::exception& error) {
    return {{"", "", error.what()}};
  }
  const nlohmann::json& manifest = reader->manifest();
  for (const char* leftover : {"pending", "writing.json"}) {
    if (fs::exists(fs::path(directory) / leftover)) {
      problems.push_back({"",
                          "",
                          std::string(leftover) +
                              " left over from an interrupted finalise (opening the store with "
                              "its writer removes it)"});
    }
  }
  CheckSplitFiles(directory, *reader, &problems);
  std::map<std::string, const IndexRecord*> record_of;
  for (const IndexRecord& record : reader->records()) record_of[record.key] = &record;
  std::set<std::string> seen_keys;
  size_t samples = 0;
  const nlohmann::json scene_meshes = manifest.value("scene_mesh_sha256", nlohmann::json::object());
  const nlohmann::json scene_point_filters =
      manifest.value("scene_point_filter", nlohmann::json::object());
  for (const nlohmann::json& shard_entry : manifest.at("shards")) {
    const std::string name =
        fs::path(shard_entry.at("name").get<std::string>()).filename().string();
    const std::string path = directory + "/shards/" + name;
    if (!fs::is_regular_file(path)) {
      problems.push_back({name, "", "shard file is missing"});
      continue;
    }
    if (Sha256OfFile(path) != shard_entry.at("sha256").get<std::string>()) {
      problems.push_back(
          {name, "", "SHA-256 does not match the manifest (the shard was modified or truncated)"});
    }
    std::vector<std::pair<std::string, std::string>> members;
    std::vector<TarMember> listing;
    try {
      listing = ListTar(path);
      members = ReadTar(path);
    } catch (const std::exception& error) {
      problems.push_back({name, "", error.what()});
      continue;
    }
    std::map<std::string, std::map<std::string, std::string>> by_key;
    for (size_t m = 0; m < members.size(); ++m) {
      const std::string& member = members[m].first;
      const size_t dot = member.find('.');
      const std::string key = member.substr(0, dot),
                        field = dot == std::string::npos ? "" : member.substr(dot + 1);
      const auto record = record_of.find(key);
      if (record == record_of.end()) {
        problems.push_back({name, key, "member " + member + " belongs to no indexed sample"});
        continue;
      }
      if (record->second->shard != name)
        problems.push_back({name, key, "index places the sample in " + record->second->shard});
      const auto range = record->second->members.find(field);
      if (range == record->second->members.end() ||
          range->second.offset != listing[m].data_offset || range->second.size != listing[m].size) {
        problems.push_back({name, key, "member " + member + " is not where the index says"});
      } else if (Sha256Hex(members[m].second) != range->second.sha256) {
        problems.push_back({name, key, "member " + member + " does not match its SHA-256"});
      }
      if (!by_key[key].emplace(field, members[m].second).second)
        problems.push_back({name, key, "duplicate member " + member});
    }
    for (const auto& [key, fields] : by_key) {
      if (!seen_keys.insert(key).second)
        problems.push_back({name, key, "duplicate key: the sample is in two shards"});
      CheckSample(name,
                  key,
                  fields,
                  reader->blocks(),
                  reader->compression(),
                  scene_meshes,
                  scene_point_filters,
                  &problems);
      ++samples;
    }
    if (by_key.size() != shard_entry.value("samples", size_t{0})) {
      problems.push_back({name,
                          "",
                          "holds " + std::to_string(by_key.size()) +
                              " samples, the manifest says " +
                              shard_entry.value("samples", nlohmann::json(0)).dump()});
    }
  }
  for (const IndexRecord& record : reader->records()) {
    if (seen_keys.count(record.key) == 0)
      problems.push_back({record.shard, record.key, "indexed sample is in no shard"});
  }
  if (samples != manifest.value("samples", size_t{0})) {
    problems.push_back({"",
                        "",
                        "store holds " + std::to_string(samples) + " samples, the manifest says " +
                            manifest.value("samples", nlohmann::json(0)).dump()});
  }
  return problems;
}

}  // namespace nbv::store
