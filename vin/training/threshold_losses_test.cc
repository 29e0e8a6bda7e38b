// SPDX-License-Identifier: Apache-2.0
#include "vin/training/threshold_losses.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "vin/net/vin_model.h"

namespace nbv::vin {
namespace {

TEST_CASE("CORAL: levels, marginals, and the loss of a uniform predictor is (K-1) ln 2", "[vin]") {
  const torch::Tensor labels = torch::tensor({0, 3, 14}, torch::kLong);
  const torch::Tensor levels = CoralLevels(labels, 15);
  CHECK(levels.sizes() == torch::IntArrayRef({3, 14}));
  CHECK(levels[0].sum().item<float>() == 0.0f);
  CHECK(levels[1].sum().item<float>() == 3.0f);
  CHECK(levels[2].sum().item<float>() == 14.0f);
  const torch::Tensor zero = torch::zeros({3, 14});
  CHECK(ThresholdLossPerSample(zero, labels, ThresholdLoss::kCoral).mean().item<double>() ==
        Approx(14 * std::log(2.0)).epsilon(1e-6));
  // Monotone decreasing logits give non-negative marginals that sum to one.
  const torch::Tensor logits = torch::linspace(3, -3, 14).unsqueeze(0);
  const torch::Tensor p = CoralProbabilities(logits);
  CHECK(p.min().item<float>() >= 0.0f);
  CHECK(p.sum().item<float>() == Approx(1.0f));
}

TEST_CASE("Threshold losses: balanced BCE and focal weight rare thresholds up, as eq. 58-61",
          "[vin]") {
  const torch::Tensor labels =
      torch::tensor({0, 2}, torch::kLong);  // K = 4: levels [0,0,0] and [1,1,0]
  const torch::Tensor zero = torch::zeros({2, 3});
  const torch::Tensor priors = torch::tensor({0.8f, 0.5f, 0.2f});
  // CORAL: a sum over thresholds of ln 2 at zero logits.
  CHECK(ThresholdLossPerSample(zero, labels, ThresholdLoss::kCoral)[0].item<double>() ==
        Approx(3 * std::log(2.0)));
  // Balanced BCE, sample 1 (t = 1,1,0): mean of ln2 * [(1-0.8)/0.8, (1-0.5)/0.5, 1].
  const double balanced = std::log(2.0) * (0.25 + 1.0 + 1.0) / 3;
  CHECK(
      ThresholdLossPerSample(zero, labels, ThresholdLoss::kBalancedBce, priors)[1].item<double>() ==
      Approx(balanced));
  // Focal at p = 0.5, gamma 2: alpha_t * 0.25 * ln 2, alpha_t = 1 - pi for positives, pi for
  // negatives.
  const double focal = 0.25 * std::log(2.0) * (0.2 + 0.5 + 0.2) / 3;
  CHECK(
      ThresholdLossPerSample(zero, labels, ThresholdLoss::kFocal, priors, 2.0)[1].item<double>() ==
      Approx(focal));
  // A confident correct prediction costs less under focal than under plain BCE per threshold.
  const torch::Tensor confident = torch::tensor({{-4.0f, -4.0f, -4.0f}});
  const torch::Tensor y0 = torch::tensor({0}, torch::kLong);
  CHECK(ThresholdLossPerSample(confident, y0, ThresholdLoss::kFocal, priors).item<double>() <
        ThresholdLossPerSample(confident, y0, ThresholdLoss::kCoral).item<double>() / 3);
  CHECK_THROWS(ThresholdLossPerSample(zero, labels, ThresholdLoss::kFocal));  // priors required
  CHECK(ThresholdLossNames().Parse("balanced_bce") == ThresholdLoss::kBalancedBce);
  CHECK_THROWS_WITH(ThresholdLossNames().Parse("hinge"),
                    Catch::Contains("coral, balanced_bce, focal"));
}

}  // namespace
}  // namespace nbv::vin
