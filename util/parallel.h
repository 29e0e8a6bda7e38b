// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace nbv {

// Runs body(i) for every i in [0, n) on `num_threads` threads, which take chunks of `chunk`
// indices in turn as they finish the previous one (a thread that the machine gives less time, or
// that draws the costlier indices, does less of the work). Each i runs exactly once, so a body
// that writes only into slot i is race-free and gives the same result for any thread count (the
// project's determinism rule). Runs inline when one thread suffices. If bodies throw, the first
// exception (by thread) is rethrown after every thread has joined.
template <typename Body>
void ParallelFor(size_t n, int num_threads, const Body& body, size_t chunk = 1) {
  chunk = std::max<size_t>(chunk, 1);
  const size_t threads =
      std::min<size_t>(static_cast<size_t>(std::max(num_threads, 1)), (n + chunk - 1) / chunk);
  if (threads <= 1) {
    for (size_t i = 0; i < n; ++i) body(i);
    return;
  }
  std::atomic<size_t> next{0};
  std::vector<std::exception_ptr> errors(threads);
  std::vector<std::thread> workers;
  for (size_t w = 0; w < threads; ++w) {
    workers.emplace_back([&, w] {
      try {
        for (size_t start = next.fetch_add(chunk); start < n; start = next.fetch_add(chunk)) {
          for (size_t i = start; i < std::min(n, start + chunk); ++i) body(i);
        }
      } catch (...) {
        errors[w] = std::current_exception();
      }
    });
  }
  for (std::thread& worker : workers) worker.join();
  for (const std::exception_ptr& error : errors) {
    if (error) std::rethrow_exception(error);
  }
}

}  // namespace nbv
