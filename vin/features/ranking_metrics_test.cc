// SPDX-License-Identifier: Apache-2.0
#include "vin/features/ranking_metrics.h"

#include <catch2/catch.hpp>

namespace nbv::vin {
namespace {

TEST_CASE("Metrics: Spearman with ties uses average ranks", "[vin]") {
  CHECK(AverageRanks({10, 20, 20, 30}) == std::vector<double>{1, 2.5, 2.5, 4});
  CHECK(Spearman({1, 2, 3, 4}, {10, 20, 30, 40}) == Approx(1.0));
  CHECK(Spearman({1, 2, 3, 4}, {4, 3, 2, 1}) == Approx(-1.0));
  CHECK(Spearman({1, 2, 3, 4}, {7, 7, 7, 7}) == 0.0);
  // Ranks (1, 2.5, 2.5, 4, 5) and (2, 1, 3.5, 3.5, 5): covariance 7.25, variances 9.5 each.
  CHECK(Spearman({1, 2, 2, 3, 5}, {2, 1, 4, 4, 5}) == Approx(7.25 / 9.5));
  CHECK(Spearman({1}, {2}) == 0.0);
}

TEST_CASE("Metrics: top-k accuracy, best-pick fraction, monotonicity", "[vin]") {
  const std::vector<float> p = {0.1f,
                                0.6f,
                                0.3f,  // sample 0: ranking 1, 2, 0
                                0.5f,
                                0.2f,
                                0.3f};  // sample 1: ranking 0, 2, 1
  CHECK(TopKAccuracy(p, {1, 1}, 3, 1) == Approx(0.5));
  CHECK(TopKAccuracy(p, {2, 1}, 3, 2) == Approx(0.5));
  CHECK(TopKAccuracy(p, {0, 1}, 3, 3) == Approx(1.0));
  CHECK(*BestPickFraction({0.1, 0.9, 0.5}, {0.2, 0.4, 0.8}) == Approx(0.5));
  CHECK(*BestPickFraction({0.1, 0.2, 0.9}, {0.2, 0.4, 0.8}) == Approx(1.0));
  CHECK_FALSE(BestPickFraction({1, 2}, {0.0, -0.1}).has_value());  // nothing to reach
  CHECK(*PickFraction({0.2, NAN, 0.8}, 1) == 0.0);                 // an invalid pick reaches 0
  CHECK(*PickFraction({0.2, NAN, 0.8}, 2) == 1.0);                 // NaN is not the best
  CHECK(*PickFraction({0.2, 0.8}, -1) == 0.0);                     // no pick
  // Eq. 44: the share of violated neighbouring pairs, averaged over samples (sample 0: none of
  // 2; sample 1: one of 2), not the share of samples with any violation (0.5).
  CHECK(MonotonicityViolationRate({3, 1, -1, 1, 2, -1}, 3) == Approx(0.25));
  CHECK(MonotonicityViolationRate({-1, 0, 1, 2}, 4) == Approx(1.0));
  // CORAL decoding counts the thresholds passed (logit > 0), even when they are not monotone.
  CHECK(CoralDecodedClasses({3, 1, -1, 1, 2, -1, -2, 0.5f, -3}, 3) == std::vector<int>{2, 2, 1});
}

}  // namespace
}  // namespace nbv::vin
