// SPDX-License-Identifier: Apache-2.0
#include "vin/training/threshold_losses.h"

#include "util/errors.h"
#include "vin/net/vin_model.h"

namespace nbv::vin {
namespace F = torch::nn::functional;

const EnumNames<ThresholdLoss>& ThresholdLossNames() {
  static const EnumNames<ThresholdLoss> kNames("threshold loss",
                                               {{ThresholdLoss::kCoral, "coral"},
                                                {ThresholdLoss::kBalancedBce, "balanced_bce"},
                                                {ThresholdLoss::kFocal, "focal"}});
  return kNames;
}

torch::Tensor ThresholdLossPerSample(const torch::Tensor& logits,
                                     const torch::Tensor& labels,
                                     ThresholdLoss kind,
                                     const torch::Tensor& priors,
                                     double focal_gamma) {
  const torch::Tensor t = CoralLevels(labels, static_cast<int>(logits.size(-1)) + 1);
  // log s = logsigmoid(l) and log(1 - s) = logsigmoid(l) - l, stable for any logit.
  const torch::Tensor log_p = F::logsigmoid(logits), log_not_p = log_p - logits;
  if (kind == ThresholdLoss::kCoral) return -(t * log_p + (1 - t) * log_not_p).sum(-1);
  if (!priors.defined())
    throw ConfigError("balanced and focal threshold losses need the priors P(y > k)");
  const torch::Tensor pi = priors.to(logits.dtype()).clamp(1e-4, 1 - 1e-4);
  if (kind == ThresholdLoss::kBalancedBce)
    return -((1 - pi) / pi * t * log_p + (1 - t) * log_not_p).mean(-1);
  const torch::Tensor log_p_t = t * log_p + (1 - t) * log_not_p;
  const torch::Tensor alpha_t = (1 - pi) * t + pi * (1 - t);
  return -(alpha_t * (1 - torch::exp(log_p_t)).pow(focal_gamma) * log_p_t).mean(-1);
}

}  // namespace nbv::vin
