// SPDX-License-Identifier: Apache-2.0
// A writer killed with SIGKILL at random moments loses no acknowledged sample and duplicates none.
#include <signal.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <set>
#include <thread>

#include "store/store_reader.h"
#include "store/store_verify.h"
#include "store/store_writer.h"
#include "tests/support/child_process.h"
#include "tests/support/fake_sample.h"
#include "tests/support/temp_dir.h"
#include "util/random.h"

namespace nbv {
namespace {

TEST_CASE("Store writer: SIGKILL at random points, resume, nothing lost or duplicated",
          "[store][crash]") {
  testing::TempDir dir;
  const std::string store_dir = dir.File("store");
  const std::string child = testing::BinDir() + "/../tests/store_writer_child";
  constexpr int kSamples = 40;
  std::set<std::string> acknowledged;
  Rng rng(2024);
  int kills = 0;
  for (int run = 0; run < 30; ++run) {
    testing::ChildProcess process({child, store_dir, std::to_string(kSamples)});
    // Kill after a random number of acknowledgements, then a random sub-millisecond delay, so
    // that some kills land in the middle of writing a sample.
    const int kill_after = 1 + static_cast<int>(rng.UniformInt(6));
    int acks = 0;
    bool done = false;
    std::string line;
    while (process.ReadLine(&line)) {
      if (line.rfind("ACK ", 0) == 0) {
        acknowledged.insert(line.substr(4));
        if (++acks == kill_after) {
          std::this_thread::sleep_for(std::chrono::microseconds(rng.UniformInt(800)));
          process.Kill(SIGKILL);
          ++kills;
          break;
        }
      } else if (line.rfind("DONE", 0) == 0) {
        done = true;
      }
    }
    process.Wait();
    if (done) break;
  }
  CHECK(kills >= 5);
  store::StoreOptions options;
  options.samples_per_shard = 4;
  store::StoreWriter writer(store_dir, options);  // resume: completes and finalises
  for (int i = 0; i < kSamples; ++i)
    writer.Add(testing::FakeSample("scene" + std::to_string(i % 5), i));
  writer.Finalize();
  const store::StoreReader reader(store_dir);
  std::set<std::string> stored;
  for (const store::IndexRecord& record : reader.records()) CHECK(stored.insert(record.key).second);
  CHECK(stored.size() == kSamples);
  for (const std::string& key : acknowledged) CHECK(stored.count(key) == 1);
  CHECK(store::VerifyStore(store_dir).empty());
  // Content of a sample acknowledged before a kill is intact.
  const store::Sample expected = testing::FakeSample("scene0", 0);
  CHECK(reader.Load(expected.key).members.at("rri.npy") ==
        expected.members.at(expected.key + ".rri.npy"));
}

}  // namespace
}  // namespace nbv
