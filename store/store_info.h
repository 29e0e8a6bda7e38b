// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

#include "store/store_reader.h"

namespace nbv::store {

// JSON summary of a store (`nbv_store info`): samples per split, scenes per split, fields with
// dtype and shape, bytes (total and per sample), and RRI statistics over valid candidates.
std::string StoreInfoJson(const StoreReader& reader);

// The RRIs of a sample's valid candidates (finite, candidates_valid = 1), in candidate order.
std::vector<double> ValidRris(const LoadedSample& sample);

}  // namespace nbv::store
