// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <optional>
#include <vector>

namespace nbv::vin {

// Evaluation metrics of the scorer (paper IX and appendix XVIII-B). Plain C++: no LibTorch.

// Ranks from 1 with ties sharing their average rank.
std::vector<double> AverageRanks(const std::vector<double>& values);

// Spearman's rank correlation with average ranks for ties (the Pearson correlation of the ranks).
// Returns 0 when either side is constant or there are fewer than two values.
double Spearman(const std::vector<double>& a, const std::vector<double>& b);

// Fraction of samples whose true class is among the k most probable classes. `probabilities`
// holds num_classes values per sample, row-major.
double TopKAccuracy(const std::vector<float>& probabilities,
                    const std::vector<int>& labels,
                    int num_classes,
                    int k);

// For one snippet: the share of the best oracle RRI that picking candidate `pick` reaches,
// rri[pick] / max finite rri (1 for a perfect pick; 0 for a pick whose RRI is not finite, i.e. an
// invalid candidate, or out of range). Empty when no candidate improves (best RRI not positive):
// such a snippet has nothing to reach and is left out of means. The one definition behind
// `nbv_vin eval`'s best-pick fraction and next_view_listener's "% of the oracle's best".
std::optional<double> PickFraction(const std::vector<double>& rri, int pick);
// PickFraction of the candidate that `scores` rank first.
std::optional<double> BestPickFraction(const std::vector<double>& scores,
                                       const std::vector<double>& rri);

// The paper's monotonicity violation rate (eq. 44): per sample, the fraction of the
// num_thresholds - 1 neighbouring threshold pairs whose CORAL cumulative probabilities
// p_k = sigmoid(logit_k) increase (p_{k+1} > p_k; they should not), averaged over samples.
// `logits` holds num_thresholds values per sample.
double MonotonicityViolationRate(const std::vector<float>& logits, int num_thresholds);

// The ordinal class CORAL decodes from its logits (paper eq. 50): the number of thresholds passed,
// p_k > 0.5, i.e. logit_k > 0. One class per sample of num_thresholds logits.
std::vector<int> CoralDecodedClasses(const std::vector<float>& logits, int num_thresholds);

}  // namespace nbv::vin
