// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <vector>

namespace nbv {

// The q-quantile (0 <= q <= 1) of ascending `sorted` values with linear interpolation between
// order statistics (numpy's and torch.quantile's default "linear"); NaN when empty.
double QuantileOfSorted(const std::vector<double>& sorted, double q);

}  // namespace nbv
