// SPDX-License-Identifier: Apache-2.0
#include "store/store_info.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "util/atomic_file.h"
#include "util/errors.h"
#include "util/sha256.h"
#include "util/statistics.h"

namespace nbv::store {

std::vector<double> ValidRris(const LoadedSample& sample) {
  const std::vector<double> rri = sample.Values<double>("rri");
  const std::vector<uint8_t> valid = sample.Values<uint8_t>("candidates_valid");
  if (valid.size() != rri.size()) {
    throw ParseError(
        sample.record.shard, 0, sample.record.key, "rri and candidates_valid differ in length");
  }
  std::vector<double> out;
  for (size_t i = 0; i < rri.size(); ++i) {
    if (valid[i] && std::isfinite(rri[i])) out.push_back(rri[i]);
  }
  return out;
}

std::string StoreInfoJson(const StoreReader& reader) {
  const nlohmann::json& manifest = reader.manifest();
  nlohmann::json info;
  info["directory"] = reader.directory();
  info["format_version"] = manifest.at("version");
  // The root of the hash chain (manifest -> index and split files -> shards and members): record
  // it where the store is published, and a copy can be checked against it.
  info["manifest_sha256"] = Sha256OfFile(reader.directory() + "/manifest.json");
  info["samples"] = reader.records().size();
  std::map<std::string, std::set<std::string>> scenes;
  std::map<std::string, size_t> samples;
  for (const IndexRecord& record : reader.records()) {
    scenes[record.split].insert(record.scene_id);
    ++samples[record.split];
  }
  for (const char* split : {"train", "val", "test"}) {
    info["splits"][split] = {{"samples", samples[split]}, {"scenes", scenes[split].size()}};
  }
  std::set<std::string> all_scenes;
  for (const IndexRecord& record : reader.records()) all_scenes.insert(record.scene_id);
  info["scenes"] = all_scenes.size();
  nlohmann::json fields = nlohmann::json::array();
  for (const nlohmann::json& field : manifest.at("schema")) {
    fields.push_back(field.at("name").get<std::string>() + " " +
                     field.at("dtype").get<std::string>() + " " + field.at("shape").dump());
  }
  info["fields"] = fields;
  info["blocks"] = reader.blocks();
  int64_t bytes = 0;
  for (const nlohmann::json& shard : manifest.at("shards"))
    bytes += shard.at("bytes").get<int64_t>();
  info["bytes"] = bytes;
  info["bytes_per_sample"] =
      reader.records().empty() ? 0 : bytes / static_cast<int64_t>(reader.records().size());
  std::vector<double> rris;
  size_t candidates = 0;
  for (size_t i = 0; i < reader.records().size(); ++i) {
    const std::vector<double> values = ValidRris(reader.Load(i));
    candidates += values.size();
    rris.insert(rris.end(), values.begin(), values.end());
  }
  std::sort(rris.begin(), rris.end());
  double mean = 0;
  for (const double r : rris) mean += r / std::max<size_t>(1, rris.size());
  info["rri"] = {{"valid_candidates", candidates},
                 {"mean", mean},
                 {"min", QuantileOfSorted(rris, 0.0)},
                 {"p10", QuantileOfSorted(rris, 0.1)},
                 {"median", QuantileOfSorted(rris, 0.5)},
                 {"p90", QuantileOfSorted(rris, 0.9)},
                 {"max", QuantileOfSorted(rris, 1.0)}};
  return info.dump(2);
}

}  // namespace nbv::store
