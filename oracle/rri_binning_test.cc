// SPDX-License-Identifier: Apache-2.0
#include "oracle/rri_binning.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "util/errors.h"

namespace nbv::oracle {
namespace {

TEST_CASE("RriBinner: quantile edges, edge counting and bin statistics", "[oracle]") {
  std::vector<double> values;
  for (int i = 0; i <= 100; ++i) values.push_back(i / 100.0);
  values.push_back(NAN);  // ignored
  const RriBinner binner = RriBinner::Fit(values, 4);
  REQUIRE(binner.edges.size() == 3);
  CHECK(binner.edges[0] == Approx(0.25));
  CHECK(binner.edges[1] == Approx(0.5));
  CHECK(binner.edges[2] == Approx(0.75));
  CHECK(binner.Label(-1.0) == 0);
  CHECK(binner.Label(0.25) == 0);  // not strictly above the first edge
  CHECK(binner.Label(0.2500001) == 1);
  CHECK(binner.Label(0.9) == 3);
  CHECK(binner.bin_counts == std::vector<int64_t>{26, 25, 25, 25});
  CHECK(binner.bin_means[0] == Approx(0.125));
  CHECK(binner.bin_stds[0] > 0);
}

TEST_CASE("RriBinner: degenerate data falls back to evenly spaced edges", "[oracle]") {
  const std::vector<double> skewed = {0, 0, 0, 0, 0, 0, 0, 0, 1.0};
  const RriBinner binner = RriBinner::Fit(skewed, 4);
  REQUIRE(binner.edges.size() == 3);
  CHECK(binner.edges[0] == Approx(0.25));
  const RriBinner constant = RriBinner::Fit({0.3, 0.3}, 3);
  CHECK(constant.edges[0] == Approx(0.3 - 1 + 2.0 / 3));
  CHECK(std::isnan(constant.bin_means[2]));
  CHECK_THROWS(RriBinner::Fit({NAN}, 4));
  CHECK_THROWS(RriBinner::Fit({1.0}, 1));
}

TEST_CASE("RriBinner: JSON round trip and validation", "[oracle]") {
  std::vector<double> values;
  for (int i = 0; i < 1000; ++i) values.push_back(std::pow(i / 1000.0, 3));
  const RriBinner binner = RriBinner::Fit(values, 15);
  const RriBinner read = RriBinner::FromJson(binner.ToJson(), "bins.json");
  CHECK(read.edges == binner.edges);
  CHECK(read.bin_counts == binner.bin_counts);
  CHECK(read.num_classes == 15);
  CHECK_THROWS_WITH(RriBinner::FromJson(
                        "{\"num_classes\": 3, \"edges\": [1], \"bin_means\": [], \"bin_stds\": [], "
                        "\"bin_counts\": []}",
                        "bins.json"),
                    Catch::Contains("bins.json") && Catch::Contains("inconsistent"));
  CHECK_THROWS_WITH(RriBinner::FromJson("not json", "b.json"), Catch::Contains("b.json"));
}

}  // namespace
}  // namespace nbv::oracle
