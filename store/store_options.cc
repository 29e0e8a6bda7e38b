// SPDX-License-Identifier: Apache-2.0
#include "store/store_options.h"

#include <stdexcept>

#include "store/sample_schema.h"
#include "util/csv_reader.h"
#include "util/errors.h"
#include "util/options_check.h"
#include "util/sha256.h"

namespace nbv::store {

const EnumNames<SplitLevel>& SplitLevelNames() {
  static const EnumNames<SplitLevel> kNames(
      "split level", {{SplitLevel::kScene, "scene"}, {SplitLevel::kSnippet, "snippet"}});
  return kNames;
}

std::string ToString(SplitLevel level) { return SplitLevelNames().Name(level); }

SplitLevel SplitLevelFromString(const std::string& name) { return SplitLevelNames().Parse(name); }

const EnumNames<StoreCompression>& StoreCompressionNames() {
  static const EnumNames<StoreCompression> kNames(
      "store compression", {{StoreCompression::kNone, "none"}, {StoreCompression::kZstd, "zstd"}});
  return kNames;
}

std::string ToString(StoreCompression compression) {
  return StoreCompressionNames().Name(compression);
}

bool StoreOptions::Check(std::string* error) const {
  return OptionsCheck("StoreOptions", error)
      .Require(samples_per_shard >= 1, "samples_per_shard", ">= 1", samples_per_shard)
      .Require(train_fraction >= 0 && val_fraction >= 0 && train_fraction + val_fraction <= 1,
               "train_fraction, val_fraction",
               "both >= 0 and train + val <= 1",
               train_fraction,
               val_fraction)
      .ok();
}

void RegisterParameters(StoreOptions* o, ParameterSet* p) {
  p->Add("store.samples_per_shard", &o->samples_per_shard, "samples per tar shard");
  p->AddEnum(
      "store.split_level",
      &o->split_level,
      SplitLevelNames(),
      "scene: scene-disjoint splits (default); snippet: per-sample, as the original (leaky)");
  p->Add("store.train_fraction", &o->train_fraction, "fraction of scenes (or samples) in train");
  p->Add("store.val_fraction", &o->val_fraction, "fraction in val; the rest is test");
  p->AddText(
      "store.blocks",
      [o] {
        std::string text;
        for (const std::string& block : o->blocks) text += (text.empty() ? "" : ",") + block;
        return text;
      },
      [o](const std::string& text) {
        std::vector<std::string> blocks;
        for (const std::string& block : SplitList(text)) {
          if (!IsOptionalBlock(block)) {
            throw std::invalid_argument(
                "'" + block + "' is not an optional block (depths, vin_features, entities)");
          }
          blocks.push_back(block);
        }
        o->blocks = blocks;
      },
      {},
      "optional blocks to materialise, comma-separated: depths, vin_features, entities (none by "
      "default)");
  p->AddEnum("store.compression",
             &o->compression,
             StoreCompressionNames(),
             "zstd (default): the depths and vin_features members as zstd frames (.npy.zst), "
             "about 25x smaller; none: plain .npy");
}

std::string SplitOf(const StoreOptions& options,
                    const std::string& scene_id,
                    const std::string& key) {
  const std::string hash =
      Sha256Hex("split|" + (options.split_level == SplitLevel::kScene ? scene_id : key));
  const double u = static_cast<double>(std::stoull(hash.substr(0, 13), nullptr, 16)) /
                   static_cast<double>(1ull << 52);
  if (u < options.train_fraction) return "train";
  if (u < options.train_fraction + options.val_fraction) return "val";
  return "test";
}

}  // namespace nbv::store
