// SPDX-License-Identifier: Apache-2.0
// The component runtime and topic table on a real participant (loopback, a domain of its own).
#include "components/runtime/runtime.h"

#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdlib>
#include <thread>

#include "components/runtime/pipeline_topics.h"
#include "components/runtime/snippet_key.h"
#include "components/runtime/topic_registry.h"
#include "util/errors.h"

namespace nbv::components {
namespace {

void IsolateDds(int domain) {
  setenv("CYCLONEDDS_URI",
         ("file://" + std::string(NBV_SOURCE_DIR) + "/bringup/cyclonedds_loopback.xml").c_str(),
         1);
  setenv("NBV_DDS_DOMAIN", std::to_string(domain).c_str(), 1);
  setenv("NBV_DDS_TAG", ("runtime_test_" + std::to_string(getpid())).c_str(), 1);
}

TEST_CASE("DefaultDomainId reads $NBV_DDS_DOMAIN and refuses what is not a domain id",
          "[components]") {
  setenv("NBV_DDS_DOMAIN", "17", 1);
  CHECK(DefaultDomainId() == 17);
  unsetenv("NBV_DDS_DOMAIN");
  CHECK(DefaultDomainId() == 0);
  for (const char* bad : {"x", "-1", "233", "7x"}) {
    setenv("NBV_DDS_DOMAIN", bad, 1);
    CHECK_THROWS_AS(DefaultDomainId(), ConfigError);
  }
  unsetenv("NBV_DDS_DOMAIN");
}

TEST_CASE("Publisher: seq counts per writer, source names the node", "[components][dds]") {
  IsolateDds(103);
  RuntimeOptions options;
  options.domain_id = DefaultDomainId();
  options.node_name = "oracle_a";
  Runtime runtime("mesh_oracle", options);
  CHECK(runtime.name() == "oracle_a");
  const PipelineTopics topics(runtime.participant());
  dds::Reader<nbv_msgs_msg_dds__StoreAck_> acks(
      runtime.participant(), topics.store_acks, dds::WorkItemQos());
  dds::Reader<nbv_msgs_msg_dds__Dataset_> datasets(
      runtime.participant(), topics.dataset, dds::WorkItemQos());
  Publisher<nbv_msgs_msg_dds__StoreAck_> ack_writer(
      &runtime, topics.store_acks, dds::WorkItemQos());
  Publisher<nbv_msgs_msg_dds__Dataset_> dataset_writer(
      &runtime, topics.dataset, dds::WorkItemQos());
  for (int i = 0; i < 3; ++i) {
    Outgoing<nbv_msgs_msg_dds__StoreAck_> ack;
    ack.msg.scene_id = ack.storage.String("scene");
    ack.msg.snippet_id = i;
    ack.msg.store = ack.storage.String("s");
    REQUIRE(ack_writer.Publish(&ack));
  }
  Outgoing<nbv_msgs_msg_dds__Dataset_> dataset;
  dataset.msg.source = dataset.storage.String("replay");
  REQUIRE(dataset_writer.Publish(&dataset));
  std::vector<uint64_t> ack_seqs, dataset_seqs;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while ((ack_seqs.size() < 3 || dataset_seqs.empty()) && std::chrono::steady_clock::now() < end) {
    acks.Take([&](const nbv_msgs_msg_dds__StoreAck_& m) {
      ack_seqs.push_back(m.header.seq);
      CHECK(std::string(m.header.source) == "oracle_a");
    });
    datasets.Take(
        [&](const nbv_msgs_msg_dds__Dataset_& m) { dataset_seqs.push_back(m.header.seq); });
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  CHECK(ack_seqs == std::vector<uint64_t>{1, 2, 3});
  CHECK(dataset_seqs == std::vector<uint64_t>{1});  // its own count, not the process's
  CHECK(ack_writer.published() == 3);
}

// A work item disposed before its reader took it (a live replay drops the oldest snippet while a
// slow scorer still holds it unread): Cyclone delivers the sample with the instance disposed and
// no separate dispose sample, so Take must report the disposal as well, or the reader's
// bookkeeping (and what it published for the item) would never be released.
TEST_CASE("Reader::Take reports the disposal of an item disposed before it was taken",
          "[components][dds]") {
  IsolateDds(104);
  RuntimeOptions options;
  options.domain_id = DefaultDomainId();
  Runtime runtime("sensor_replay", options);
  const PipelineTopics topics(runtime.participant());
  dds::Reader<nbv_msgs_msg_dds__StoreAck_> reader(
      runtime.participant(), topics.store_acks, dds::WorkItemQos());
  Publisher<nbv_msgs_msg_dds__StoreAck_> writer(&runtime, topics.store_acks, dds::WorkItemQos());
  const auto publish = [&](int snippet) {
    Outgoing<nbv_msgs_msg_dds__StoreAck_> ack;
    ack.msg.scene_id = ack.storage.String("scene");
    ack.msg.snippet_id = snippet;
    ack.msg.store = ack.storage.String("s");
    REQUIRE(writer.Publish(&ack));
  };
  publish(1);  // disposed unread
  publish(2);  // taken, then disposed
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (reader.MatchedWriters() < 1 && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::vector<std::string> events;
  const auto take = [&] {
    reader.Take(
        [&](const nbv_msgs_msg_dds__StoreAck_& m) {
          events.push_back("data " + std::to_string(m.snippet_id));
        },
        [&](const nbv_msgs_msg_dds__StoreAck_& m) {
          events.push_back("disposed " + std::to_string(m.snippet_id));
        });
  };
  DisposeSnippet(&writer.writer(), {"scene", 1});
  while (events.size() < 3 && std::chrono::steady_clock::now() < end) {
    take();
    if (events == std::vector<std::string>{"data 1", "disposed 1", "data 2"} ||
        events == std::vector<std::string>{"data 2", "data 1", "disposed 1"})
      break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  INFO(Catch::StringMaker<std::vector<std::string>>::convert(events));
  REQUIRE(events.size() == 3);
  DisposeSnippet(&writer.writer(), {"scene", 2});
  while (events.size() < 4 && std::chrono::steady_clock::now() < end) {
    take();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  CHECK(events.back() == "disposed 2");
  CHECK(events.size() == 4);  // each disposal once
}

TEST_CASE("RequestStop wakes a waiting waitset at once", "[components][dds]") {
  IsolateDds(104);
  RuntimeOptions options;
  options.domain_id = DefaultDomainId();
  Runtime runtime("waiter", options);
  dds::WaitSet waitset = runtime.MakeWaitSet();
  std::thread stopper([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    RequestStop();
  });
  const auto start = std::chrono::steady_clock::now();
  waitset.Wait(std::chrono::seconds(30));
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  stopper.join();
  CHECK(runtime.ShouldStop());
  CHECK(waited < 20);  // woken by the guard condition, not by the 30 s timeout
}

TEST_CASE("The topic registry lists every pipeline topic by its wire name", "[components]") {
  for (const char* name : {dds::kSceneCalibrationTopic,
                           dds::kSceneMeshTopic,
                           dds::kDatasetTopic,
                           dds::kSnippetTopic,
                           dds::kCandidatesTopic,
                           dds::kOracleLabelsTopic,
                           dds::kVinScoresTopic,
                           dds::kNextViewTopic,
                           dds::kStoreAckTopic,
                           dds::kEpisodeStepsTopic,
                           dds::kFocusTopic,
                           dds::kWorkersTopic,
                           dds::kStatusTopic}) {
    const TopicInfo* topic = FindTopic(name);
    REQUIRE(topic != nullptr);
    CHECK(topic->name.rfind("rt/nbv/", 0) == 0);
    CHECK(topic->type.rfind("nbv_msgs::msg::dds_::", 0) == 0);
    CHECK(topic->type.back() == '_');
  }
  CHECK(FindTopic("/nbv/snippets") == FindTopic("rt/nbv/snippets"));
  CHECK(FindTopic("nbv/snippets") == FindTopic("rt/nbv/snippets"));
  CHECK(FindTopic("nbv/nothing") == nullptr);
  CHECK(Topics().size() == 13);
}

TEST_CASE("RunContainerMain refuses unknown nodes and bad arguments before starting any",
          "[components]") {
  const std::vector<ComponentInfo> none;
  auto run = [&](std::vector<std::string> args) {
    args.insert(args.begin(), "nbv_container");
    std::vector<char*> argv;
    for (std::string& arg : args) argv.push_back(arg.data());
    return RunContainerMain(static_cast<int>(argv.size()), argv.data(), none);
  };
  CHECK(run({"--node", "mesh_oracle"}) == 1);  // unknown component
  CHECK(run({"--bogus"}) == 1);
  CHECK(run({}) == 1);
  CHECK(run({"--help"}) == 0);
}

}  // namespace
}  // namespace nbv::components
