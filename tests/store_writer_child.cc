// SPDX-License-Identifier: Apache-2.0
// Test helper: writes fake samples into a store, printing "ACK <key>" after each one is durable,
// so that a test can kill it at any moment and check that every acknowledged sample survives.
//   store_writer_child STORE_DIR NUM_SAMPLES
#include <cstdio>
#include <cstdlib>
#include <string>

#include "store/store_writer.h"
#include "tests/support/fake_sample.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: store_writer_child STORE_DIR NUM_SAMPLES\n");
    return 2;
  }
  nbv::store::StoreOptions options;
  options.samples_per_shard = 4;
  nbv::store::StoreWriter writer(argv[1], options);
  const int count = std::atoi(argv[2]);
  for (int i = 0; i < count; ++i) {
    const std::string scene = "scene" + std::to_string(i % 5);
    const nbv::store::Sample sample = nbv::testing::FakeSample(scene, i);
    if (writer.Add(sample)) {
      std::printf("ACK %s\n", sample.key.c_str());
      std::fflush(stdout);
    }
  }
  std::printf("DONE %zu\n", writer.size());
  std::fflush(stdout);
  return 0;
}
