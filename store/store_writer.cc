// SPDX-License-Identifier: Apache-2.0
#include "store/store_writer.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "store/sample.h"
#include "store/sample_schema.h"
#include "store/store_reader.h"
#include "util/atomic_file.h"
#include "util/check.h"
#include "util/errors.h"
#include "util/sha256.h"
#include "util/tar_io.h"

namespace nbv::store {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr char kPending[] = "pending";
constexpr char kWriting[] = "writing.json";
constexpr char kManifest[] = "manifest.json";

json OptionsJson(const StoreOptions& o) {
  return {{"samples_per_shard", o.samples_per_shard},
          {"split_policy",
           {{"level", ToString(o.split_level)},
            {"hash", "sha256('split|' + (scene id or key)), first 52 bits as a fraction"},
            {"train", o.train_fraction},
            {"val", o.val_fraction},
            {"test", 1.0 - o.train_fraction - o.val_fraction}}},
          {"blocks", o.blocks},
          {"compression", ToString(o.compression)},
          {"signatures", o.signatures}};
}

json SchemaJson(const std::vector<std::string>& blocks, StoreCompression compression) {
  json fields = json::array();
  for (const FieldSpec& field : SampleFields()) {
    const bool optional = IsOptionalBlock(field.block);
    if (optional && std::find(blocks.begin(), blocks.end(), field.block) == blocks.end()) continue;
    fields.push_back(
        {{"name", field.name},
         {"member", "<key>." + NpyMemberName(field.name, StoredAsZstd(field, compression))},
         {"dtype", field.dtype},
         {"shape", field.shape},
         {"block", field.block},
         {"description", field.description}});
  }
  fields.push_back(
      {{"name", "meta"},
       {"member", "<key>.meta.json"},
       {"dtype", "json"},
       {"shape", json::array()},
       {"block", "meta"},
       {"description", "ids, camera, CD before, shell counts, per-candidate reasons"}});
  return fields;
}

std::string PendingPath(const std::string& directory, const std::string& key) {
  return directory + "/" + kPending + "/" + key + ".tar";
}

}  // namespace

bool IsFinalizedStore(const std::string& directory) {
  return fs::is_regular_file(fs::path(directory) / kManifest);
}

StoreWriter::StoreWriter(const std::string& directory, const StoreOptions& options)
    : directory_(directory), options_(options) {
  std::string error;
  if (!options.Check(&error)) throw ConfigError(error);
  fs::path normal = fs::path(directory).lexically_normal();
  if (!normal.has_filename()) normal = normal.parent_path();  // "out/store/" -> "out/store"
  if (normal.has_parent_path()) fs::create_directories(normal.parent_path());
  lock_ = std::make_unique<FileLock>(normal.string() + ".lock", "store " + directory);
  for (const std::string& block : options.blocks) {
    if (std::find(OptionalBlocks().begin(), OptionalBlocks().end(), block) ==
        OptionalBlocks().end()) {
      throw ConfigError("unknown optional store block '" + block + "'");
    }
  }
  const json wanted = {
      {"format", "nbv-store"}, {"version", kStoreFormatVersion}, {"options", OptionsJson(options)}};
  if (IsFinalizedStore(directory)) {
    OpenFinalized(wanted);
    return;
  }
  const fs::path writing = fs::path(directory) / kWriting;
  if (fs::exists(writing)) {
    const json existing = json::parse(ReadFile(writing.string()));
    if (existing.value("version", json()) != wanted["version"]) {
      throw ConfigError(directory + " was started by store format version " +
                        existing.value("version", json()).dump() + ", this is version " +
                        std::to_string(kStoreFormatVersion) +
                        ": finish it with that version of the tools or write a new store");
    }
    if (existing != wanted) {
      std::string differs = "options";
      for (const auto& [name, value] : wanted["options"].items()) {
        if (existing["options"][name] != value) differs = name;
      }
      throw ConfigError(directory + " was started with other '" + differs + "' (" +
                        existing["options"][differs].dump() +
                        "); resume it with the same configuration or write a new store");
    }
  } else {
    if (fs::exists(directory) && !fs::is_empty(directory)) {
      throw ConfigError(directory + " exists and is not a store; choose a new directory");
    }
    fs::create_directories(fs::path(directory) / kPending);
    WriteFileAtomically(writing.string(), wanted.dump(2) + "\n");
  }
  for (const fs::directory_entry& entry : fs::directory_iterator(fs::path(directory) / kPending)) {
    const std::string name = entry.path().filename().string();
    if (name.find(".tmp.") != std::string::npos) {
      fs::remove(entry.path());  // a write that never completed: the sample was not stored
    } else if (entry.path().extension() == ".tar") {
      stored_.insert(entry.path().stem().string());
    }
  }
}

