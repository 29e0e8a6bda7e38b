// SPDX-License-Identifier: Apache-2.0
#include "dataset/train_bins.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "store/store_info.h"
#include "util/errors.h"
#include "util/sha256.h"

namespace nbv::dataset {

oracle::RriBinner FitBinsOnTrain(const store::StoreReader& reader, int num_classes) {
  return FitBins(reader, reader.Split("train"), num_classes);
}

oracle::RriBinner FitBins(const store::StoreReader& reader,
                          const std::vector<size_t>& positions,
                          int num_classes) {
  return FitBins(std::vector<const store::StoreReader*>{&reader}, {positions}, num_classes);
}

oracle::RriBinner FitBins(const std::vector<const store::StoreReader*>& readers,
                          const std::vector<std::vector<size_t>>& positions,
                          int num_classes) {
  std::vector<double> rris;
  for (size_t r = 0; r < readers.size(); ++r) {
    for (const size_t position : positions.at(r)) {
      const std::vector<double> values = store::ValidRris(readers[r]->Load(position));
      rris.insert(rris.end(), values.begin(), values.end());
    }
  }
  if (rris.empty()) {
    throw ConfigError(readers.front()->directory() +
                      ": the train split has no valid candidates to fit bins on");
  }
  return oracle::RriBinner::Fit(rris, num_classes);
}

std::vector<EntityTargets> EntityTargetsOf(const LabeledSnippet& labeled) {
  std::vector<EntityTargets> targets;
  const std::vector<oracle::CandidateLabel>& candidates = labeled.labels.candidates;
  for (size_t k = 0; k < labeled.labels.entities.size(); ++k) {
    const oracle::EntityLabel& entity = labeled.labels.entities[k];
    if (entity.status != oracle::EntityLabelStatus::kOk) continue;
    if (entity.candidates.size() != candidates.size()) {
      throw ConfigError("entity " + std::to_string(entity.entity.uid) + " has labels for " +
                        std::to_string(entity.candidates.size()) + " of " +
                        std::to_string(candidates.size()) + " candidates");
    }
    EntityTargets target;
    target.entity = k;
    for (size_t c = 0; c < candidates.size(); ++c) {
      const double rri = entity.candidates[c].rri;
      target.rri.push_back(rri);
      target.valid.push_back(
          candidates[c].valid && std::isfinite(candidates[c].rri) && std::isfinite(rri) &&
          entity.candidates[c].status != oracle::EntityLabelStatus::kCandidateInvalid);
    }
    targets.push_back(std::move(target));
  }
  return targets;
}

std::string BinsJsonWithProvenance(const oracle::RriBinner& binner,
                                   const store::StoreReader& reader,
                                   size_t samples,
                                   const std::vector<const store::StoreReader*>& extra_train) {
  nlohmann::json json = nlohmann::json::parse(binner.ToJson());
  json["fitted_on"] = {
      {"store_manifest_sha256", Sha256OfFile(reader.directory() + "/manifest.json")},
      {"split", "train"},
      {"samples", samples}};
  for (const store::StoreReader* extra : extra_train) {
    json["fitted_on"]["extra_store_manifest_sha256s"].push_back(
        Sha256OfFile(extra->directory() + "/manifest.json"));
  }
  return json.dump(2) + "\n";
}

}  // namespace nbv::dataset
