// SPDX-License-Identifier: Apache-2.0
// nbv_bench_store: what reading a store costs, and the share of it that checking every member's
// SHA-256 takes (docs/offline_store.md). Reads every sample of each store `--repeat` times through
// StoreReader::Load (the path of nbv_store export and VIN training), then hashes the same bytes
// alone. Prints a line per store.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>

#include "store/store_reader.h"
#include "util/sha256.h"

int main(int argc, char** argv) {
  CLI::App app{"Time StoreReader::Load over every sample of each store, and its SHA-256 checks"};
  std::vector<std::string> stores;
  int repeat = 3;
  app.add_option("stores", stores, "Finalised store directories")->required();
  app.add_option("--repeat", repeat, "Passes over each store")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  using Clock = std::chrono::steady_clock;
  try {
    for (const std::string& directory : stores) {
      const nbv::store::StoreReader reader(directory);
      const size_t samples = reader.records().size();
      double load_s = 0, hash_s = 0, bytes = 0;
      for (int pass = 0; pass < repeat; ++pass) {
        for (size_t i = 0; i < samples; ++i) {
          const auto start = Clock::now();
          const nbv::store::LoadedSample sample = reader.Load(i);
          const auto loaded = Clock::now();
          for (const auto& member : sample.members) {
            bytes += static_cast<double>(member.second.size());
            if (nbv::Sha256Hex(member.second).empty()) return 1;
          }
          load_s += std::chrono::duration<double>(loaded - start).count();
          hash_s += std::chrono::duration<double>(Clock::now() - loaded).count();
        }
      }
      const double reads = static_cast<double>(samples) * repeat;
      std::printf(
          "%s: %zu samples, %.2f MB per sample: Load %.3f ms per sample (%.0f MB/s, SHA-256 checks "
          "included); SHA-256 alone %.3f ms per sample (%.0f MB/s), %.0f %% of Load\n",
          directory.c_str(),
          samples,
          bytes / reads / 1e6,
          load_s / reads * 1e3,
          bytes / load_s / 1e6,
          hash_s / reads * 1e3,
          bytes / hash_s / 1e6,
          100.0 * hash_s / load_s);
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "nbv_bench_store: error: %s\n", error.what());
    return 1;
  }
  return 0;
}
