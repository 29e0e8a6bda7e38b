// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <algorithm>
#include <vector>

namespace nbv {

// The element at position size / 2 of `values` sorted (for an even count the upper of the two
// middle ones: always one of the values, never an interpolation); T{} when empty.
template <typename T>
T UpperMedian(std::vector<T> values) {
  if (values.empty()) return T{};
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

// The q-quantile (0 <= q <= 1) of ascending `sorted` values with linear interpolation between
// order statistics (numpy's and torch.quantile's default "linear"); NaN when empty.
double QuantileOfSorted(const std::vector<double>& sorted, double q);

}  // namespace nbv
