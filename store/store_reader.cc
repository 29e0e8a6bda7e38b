// SPDX-License-Identifier: Apache-2.0
#include "store/store_reader.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "store/sample.h"
#include "store/sample_schema.h"
#include "util/atomic_file.h"
#include "util/errors.h"
#include "util/sha256.h"

namespace nbv::store {
namespace {

// An integer of a JSON record, refused (ParseError naming file, line and field) unless it is an
// integer JSON number in [min, max]: nlohmann converts a float such as 6.7e98 by a cast, which is
// undefined beyond the target's range (found by the store_manifest fuzzer).
int64_t IntegerField(const nlohmann::json& value,
                     const std::string& field,
                     const std::string& path,
                     int64_t line,
                     int64_t min,
                     int64_t max) {
  const bool in_range =
      value.is_number_integer() &&
      (value.is_number_unsigned() ? value.get<uint64_t>() <= static_cast<uint64_t>(max)
                                  : value.get<int64_t>() >= min && value.get<int64_t>() <= max);
  if (!in_range) {
    throw ParseError(path,
                     line,
                     field,
                     "expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) +
                         "], got " + value.dump());
  }
  return value.get<int64_t>();
}

// A shard opened once per sample: its members are read with one pread each.
class ShardFile {
 public:
  explicit ShardFile(const std::string& path) : path_(path), fd_(::open(path.c_str(), O_RDONLY)) {
    if (fd_ < 0) throw ParseError(path, std::string("cannot open: ") + std::strerror(errno));
    struct stat status {};
    if (::fstat(fd_, &status) != 0) {
      ::close(fd_);
      throw ParseError(path, std::string("cannot stat: ") + std::strerror(errno));
    }
    size_ = status.st_size;
  }
  ~ShardFile() { ::close(fd_); }
  ShardFile(const ShardFile&) = delete;
  ShardFile& operator=(const ShardFile&) = delete;

  // The member's bytes, read only once they are known to lie inside the shard (an index edited to
  // a huge size must not allocate it), and checked against their SHA-256.
  std::string ReadMember(const IndexRecord& record, const std::string& field) const {
    const MemberRange& range = record.members.at(field);
    const std::string what = record.key + "." + field;
    if (range.offset < 0 || range.size < 0 || range.offset > size_ ||
        range.size > size_ - range.offset) {
      throw ParseError(path_,
                       0,
                       what,
                       "bytes " + std::to_string(range.offset) + "+" + std::to_string(range.size) +
                           " lie outside the shard (truncated shard or edited index)");
    }
    std::string bytes(static_cast<size_t>(range.size), '\0');
    if (::pread(fd_, bytes.data(), bytes.size(), range.offset) != range.size)
      throw ParseError(path_, 0, what, "short read at offset " + std::to_string(range.offset));
    if (Sha256Hex(bytes) != range.sha256)
      throw ParseError(path_, 0, what, "SHA-256 does not match the index (the shard was modified)");
    return bytes;
  }

