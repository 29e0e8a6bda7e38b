// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include "oracle/rri_binning.h"
#include "store/store_reader.h"

namespace nbv::store {

// JSON summary of a store (`nbv_store info`): samples per split, scenes per split, fields with
// dtype and shape, bytes (total and per sample), and RRI statistics over valid candidates.
std::string StoreInfoJson(const StoreReader& reader);

// Fits the ordinal bins on the valid candidate RRIs of the train split only (paper VI-F; the
// original also fits on validation data). Throws std::runtime_error for an empty train split.
oracle::RriBinner FitBinsOnTrain(const StoreReader& reader, int num_classes);

// The bins as JSON with the store they were fitted on (manifest SHA-256, split, sample count).
std::string BinsJsonWithProvenance(const oracle::RriBinner& binner, const StoreReader& reader);

// Writes one sample for inspection: <out>/<key>_points.ply (P_t), <key>_candidates.ply
// (candidate centres with rri), <key>_meta.json.
void ExportSample(const StoreReader& reader, const std::string& key, const std::string& out_dir);

}  // namespace nbv::store
