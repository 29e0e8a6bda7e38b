// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

namespace nbv::oracle {

// Ordinal binning of RRI for CORAL (paper eqs. 6-7 and 27-28; original RriOrdinalBinner).
// Edges are the empirical quantiles k/K, k = 1..K-1 (linear interpolation, as torch.quantile),
// with consecutive duplicates removed; if fewer than K-1 distinct edges remain, K-1 evenly spaced
// edges between min and max are used instead (min - 1 .. max + 1 when all values are equal).
// Fit it on the train split only: the original also fits on validation data, which leaks it.
struct RriBinner {
  int num_classes = 15;
  std::vector<double> edges;        // K-1 ascending edges
  std::vector<double> bin_means;    // per class, of the fitted values (NaN for an empty class)
  std::vector<double> bin_stds;     // per class, unbiased (0 with fewer than two values)
  std::vector<int64_t> bin_counts;  // per class

  // Fits on the finite values of `rris`. Throws std::invalid_argument for num_classes < 2 or no
  // finite values.
  static RriBinner Fit(const std::vector<double>& rris, int num_classes);
  // y(r) = number of edges strictly below r, in [0, K-1] (torch.bucketize, right = false).
  int Label(double rri) const;

  std::string ToJson() const;
  // Throws ParseError naming `path` for malformed JSON or inconsistent fields.
  static RriBinner FromJson(const std::string& text, const std::string& path);
};

}  // namespace nbv::oracle
