// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include "dataset/labeled_sample.h"
#include "oracle/rri_binning.h"
#include "store/store_reader.h"

namespace nbv::dataset {

// Fits the ordinal bins on the valid candidate RRIs of the train split only (paper VI-F; the
// original also fits on validation data). Throws ConfigError for an empty train split.
oracle::RriBinner FitBinsOnTrain(const store::StoreReader& reader, int num_classes);
// The same on the samples at `positions` (a subset of the train split, for a learning curve).
oracle::RriBinner FitBins(const store::StoreReader& reader,
                          const std::vector<size_t>& positions,
                          int num_classes);
// The same on the samples at positions[i] of readers[i], all together (a run trained on extra
// stores beside its main one).
oracle::RriBinner FitBins(const std::vector<const store::StoreReader*>& readers,
                          const std::vector<std::vector<size_t>>& positions,
                          int num_classes);

// The RRI_e targets of one labeled entity (docs/entities.md, "The entity VIN"): per candidate its
// RRI_e, and whether it is a target: a candidate whose scene label is valid (one that misses the
// entity is a target with RRI_e = 0). Only entities labeled kOk have targets.
struct EntityTargets {
  size_t entity = 0;  // index in the snippet's entity labels
  std::vector<double> rri;
  std::vector<bool> valid;
};
std::vector<EntityTargets> EntityTargetsOf(const LabeledSnippet& labeled);

// The bins as JSON with the store they were fitted on (manifest SHA-256, split, and how many of
// its train samples: all, or a subset's, plus every sample of the extra training stores, whose
// manifests' SHA-256 are listed too).
std::string BinsJsonWithProvenance(const oracle::RriBinner& binner,
                                   const store::StoreReader& reader,
                                   size_t samples,
                                   const std::vector<const store::StoreReader*>& extra_train = {});

}  // namespace nbv::dataset
