// SPDX-License-Identifier: Apache-2.0
// nbv_bench_store: what reading a store costs (docs/offline_store.md): the share of it that
// checking every member's SHA-256 takes, and, for compressed stores (format 6), what decompressing
// the members costs and how much smaller each block is. Reads every sample of each store `--repeat`
// times through StoreReader::Load (the path of nbv_store export and VIN training), hashes the same
// bytes alone, then parses every field through LoadedSample::Array (decompressing .npy.zst
// members). Prints a line per store and a line per block.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <map>

#include "store/sample.h"
#include "store/sample_schema.h"
#include "store/store_reader.h"
#include "util/sha256.h"

int main(int argc, char** argv) {
  CLI::App app{
      "Time StoreReader::Load over every sample of each store, its SHA-256 checks and the "
      "decompression of its members; sizes per block"};
  std::vector<std::string> stores;
  int repeat = 3;
  app.add_option("stores", stores, "Finalised store directories")->required();
  app.add_option("--repeat", repeat, "Passes over each store")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  using Clock = std::chrono::steady_clock;
  const auto seconds = [](Clock::time_point from, Clock::time_point to) {
    return std::chrono::duration<double>(to - from).count();
  };
  std::map<std::string, std::string> block_of;
  for (const nbv::store::FieldSpec& field : nbv::store::SampleFields())
    block_of[field.name] = field.block;
  try {
    for (const std::string& directory : stores) {
      const nbv::store::StoreReader reader(directory);
      const size_t samples = reader.records().size();
      double load_s = 0, hash_s = 0, parse_s = 0, bytes = 0;
      std::map<std::string, std::pair<double, double>> block_bytes;  // stored, as .npy
      for (int pass = 0; pass < repeat; ++pass) {
        for (size_t i = 0; i < samples; ++i) {
          const auto start = Clock::now();
          const nbv::store::LoadedSample sample = reader.Load(i);
          const auto loaded = Clock::now();
          for (const auto& member : sample.members) {
            bytes += static_cast<double>(member.second.size());
            if (nbv::Sha256Hex(member.second).empty()) return 1;
          }
          const auto hashed = Clock::now();
          for (const auto& [name, block] : block_of) {
            if (!sample.Has(name)) continue;
            const nbv::NpyArray array = sample.Array(name);
            const bool zstd = sample.members.count(nbv::store::NpyMemberName(name, true)) > 0;
            const size_t stored = sample.members.at(nbv::store::NpyMemberName(name, zstd)).size();
            block_bytes[block].first += static_cast<double>(stored);
            block_bytes[block].second += static_cast<double>(array.data.size());
          }
          load_s += seconds(start, loaded);
          hash_s += seconds(loaded, hashed);
          parse_s += seconds(hashed, Clock::now());
        }
      }
      const double reads = static_cast<double>(samples) * repeat;
      std::printf(
          "%s (compression %s): %zu samples, %.3f MB per sample stored: Load %.3f ms per sample "
          "(%.0f MB/s, SHA-256 checks included); SHA-256 alone %.3f ms (%.0f %% of Load); every "
          "field parsed (zstd members decompressed) %.3f ms per sample\n",
          directory.c_str(),
          ToString(reader.compression()).c_str(),
          samples,
          bytes / reads / 1e6,
          load_s / reads * 1e3,
          bytes / load_s / 1e6,
          hash_s / reads * 1e3,
          100.0 * hash_s / load_s,
          parse_s / reads * 1e3);
      for (const auto& [block, sizes] : block_bytes) {
        std::printf("  block %-12s %8.3f MB per sample stored, %8.3f MB of array data (%.1fx)\n",
                    block.c_str(),
                    sizes.first / reads / 1e6,
                    sizes.second / reads / 1e6,
                    sizes.second / sizes.first);
      }
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "nbv_bench_store: error: %s\n", error.what());
    return 1;
  }
  return 0;
}
