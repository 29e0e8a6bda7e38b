// SPDX-License-Identifier: Apache-2.0
#include "oracle/rri_binning.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "util/errors.h"
#include "util/statistics.h"

namespace nbv::oracle {
RriBinner RriBinner::Fit(const std::vector<double>& rris, int num_classes) {
  if (num_classes < 2)
    throw ConfigError("RriBinner: num_classes = " + std::to_string(num_classes) +
                      "; violated: >= 2");
  std::vector<double> values;
  for (const double r : rris) {
    if (std::isfinite(r)) values.push_back(r);
  }
  if (values.empty()) throw ConfigError("RriBinner: no finite RRI values to fit");
  std::sort(values.begin(), values.end());
  RriBinner binner;
  binner.num_classes = num_classes;
  for (int k = 1; k < num_classes; ++k) {
    const double edge = QuantileOfSorted(values, static_cast<double>(k) / num_classes);
    if (binner.edges.empty() || edge != binner.edges.back()) binner.edges.push_back(edge);
  }
  if (static_cast<int>(binner.edges.size()) < num_classes - 1) {
    double low = values.front(), high = values.back();
    if (low == high) {
      low -= 1.0;
      high += 1.0;
    }
    binner.edges.clear();
    for (int k = 1; k < num_classes; ++k)
      binner.edges.push_back(low + (high - low) * k / num_classes);
  }
  std::vector<double> sum(num_classes, 0.0), sum2(num_classes, 0.0);
  binner.bin_counts.assign(num_classes, 0);
  for (const double r : values) {
    const int label = binner.Label(r);
    sum[label] += r;
    ++binner.bin_counts[label];
  }
  binner.bin_means.resize(num_classes);
  binner.bin_stds.resize(num_classes);
  for (int k = 0; k < num_classes; ++k) {
    const int64_t n = binner.bin_counts[k];
    binner.bin_means[k] = n > 0 ? sum[k] / n : std::numeric_limits<double>::quiet_NaN();
  }
  for (const double r : values) {
    const int label = binner.Label(r);
    sum2[label] += (r - binner.bin_means[label]) * (r - binner.bin_means[label]);
  }
  for (int k = 0; k < num_classes; ++k) {
    const int64_t n = binner.bin_counts[k];
    binner.bin_stds[k] = n > 1 ? std::sqrt(sum2[k] / (n - 1)) : 0.0;
  }
  return binner;
}

int RriBinner::Label(double rri) const {
  return static_cast<int>(std::lower_bound(edges.begin(), edges.end(), rri) - edges.begin());
}

std::string RriBinner::ToJson() const {
  nlohmann::json means = nlohmann::json::array();
  for (const double m : bin_means)
    means.push_back(std::isfinite(m) ? nlohmann::json(m) : nlohmann::json(nullptr));
  return nlohmann::json{{"num_classes", num_classes},
                        {"edges", edges},
                        {"bin_means", means},
                        {"bin_stds", bin_stds},
                        {"bin_counts", bin_counts}}
             .dump(2) +
         "\n";
}

RriBinner RriBinner::FromJson(const std::string& text, const std::string& path) {
  RriBinner binner;
  try {
    const nlohmann::json json = nlohmann::json::parse(text);
    binner.num_classes = json.at("num_classes").get<int>();
    binner.edges = json.at("edges").get<std::vector<double>>();
    for (const auto& m : json.at("bin_means")) {
      binner.bin_means.push_back(m.is_null() ? std::numeric_limits<double>::quiet_NaN()
                                             : m.get<double>());
    }
    binner.bin_stds = json.at("bin_stds").get<std::vector<double>>();
    binner.bin_counts = json.at("bin_counts").get<std::vector<int64_t>>();
  } catch (const nlohmann::json::exception& error) {
    throw ParseError(path, std::string("invalid bins JSON: ") + error.what());
  }
  if (binner.num_classes < 2 || static_cast<int>(binner.edges.size()) != binner.num_classes - 1 ||
      static_cast<int>(binner.bin_means.size()) != binner.num_classes ||
      static_cast<int>(binner.bin_counts.size()) != binner.num_classes ||
      !std::is_sorted(binner.edges.begin(), binner.edges.end())) {
    throw ParseError(
        path,
        "inconsistent bins: need num_classes - 1 ascending edges and num_classes bin statistics");
  }
  return binner;
}

}  // namespace nbv::oracle