void StoreWriter::OpenFinalized(const json& wanted) {
  const fs::path root(directory_);
  const json manifest = json::parse(ReadFile((root / kManifest).string()));
  for (const char* field : {"format", "version"}) {
    if (manifest.value(field, json()) != wanted[field]) {
      throw ConfigError(directory_ + " is a finalised store of another " + field +
                        "; stores are immutable: write a new one");
    }
  }
  for (const auto& [name, value] : wanted["options"].items()) {
    if (manifest["options"].value(name, json()) != value) {
      throw ConfigError(directory_ + " is a finalised store written with other '" + name + "' (" +
                        manifest["options"].value(name, json()).dump() +
                        "); stores are immutable: write a new one");
    }
  }
  // The manifest is the commit point: what a finalise killed after it left behind is cleaned up.
  fs::remove_all(root / kPending);
  fs::remove(root / kWriting);
  const StoreReader reader(directory_);
  for (const IndexRecord& record : reader.records()) stored_.insert(record.key);
  const json scene_meshes = manifest.value("scene_mesh_sha256", json::object());
  for (const auto& [scene_id, mesh] : scene_meshes.items())
    scene_meshes_[scene_id] = mesh.get<std::string>();
  finalized_.emplace();
  finalized_->samples = manifest.at("samples").get<size_t>();
  finalized_->shards = manifest.at("shards").size();
  for (const auto& [split, count] : manifest.at("splits").items())
    finalized_->per_split[split] = count.get<size_t>();
}

std::string StoreWriter::SceneMeshSha256(const std::string& scene_id) {
  if (const auto known = scene_meshes_.find(scene_id); known != scene_meshes_.end())
    return known->second;
  if (finalized_) return "";  // OpenFinalized read every scene's from the manifest
  // A key of this scene is the scene id, '_' and the snippet index's digits.
  for (auto it = stored_.lower_bound(scene_id + "_"); it != stored_.end(); ++it) {
    const std::string& key = *it;
    if (key.compare(0, scene_id.size() + 1, scene_id + "_") != 0) break;
    const std::string index = key.substr(scene_id.size() + 1);
    if (index.empty() || index.find_first_not_of("0123456789") != std::string::npos) continue;
    for (const auto& [name, bytes] : ReadTar(PendingPath(directory_, key))) {
      if (name == key + ".meta.json")
        return scene_meshes_[scene_id] = json::parse(bytes).value("mesh_sha256", "");
    }
    throw ParseError(PendingPath(directory_, key), "no member " + key + ".meta.json");
  }
  return "";
}

void StoreWriter::CheckSceneMesh(const std::string& scene_id,
                                 const std::string& mesh_sha256,
                                 const std::string& what) {
  if (mesh_sha256.empty()) return;
  const std::string stored = SceneMeshSha256(scene_id);
  if (!stored.empty() && stored != mesh_sha256) {
    throw ConfigError(directory_ + ": scene '" + scene_id + "': " + what +
                      " was labeled on the mesh " + mesh_sha256.substr(0, 12) +
                      "..., the store's samples of this scene on " + stored.substr(0, 12) +
                      "...: two scenes share this id; give them distinct ids or write a new store");
  }
  scene_meshes_.emplace(scene_id, mesh_sha256);
}

bool StoreWriter::Add(const Sample& sample) {
  if (const auto meta = sample.members.find(sample.key + ".meta.json");
      meta != sample.members.end()) {
    CheckSceneMesh(sample.scene_id, json::parse(meta->second).value("mesh_sha256", ""), sample.key);
  }
  if (Contains(sample.key)) return false;
  if (finalized_) {
    throw ConfigError(directory_ + " is a finalised store without " + sample.key +
                      "; stores are immutable: write a new one");
  }
  const Sample stored = CompressMembers(sample, options_.compression);
  std::vector<std::pair<std::string, std::string>> members(stored.members.begin(),
                                                           stored.members.end());
  WriteTar(PendingPath(directory_, sample.key), members);  // durable once this returns
  stored_.insert(sample.key);
  return true;
}

