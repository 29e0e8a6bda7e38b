// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include "oracle/rri_binning.h"
#include "store/store_reader.h"

namespace nbv::dataset {

// Fits the ordinal bins on the valid candidate RRIs of the train split only (paper VI-F; the
// original also fits on validation data). Throws ConfigError for an empty train split.
oracle::RriBinner FitBinsOnTrain(const store::StoreReader& reader, int num_classes);

// The bins as JSON with the store they were fitted on (manifest SHA-256, split, sample count).
std::string BinsJsonWithProvenance(const oracle::RriBinner& binner,
                                   const store::StoreReader& reader);

}  // namespace nbv::dataset
