// SPDX-License-Identifier: Apache-2.0
// Mesh-free guidance over DDS: a recording in MPS layout without a mesh, replayed by sensor_replay
// at its own pace into candidate_generator and vin_scorer (real processes on loopback), gives a
// recommendation on nbv/next_view for every snippet, and each equals nbv_guide's for the same
// recording, byte for byte (latency aside).
#include <catch2/catch.hpp>
#include <chrono>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "components/dds/qos_profiles.h"
#include "components/runtime/runtime.h"
#include "components/vin_scorer/next_view_message.h"
#include "tests/support/dds_processes.h"
#include "tests/support/synthetic_scene.h"
#include "tests/support/temp_dir.h"

namespace nbv {
namespace {

using testing::TempDir;

// nbv_guide --json of `recording`, by snippet id, without latency_ms.
std::map<int, std::string> GuideLines(const std::string& recording, const std::string& extra) {
  std::string output;
  REQUIRE(testing::RunCommand(
              testing::BinDir() + "/nbv_guide --json --scene " + recording + " " + extra,
              &output,
              false) == 0);
  std::map<int, std::string> lines;
  std::istringstream stream(output);
  for (std::string line; std::getline(stream, line);) {
    nlohmann::json json = nlohmann::json::parse(line);
    json.erase("latency_ms");
    lines[json.at("snippet_id").get<int>()] = json.dump();
  }
  return lines;
}

TEST_CASE(
    "Guidance over DDS: a mesh-free MPS recording gets a recommendation for every snippet, equal "
    "to nbv_guide's",
    "[dds][guidance]") {
  testing::IsolateDds("guidance");
  TempDir out;
  const std::string recording = out.File("recording");
  std::string exported;
  REQUIRE(testing::RunCommand(testing::BinDir() + "/nbv_scene export-mps " +
                                  testing::SmallSyntheticScene() + " --out " + recording,
                              &exported) == 0);
  const std::map<int, std::string> expected = GuideLines(recording, "");
  REQUIRE(expected.size() >= 3);

  // The test's own subscriber, started first: every recommendation, converted back.
  dds::Participant participant(components::DefaultDomainId());
  dds::Topic topic(
      participant, &nbv_msgs_msg_dds__NextView__desc, dds::kNextViewTopic, dds::WorkItemQos());
  dds::Reader<nbv_msgs_msg_dds__NextView_> reader(participant, topic, dds::WorkItemQos());
  auto scorer = testing::StartComponent("vin_scorer");
  auto candidates = testing::StartComponent("candidate_generator");
  auto replay = testing::StartComponent(
      "sensor_replay", {"scene_dirs=" + recording, "pace=realtime", "speed=4", "max_in_flight=64"});
  std::map<int, std::string> received;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (received.size() < expected.size() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    reader.Take([&](const nbv_msgs_msg_dds__NextView_& msg) {
      const guidance::Recommendation r = components::RecommendationFromMessage(msg);
      CHECK(r.latency_ms >= 0);
      CHECK(r.latency_ms < 60000);
      received[r.snippet_id] = guidance::RecommendationJson(r, false);
    });
  }
  CHECK(testing::WaitOrKill(replay.get(), std::chrono::seconds(60)) == 0);
  REQUIRE(received.size() == expected.size());
  int valid = 0;
  for (const auto& [snippet, line] : expected) {
    INFO("snippet " << snippet);
    CHECK(received.at(snippet) == line);
    valid += nlohmann::json::parse(line).at("valid").get<bool>();
  }
  CHECK(valid == static_cast<int>(expected.size()));
}

}  // namespace
}  // namespace nbv
