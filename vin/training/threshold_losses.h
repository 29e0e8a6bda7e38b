// SPDX-License-Identifier: Apache-2.0
#pragma once

// LibTorch: only the trainer and its tests include this header.
#include <torch/torch.h>

#include "util/enum_names.h"

namespace nbv::vin {

// The threshold losses of paper VIII-D and appendix XVIII-B, per sample ([N, K-1] logits -> [N]):
// CORAL (eq. 41 / 54, a sum over thresholds of binary cross-entropy), balanced BCE (eq. 58,
// positive weights (1 - pi_k) / pi_k) and focal (eq. 60, alpha_k = 1 - pi_k), both means over
// thresholds. pi_k = P(y > k) are the train priors ([K-1]); CORAL does not use them.
enum class ThresholdLoss { kCoral, kBalancedBce, kFocal };
const EnumNames<ThresholdLoss>& ThresholdLossNames();  // coral | balanced_bce | focal
torch::Tensor ThresholdLossPerSample(const torch::Tensor& logits,
                                     const torch::Tensor& labels,
                                     ThresholdLoss kind,
                                     const torch::Tensor& priors = {},
                                     double focal_gamma = 2.0);

}  // namespace nbv::vin
