// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <memory>

#include "planner/policies.h"

namespace nbv::planner {

// The VIN policy: the argmax of the trained scorer's expected score over the valid candidates
// (all candidates when none is valid), with inputs built from R_{k-1} and the episode's last poses
// by the feature code vin_scorer runs. Its own file keeps LibTorch out of the other policies.
std::unique_ptr<Policy> MakeVinPolicy(const PolicyOptions& options);

}  // namespace nbv::planner
