// SPDX-License-Identifier: Apache-2.0
#include "util/statistics.h"

#include <algorithm>
#include <cmath>

namespace nbv {

double QuantileOfSorted(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return NAN;
  const double position = std::clamp(q, 0.0, 1.0) * static_cast<double>(sorted.size() - 1);
  const size_t below = static_cast<size_t>(std::floor(position));
  const size_t above = std::min(sorted.size() - 1, below + 1);
  const double fraction = position - static_cast<double>(below);
  return sorted[below] + fraction * (sorted[above] - sorted[below]);
}

}  // namespace nbv
