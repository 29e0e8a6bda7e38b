// SPDX-License-Identifier: Apache-2.0
// The source side of the dataset protocol on a real participant (loopback, a domain of its own):
// back-pressure, pacing and the store's finalisation report.
#include "components/nodes/dataset_source.h"

#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <thread>

#include "tests/support/dds_processes.h"
#include "util/errors.h"

namespace nbv::components {
namespace {

void Ack(Publisher<nbv_msgs_msg_dds__StoreAck_>* writer,
         const std::string& scene_id,
         int snippet_id,
         bool finalized = false) {
  Outgoing<nbv_msgs_msg_dds__StoreAck_> ack;
  ack.msg.scene_id = ack.storage.String(scene_id);
  ack.msg.snippet_id = snippet_id;
  ack.msg.stored = true;
  ack.msg.finalized = finalized;
  ack.msg.store = ack.storage.String("store");
  REQUIRE(writer->Publish(&ack));
}

TEST_CASE("DatasetSourceOptions::Check refuses a source that could never publish", "[components]") {
  std::string error;
  CHECK(DatasetSourceOptions{}.Check(&error));
  DatasetSourceOptions options;
  options.max_in_flight = 0;
  CHECK_FALSE(options.Check(&error));
  CHECK(error == "DatasetSourceOptions::max_in_flight = 0; violated: max_in_flight >= 1");
  options = {};
  options.rate_hz = -1;
  CHECK_FALSE(options.Check(&error));
  CHECK(error.find("DatasetSourceOptions::rate_hz") == 0);
  options.rate_hz = std::nan("");
  CHECK_FALSE(options.Check(&error));
}

TEST_CASE(
    "DatasetSource: at most max_in_flight unacknowledged, paced to rate_hz, and it stays until "
    "the store reports its dataset finalised",
    "[components][dds]") {
  testing::IsolateDds("dataset_source");
  RuntimeOptions runtime_options;
  runtime_options.domain_id = DefaultDomainId();
  runtime_options.node_name = "replay_under_test";
  Runtime runtime("sensor_replay", runtime_options);
  const PipelineTopics topics(runtime.participant());
  Publisher<nbv_msgs_msg_dds__StoreAck_> store(&runtime, topics.store_acks, dds::WorkItemQos());
  DatasetSourceOptions options;
  options.max_in_flight = 2;
  options.rate_hz = 20;
  std::vector<SnippetKey> stored;
  std::vector<std::string> scenes_stored;
  DatasetSource source(
      &runtime,
      topics,
      options,
      [&](const SnippetKey& key) { stored.push_back(key); },
      [&](const std::string& scene) { scenes_stored.push_back(scene); });

  source.BeginScene("s", 3);
  const auto start = std::chrono::steady_clock::now();
  REQUIRE(source.WaitForRoom());
  source.Published({"s", 0});
  REQUIRE(source.WaitForRoom());
  source.Published({"s", 1});
  // Pacing: two publications at 20 Hz took at least two periods.
  CHECK(std::chrono::steady_clock::now() - start >= std::chrono::milliseconds(100));
  // Two in flight: no room until the store acknowledges one, which it does only later.
  std::atomic<bool> acknowledged{false};
  std::thread store_thread([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    acknowledged = true;
    Ack(&store, "s", 0);
  });
  REQUIRE(source.WaitForRoom());
  CHECK(acknowledged);
  store_thread.join();
  CHECK(stored == std::vector<SnippetKey>{{"s", 0}});
  source.Published({"s", 2});
  source.EndScene();
  CHECK(scenes_stored.empty());  // two of its snippets are still unacknowledged

  // Finish waits for the last acknowledgements and then for the store's report.
  std::atomic<bool> reported{false};
  std::thread finishing_store([&] {
    Ack(&store, "s", 1);
    Ack(&store, "s", 2);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    Ack(&store, "another_source", -1, true);  // a report to another source does not count
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    reported = true;
    Ack(&store, "replay_under_test", -1, true);
  });
  CHECK(source.Finish() == 0);
  CHECK(reported);
  finishing_store.join();
  CHECK(stored.size() == 3);
  CHECK(scenes_stored == std::vector<std::string>{"s"});
}

}  // namespace
}  // namespace nbv::components
