// SPDX-License-Identifier: Apache-2.0
#include "util/parallel.h"

#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

namespace nbv {
namespace {

TEST_CASE("ParallelFor runs every index exactly once, for any thread count and chunk", "[util]") {
  for (const int threads : {1, 2, 3, 8}) {
    for (const size_t chunk : {size_t{1}, size_t{4}, size_t{100}}) {
      std::vector<std::atomic<int>> runs(37);
      ParallelFor(
          runs.size(), threads, [&](size_t i) { ++runs[i]; }, chunk);
      for (const auto& r : runs) CHECK(r.load() == 1);
    }
  }
  int calls = 0;
  ParallelFor(0, 4, [&](size_t) { ++calls; });
  CHECK(calls == 0);
}

TEST_CASE("ParallelFor rethrows a worker's exception after every thread joined", "[util]") {
  std::atomic<int> finished{0}, inside{0};
  CHECK_THROWS_WITH(ParallelFor(64,
                                4,
                                [&](size_t i) {
                                  ++inside;
                                  if (i == 5) {
                                    --inside;
                                    throw std::runtime_error("index 5 failed");
                                  }
                                  // Slow items: a worker still running when the exception
                                  // reached the caller would be caught inside one.
                                  std::this_thread::sleep_for(std::chrono::milliseconds(2));
                                  ++finished;
                                  --inside;
                                }),
                    "index 5 failed");
  CHECK(inside.load() == 0);    // no worker is still inside an item: all joined
  CHECK(finished.load() >= 1);  // the other workers were not cut short by the throw
}

}  // namespace
}  // namespace nbv
