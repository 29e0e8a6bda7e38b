// SPDX-License-Identifier: Apache-2.0
#include "dataset/train_bins.h"

#include <nlohmann/json.hpp>

#include "store/store_info.h"
#include "util/errors.h"
#include "util/sha256.h"

namespace nbv::dataset {

oracle::RriBinner FitBinsOnTrain(const store::StoreReader& reader, int num_classes) {
  std::vector<double> rris;
  for (const size_t position : reader.Split("train")) {
    const std::vector<double> values = store::ValidRris(reader.Load(position));
    rris.insert(rris.end(), values.begin(), values.end());
  }
  if (rris.empty()) {
    throw ConfigError(reader.directory() +
                      ": the train split has no valid candidates to fit bins on");
  }
  return oracle::RriBinner::Fit(rris, num_classes);
}

std::string BinsJsonWithProvenance(const oracle::RriBinner& binner,
                                   const store::StoreReader& reader) {
  nlohmann::json json = nlohmann::json::parse(binner.ToJson());
  json["fitted_on"] = {
      {"store_manifest_sha256", Sha256OfFile(reader.directory() + "/manifest.json")},
      {"split", "train"},
      {"samples", reader.Split("train").size()}};
  return json.dump(2) + "\n";
}

}  // namespace nbv::dataset
