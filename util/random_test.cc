// SPDX-License-Identifier: Apache-2.0
#include "util/random.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <map>
#include <numeric>
#include <vector>

namespace nbv {
namespace {

TEST_CASE("SplitMix64 matches the published reference sequence") {
  // Vigna's splitmix64.c from state 0: the first three outputs.
  uint64_t state = 0;
  CHECK(Rng::SplitMix64(&state) == 0xe220a8397b1dcdafull);
  CHECK(Rng::SplitMix64(&state) == 0x6e789e6aa1b965f4ull);
  CHECK(Rng::SplitMix64(&state) == 0x06c45d188009454full);
}

TEST_CASE("Shuffle is a permutation that swaps with the draws of Fisher-Yates") {
  std::vector<int> items(20);
  std::iota(items.begin(), items.end(), 0);
  Rng rng(42);
  rng.Shuffle(&items);

  std::vector<int> expected(20);
  std::iota(expected.begin(), expected.end(), 0);
  Rng draws(42);
  for (size_t i = expected.size(); i > 1; --i) {
    std::swap(expected[i - 1], expected[draws.UniformInt(i)]);
  }
  CHECK(items == expected);
  std::vector<int> sorted = items;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < 20; ++i) CHECK(sorted[i] == i);
}

TEST_CASE("Shuffle gives each order of three items about a sixth of the time") {
  Rng rng(7);
  std::map<std::vector<int>, int> counts;
  const int trials = 60000;
  for (int t = 0; t < trials; ++t) {
    std::vector<int> items = {0, 1, 2};
    rng.Shuffle(&items);
    ++counts[items];
  }
  REQUIRE(counts.size() == 6);
  // Binomial standard deviation at n = 60000, p = 1/6 is about 91: 5 sigma is 460.
  for (const auto& [order, count] : counts) CHECK(std::abs(count - trials / 6) < 460);
}

TEST_CASE("Shuffle leaves empty and single-item sequences alone") {
  Rng rng(1);
  std::vector<int> empty;
  rng.Shuffle(&empty);
  CHECK(empty.empty());
  std::vector<int> one = {5};
  rng.Shuffle(&one);
  CHECK(one == std::vector<int>{5});
}

}  // namespace
}  // namespace nbv
