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
  std::vector<double> rris;
  for (const size_t position : positions) {
    const std::vector<double> values = store::ValidRris(reader.Load(position));
    rris.insert(rris.end(), values.begin(), values.end());
  }
  if (rris.empty()) {
    throw ConfigError(reader.directory() +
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
                                   size_t samples) {
  nlohmann::json json = nlohmann::json::parse(binner.ToJson());
  json["fitted_on"] = {
      {"store_manifest_sha256", Sha256OfFile(reader.directory() + "/manifest.json")},
      {"split", "train"},
      {"samples", samples}};
  return json.dump(2) + "\n";
}

}  // namespace nbv::dataset
