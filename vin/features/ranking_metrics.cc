// SPDX-License-Identifier: Apache-2.0
#include "vin/features/ranking_metrics.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace nbv::vin {

std::vector<double> AverageRanks(const std::vector<double>& values) {
  std::vector<size_t> order(values.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(
      order.begin(), order.end(), [&](size_t a, size_t b) { return values[a] < values[b]; });
  std::vector<double> ranks(values.size());
  for (size_t i = 0; i < order.size();) {
    size_t j = i;
    while (j + 1 < order.size() && values[order[j + 1]] == values[order[i]]) ++j;
    const double rank = 0.5 * (i + j) + 1.0;  // average of ranks i+1 .. j+1
    for (size_t k = i; k <= j; ++k) ranks[order[k]] = rank;
    i = j + 1;
  }
  return ranks;
}

double Spearman(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size() || a.size() < 2) return 0.0;
  const std::vector<double> ra = AverageRanks(a), rb = AverageRanks(b);
  const double n = static_cast<double>(a.size());
  const double mean_a = std::accumulate(ra.begin(), ra.end(), 0.0) / n;
  const double mean_b = std::accumulate(rb.begin(), rb.end(), 0.0) / n;
  double covariance = 0, variance_a = 0, variance_b = 0;
  for (size_t i = 0; i < ra.size(); ++i) {
    covariance += (ra[i] - mean_a) * (rb[i] - mean_b);
    variance_a += (ra[i] - mean_a) * (ra[i] - mean_a);
    variance_b += (rb[i] - mean_b) * (rb[i] - mean_b);
  }
  if (variance_a == 0 || variance_b == 0) return 0.0;
  return covariance / std::sqrt(variance_a * variance_b);
}

double TopKAccuracy(const std::vector<float>& probabilities,
                    const std::vector<int>& labels,
                    int num_classes,
                    int k) {
  if (labels.empty()) return 0.0;
  int hits = 0;
  for (size_t s = 0; s < labels.size(); ++s) {
    const float* p = probabilities.data() + s * num_classes;
    const float own = p[labels[s]];
    // The true class is in the top k when fewer than k classes are strictly more probable.
    const int above =
        static_cast<int>(std::count_if(p, p + num_classes, [own](float q) { return q > own; }));
    hits += above < k ? 1 : 0;
  }
  return static_cast<double>(hits) / labels.size();
}

std::optional<double> PickFraction(const std::vector<double>& rri, int pick) {
  double best = -INFINITY;
  for (const double r : rri) {
    if (std::isfinite(r)) best = std::max(best, r);
  }
  if (!(best > 0)) return std::nullopt;
  if (pick < 0 || pick >= static_cast<int>(rri.size()) || !std::isfinite(rri[pick])) return 0.0;
  return rri[pick] / best;
}

std::optional<double> BestPickFraction(const std::vector<double>& scores,
                                       const std::vector<double>& rri) {
  if (scores.empty() || scores.size() != rri.size()) return std::nullopt;
  const auto pick = std::max_element(scores.begin(), scores.end()) - scores.begin();
  return PickFraction(rri, static_cast<int>(pick));
}

double MonotonicityViolationRate(const std::vector<float>& logits, int num_thresholds) {
  const size_t samples = num_thresholds > 1 ? logits.size() / num_thresholds : 0;
  if (samples == 0) return 0.0;
  double rate = 0;
  for (size_t s = 0; s < samples; ++s) {
    const float* l = logits.data() + s * num_thresholds;
    int violated = 0;
    for (int k = 0; k + 1 < num_thresholds; ++k)
      violated += l[k + 1] > l[k] ? 1 : 0;  // sigmoid is monotone: compare logits
    rate += static_cast<double>(violated) / (num_thresholds - 1);
  }
  return rate / static_cast<double>(samples);
}

std::vector<int> CoralDecodedClasses(const std::vector<float>& logits, int num_thresholds) {
  std::vector<int> classes;
  for (size_t s = 0; num_thresholds > 0 && s + num_thresholds <= logits.size(); s += num_thresholds)
    classes.push_back(static_cast<int>(std::count_if(
        logits.begin() + s, logits.begin() + s + num_thresholds, [](float l) { return l > 0; })));
  return classes;
}

}  // namespace nbv::vin
