// SPDX-License-Identifier: Apache-2.0
#include "util/statistics.h"

#include <catch2/catch.hpp>
#include <cmath>

TEST_CASE("QuantileOfSorted interpolates linearly like numpy", "[util]") {
  const std::vector<double> values = {1.0, 2.0, 4.0, 8.0};
  CHECK(nbv::QuantileOfSorted(values, 0.0) == 1.0);
  CHECK(nbv::QuantileOfSorted(values, 1.0) == 8.0);
  // numpy.quantile([1, 2, 4, 8], 0.5) = 3.0; 0.9 -> 6.8
  CHECK(nbv::QuantileOfSorted(values, 0.5) == Approx(3.0));
  CHECK(nbv::QuantileOfSorted(values, 0.9) == Approx(6.8));
  CHECK(std::isnan(nbv::QuantileOfSorted({}, 0.5)));
  CHECK(nbv::QuantileOfSorted({5.0}, 0.3) == 5.0);
}

TEST_CASE("UpperMedian is the middle element, the upper one of an even count", "[util]") {
  CHECK(nbv::UpperMedian(std::vector<int>{5, 1, 3}) == 3);
  CHECK(nbv::UpperMedian(std::vector<int>{4, 1, 3, 2}) == 3);
  CHECK(nbv::UpperMedian(std::vector<float>{2.5f}) == 2.5f);
  CHECK(nbv::UpperMedian(std::vector<double>{}) == 0.0);
}