FinalizeSummary StoreWriter::Finalize() {
  if (finalized_) return *finalized_;
  const auto start = std::chrono::steady_clock::now();
  const fs::path root(directory_);
  fs::remove_all(root /
                 "shards");  // leftovers of an interrupted Finalize are rebuilt from pending/
  fs::create_directories(root / "shards");
  fs::create_directories(root / "splits");
  FinalizeSummary summary;
  json shards = json::array();
  std::string index;
  std::map<std::string, std::string> split_lists;
  std::map<std::string, std::pair<std::string, std::string>> scene_meshes;  // -> (sha256, key)
  std::map<std::string, json> scene_point_filters;
  std::vector<std::string> keys(stored_.begin(), stored_.end());  // sorted
  for (size_t first = 0; first < keys.size(); first += options_.samples_per_shard) {
    char name[32];
    std::snprintf(name, sizeof(name), "shard-%06zu.tar", shards.size());
    std::vector<std::pair<std::string, std::string>> members;
    std::vector<json> records;
    const size_t last = std::min(keys.size(), first + options_.samples_per_shard);
    for (size_t k = first; k < last; ++k) {
      const auto sample_members = ReadTar(PendingPath(directory_, keys[k]));
      const auto meta_member =
          std::find_if(sample_members.begin(), sample_members.end(), [&](const auto& m) {
            return m.first == keys[k] + ".meta.json";
          });
      if (meta_member == sample_members.end())
        throw ParseError(PendingPath(directory_, keys[k]), "no member " + keys[k] + ".meta.json");
      const json meta = json::parse(meta_member->second);
      const std::string scene_id = meta.at("scene_id");
      // One scene id, one mesh: samples of one id labeled on two meshes mean two scenes share the
      // id, and half of them would carry RRIs of the other's geometry.
      const std::string mesh = meta.value("mesh_sha256", "");
      const auto [known, added] = scene_meshes.emplace(scene_id, std::make_pair(mesh, keys[k]));
      if (!added && known->second.first != mesh) {
        throw ConfigError(
            "scene '" + scene_id + "' has samples labeled on two different meshes (" +
            known->second.first.substr(0, 12) + "... in " + known->second.second + ", " +
            mesh.substr(0, 12) + "... in " + keys[k] +
            "): two scenes share this id; give them distinct ids and write a new store");
      }
      // What the point filters removed is a fact of the scene: every sample carries the same.
      if (meta.contains("point_filter")) {
        const auto [filter, first_of_scene] =
            scene_point_filters.emplace(scene_id, meta.at("point_filter"));
        if (!first_of_scene && filter->second != meta.at("point_filter"))
          throw ConfigError("scene '" + scene_id +
                            "' has samples with different point_filter "
                            "reports (" +
                            keys[k] + "): labeled with different filters?");
      }
      const std::string split = SplitOf(options_, scene_id, keys[k]);
      records.push_back({{"key", keys[k]},
                         {"scene_id", scene_id},
                         {"snippet_id", meta.at("snippet_id")},
                         {"split", split},
                         {"shard", name},
                         {"members", json::object()}});
      split_lists[split] += keys[k] + "\n";
      ++summary.per_split[split];
      members.insert(members.end(), sample_members.begin(), sample_members.end());
    }
    const std::string shard_path = (root / "shards" / name).string();
    const std::vector<TarMember> listing = WriteTar(shard_path, members);
    size_t record = 0;
    for (size_t m = 0; m < listing.size(); ++m) {
      const TarMember& member = listing[m];
      NBV_CHECK(member.name == members[m].first) << "tar listing out of order at " << member.name;
      while (member.name.rfind(records[record]["key"].get<std::string>() + ".", 0) != 0) ++record;
      const std::string field =
          member.name.substr(records[record]["key"].get<std::string>().size() + 1);
      records[record]["members"][field] = {
          member.data_offset, member.size, Sha256Hex(members[m].second)};
    }
    for (const json& r : records) index += r.dump() + "\n";
    shards.push_back({{"name", std::string("shards/") + name},
                      {"sha256", Sha256OfFile(shard_path)},
                      {"samples", records.size()},
                      {"bytes", fs::file_size(shard_path)}});
  }
  WriteFileAtomically((root / "index.jsonl").string(), index);
  json split_files = json::object();
  for (const char* split : {"train", "val", "test"}) {
    WriteFileAtomically((root / "splits" / (std::string(split) + ".txt")).string(),
                        split_lists[split]);
    split_files[split] = {{"path", "splits/" + std::string(split) + ".txt"},
                          {"sha256", Sha256Hex(split_lists[split])}};
  }
  char host[256] = "";
  gethostname(host, sizeof(host) - 1);
  const std::time_t now = std::time(nullptr);
  char created[32];
  std::strftime(created, sizeof(created), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  WriteFileAtomically(
      (root / "provenance.json").string(),
      json{{"created_utc", created},
           {"host", host},
           {"finalize_seconds",
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()}}
              .dump(2) +
          "\n");
  json meshes = json::object();
  for (const auto& [scene_id, mesh] : scene_meshes) meshes[scene_id] = mesh.first;
  json point_filters = json::object();
  for (const auto& [scene_id, filter] : scene_point_filters) point_filters[scene_id] = filter;
  json counts = json::object();
  for (const auto& [split, n] : summary.per_split) counts[split] = n;
  json manifest = {{"format", "nbv-store"},
                   {"version", kStoreFormatVersion},
                   {"options", OptionsJson(options_)},
                   {"schema", SchemaJson(options_.blocks, options_.compression)},
                   {"samples", keys.size()},
                   {"splits", counts},
                   {"index", "index.jsonl"},
                   {"index_sha256", Sha256Hex(index)},
                   {"split_files", split_files},
                   {"scene_mesh_sha256", meshes},
                   {"shards", shards}};
  if (!point_filters.empty()) manifest["scene_point_filter"] = point_filters;
  WriteFileAtomically((root / kManifest).string(), manifest.dump(2) + "\n");  // the commit point
  fs::remove_all(root / kPending);
  fs::remove(root / kWriting);
  summary.samples = keys.size();
  summary.shards = shards.size();
  finalized_ = summary;
  return summary;
}

}  // namespace nbv::store