 private:
  std::string path_;
  int fd_;
  int64_t size_ = 0;
};

bool IsSha256Hex(const std::string& text) {
  return text.size() == 64 && std::all_of(text.begin(), text.end(), [](char c) {
           return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
         });
}

}  // namespace

NpyArray LoadedSample::Array(const std::string& field) const {
  const std::string where = record.shard + ":" + record.key;
  const std::optional<std::string> bytes = NpyMemberBytes(members, field, where);
  if (!bytes) throw ParseError(record.shard, 0, record.key, "no member '" + field + ".npy'");
  return ParseNpy(*bytes, where + "." + field + ".npy");
}

bool LoadedSample::Has(const std::string& field) const {
  return members.count(NpyMemberName(field, false)) > 0 ||
         members.count(NpyMemberName(field, true)) > 0;
}

const std::string& LoadedSample::Meta() const {
  const auto it = members.find("meta.json");
  if (it == members.end()) throw ParseError(record.shard, 0, record.key, "no member 'meta.json'");
  return it->second;
}

StoreReader::StoreReader(const std::string& directory) : directory_(directory) {
  const std::string manifest_path = directory + "/manifest.json";
  try {
    manifest_ = std::make_unique<nlohmann::json>(nlohmann::json::parse(ReadFile(manifest_path)));
  } catch (const nlohmann::json::exception& error) {
    throw ParseError(manifest_path, std::string("invalid JSON: ") + error.what());
  }
  const nlohmann::json& m = *manifest_;
  // A manifest edited into another shape is refused naming the file, not with JSON's own error.
  std::string index_sha256;
  try {
    if (m.value("format", "") != "nbv-store")
      throw ParseError(manifest_path, "not an nbv store manifest");
    const int version = m.contains("version")
                            ? static_cast<int>(IntegerField(
                                  m.at("version"), "version", manifest_path, 0, 0, INT32_MAX))
                            : -1;
    if (version < kOldestReadableStoreVersion || version > kStoreFormatVersion) {
      throw ParseError(manifest_path,
                       "store format version " + std::to_string(version) +
                           ", this build reads versions " +
                           std::to_string(kOldestReadableStoreVersion) + " to " +
                           std::to_string(kStoreFormatVersion) +
                           ": rebuild the store with this version of nbv_label --store");
    }
    for (const nlohmann::json& field : m.at("schema")) {
      const std::string name = field.at("name");
      if (name == "meta") continue;
      const auto known =
          std::find_if(SampleFields().begin(), SampleFields().end(), [&](const FieldSpec& f) {
            return f.name == name && f.dtype == field.at("dtype").get<std::string>() &&
                   f.shape == field.at("shape").get<std::vector<std::string>>();
          });
      if (known == SampleFields().end()) {
        throw ParseError(manifest_path,
                         0,
                         "schema." + name,
                         "field unknown to this build (or with another dtype/shape): rebuild the "
                         "store with this version of nbv_label --store");
      }
    }
    blocks_ = m.at("options").at("blocks").get<std::vector<std::string>>();
    if (m.at("options").contains("compression")) {
      const nlohmann::json& compression = m.at("options").at("compression");
      try {
        if (!compression.is_string()) throw ConfigError("not a name");
        compression_ = StoreCompressionNames().Parse(compression.get<std::string>());
      } catch (const ConfigError&) {
        throw ParseError(
            manifest_path,
            0,
            "options.compression",
            compression.dump() + " is not a compression this build reads (none, zstd)");
      }
    }
    index_sha256 = m.at("index_sha256").get<std::string>();
  } catch (const nlohmann::json::exception& error) {
    throw ParseError(manifest_path, std::string("not a valid store manifest: ") + error.what());
  }
  const std::string index_path = directory + "/index.jsonl";
  if (Sha256OfFile(index_path) != index_sha256) {
    throw ParseError(index_path,
                     "does not match its SHA-256 in the manifest (the index was modified)");
  }
  std::ifstream index(index_path);
  if (!index) throw ParseError(index_path, "cannot open");
  std::string line;
  for (int64_t number = 1; std::getline(index, line); ++number) {
    try {
      const nlohmann::json j = nlohmann::json::parse(line);
      IndexRecord record;
      record.key = j.at("key");
      record.scene_id = j.at("scene_id");
      record.snippet_id = static_cast<int>(
          IntegerField(j.at("snippet_id"), "snippet_id", index_path, number, INT32_MIN, INT32_MAX));
      record.split = j.at("split");
      record.shard = j.at("shard");
      for (const auto& [field, range] : j.at("members").items()) {
        if (!range.is_array() || range.size() != 3 || !IsSha256Hex(range.at(2)))
          throw ParseError(index_path, number, "members." + field, "not [offset, size, sha256]");
        record.members[field] = {
            IntegerField(range.at(0), "members." + field, index_path, number, 0, INT64_MAX),
            IntegerField(range.at(1), "members." + field, index_path, number, 0, INT64_MAX),
            range.at(2)};
      }
      if (!position_of_.emplace(record.key, records_.size()).second) {
        throw ParseError(index_path, number, "key", "duplicate key " + record.key);
      }
      records_.push_back(record);
    } catch (const nlohmann::json::exception& error) {
      throw ParseError(index_path, number, "", std::string("invalid record: ") + error.what());
    }
  }
}

StoreReader::~StoreReader() = default;

const nlohmann::json& StoreReader::manifest() const { return *manifest_; }

std::vector<size_t> StoreReader::Split(const std::string& split) const {
  std::vector<size_t> positions;
  for (size_t i = 0; i < records_.size(); ++i) {
    if (records_[i].split == split) positions.push_back(i);
  }
  return positions;
}

LoadedSample StoreReader::Load(size_t position) const {
  LoadedSample sample;
  sample.record = records_.at(position);
  const ShardFile shard(directory_ + "/shards/" + sample.record.shard);
  for (const auto& entry : sample.record.members)
    sample.members[entry.first] = shard.ReadMember(sample.record, entry.first);
  return sample;
}

LoadedSample StoreReader::Load(const std::string& key) const {
  const auto it = position_of_.find(key);
  if (it == position_of_.end())
    throw ConfigError("no sample with key '" + key + "' in " + directory_);
  return Load(it->second);
}

}  // namespace nbv::store
