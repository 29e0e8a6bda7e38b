// SPDX-License-Identifier: Apache-2.0
// Mesh-free guidance over DDS: a recording in MPS layout without a mesh, replayed by sensor_replay
// at its own pace into candidate_generator and vin_scorer (real processes on loopback), gives a
// recommendation on nbv/next_view for every snippet, and each equals nbv_guide's for the same
// recording, byte for byte (latency aside).
#include <signal.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "components/dds/qos_profiles.h"
#include "components/runtime/runtime.h"
#include "components/vin_scorer/next_view_message.h"
#include "tests/support/child_process.h"
#include "tests/support/dds_processes.h"
#include "tests/support/synthetic_scene.h"
#include "tests/support/temp_dir.h"
// Last: it includes <resolv.h>, whose _res macro breaks Eigen headers included after it.
#include <httplib.h>  // NOLINT(build/include_order)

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

// `scene` written as an MPS recording without its mesh, at out/recording.
std::string ExportRecording(const TempDir& out, const std::string& scene) {
  const std::string recording = out.File("recording");
  std::string output;
  REQUIRE(testing::RunCommand(
              testing::BinDir() + "/nbv_scene export-mps " + scene + " --out " + recording,
              &output) == 0);
  return recording;
}

// guidance_server on `port` (0: any free one); `*port` is the one it serves on.
std::unique_ptr<testing::ChildProcess> StartGuidanceServer(int* port) {
  auto server = std::make_unique<testing::ChildProcess>(std::vector<std::string>{
      "/bin/sh",
      "-c",
      "exec " + testing::BinDir() + "/guidance_server --set port=" + std::to_string(*port) +
          " 2>&1"});
  *port = -1;
  for (std::string line; *port < 0 && server->ReadLine(&line);) {
    const size_t at = line.find("guidance page on http://127.0.0.1:");
    if (at != std::string::npos) *port = std::stoi(line.substr(at + 34));
  }
  REQUIRE(*port > 0);
  return server;
}

TEST_CASE(
    "Guidance over DDS: a mesh-free MPS recording gets a recommendation for every snippet, equal "
    "to nbv_guide's",
    "[dds][guidance]") {
  testing::IsolateDds("guidance");
  TempDir out;
  const std::string recording = ExportRecording(out, testing::SmallSyntheticScene());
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

// Chromium in headless mode (SwiftShader WebGL) loads the live page and dumps its DOM after
// *wait_ms; #nbv-state is what the page shows once its first event has arrived. On a loaded machine
// loading three.js and starting WebGL can take longer than the wait: the wait doubles (up to 32 s)
// until the page shows a state, and the next call starts from the wait that worked. The page's
// "unreachable" state counts as none: when the wait runs out first, Chromium stops loading the
// page, which also closes its event stream, and the page says so (the server never went away).
constexpr char kStreamLost[] = "stale: the guidance server is unreachable";  // guidance.js
nlohmann::json PageState(const TempDir& dir, int port, int* wait_ms) {
  for (; *wait_ms <= 32000; *wait_ms *= 2) {
    std::string dom;
    REQUIRE(testing::RunCommand(
                "timeout 90 chromium --headless --no-sandbox --use-gl=angle "
                "--use-angle=swiftshader-webgl --enable-unsafe-swiftshader --window-size=1280,800 "
                "--user-data-dir=" +
                    dir.File("chromium-profile") + " --timeout=" + std::to_string(*wait_ms) +
                    " --dump-dom http://127.0.0.1:" + std::to_string(port) + "/",
                &dom,
                false) == 0);
    const std::string open = "<pre id=\"nbv-state\" hidden=\"\">";
    const size_t begin = dom.find(open);
    INFO("the page after " << *wait_ms << " ms:\n" << dom.substr(0, 2000));
    REQUIRE(begin != std::string::npos);
    std::string text =
        dom.substr(begin + open.size(), dom.find("</pre>", begin) - begin - open.size());
    for (const auto& [entity, character] : std::vector<std::pair<std::string, std::string>>{
             {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&amp;", "&"}}) {
      for (size_t at; (at = text.find(entity)) != std::string::npos;)
        text.replace(at, entity.size(), character);
    }
    if (text.empty()) continue;
    nlohmann::json state = nlohmann::json::parse(text);
    if (state.at("status").get<std::string>().rfind(kStreamLost, 0) != 0) return state;
  }
  FAIL("the page never showed a state, not even after 32 s");
  return {};
}

TEST_CASE(
    "Guidance page: in Chromium, the instruction and the highlighted candidate follow the stream "
    "and match nbv/next_view",
    "[dds][guidance]") {
  testing::IsolateDds("guidance_page");
  TempDir out;
  const std::string recording = ExportRecording(out, testing::SmallSyntheticScene());
  // What the page must say for each snippet: nbv_guide's line and pick for it.
  std::string text;
  REQUIRE(testing::RunCommand(
              testing::BinDir() + "/nbv_guide --scene " + recording, &text, false) == 0);
  std::vector<std::string> instruction;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) instruction.push_back(line);
  const std::map<int, std::string> expected = GuideLines(recording, "");
  REQUIRE(instruction.size() == expected.size());

  int port = 0;
  const std::unique_ptr<testing::ChildProcess> server = StartGuidanceServer(&port);
  int wait_ms = 3000;
  CHECK(PageState(out, port, &wait_ms).at("status") == "waiting for the first snippet");
  auto scorer = testing::StartComponent("vin_scorer");
  auto candidates = testing::StartComponent("candidate_generator");
  // One update per recording second, replayed at a tenth of its pace: an update every 10 s, about
  // a page load in Chromium on a loaded machine, so that successive loads see successive updates.
  auto replay = testing::StartComponent(
      "sensor_replay",
      {"scene_dirs=" + recording, "pace=realtime", "speed=0.1", "max_in_flight=64"});
  std::set<int> seen;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(150);
  while (seen.size() < 2 && std::chrono::steady_clock::now() < deadline) {
    const nlohmann::json state = PageState(out, port, &wait_ms);
    if (!state.contains("snippet_id") || state.at("stale").get<bool>() ||
        state.at("status").get<std::string>().rfind("waiting", 0) == 0)
      continue;
    const int snippet = state.at("snippet_id").get<int>();
    INFO("snippet " << snippet);
    CHECK(state.at("status") == instruction.at(snippet));
    CHECK(state.at("best_shell_index") ==
          nlohmann::json::parse(expected.at(snippet)).at("best").at("shell_index"));
    seen.insert(snippet);
  }
  CHECK(seen.size() >= 2);  // the page followed the stream
  CHECK(testing::WaitOrKill(replay.get(), std::chrono::seconds(60)) == 0);
}

// The page's state from guidance_server's /state (null while the server is down).
nlohmann::json ServerState(int port) {
  httplib::Client client("127.0.0.1", port);
  client.set_connection_timeout(0, 200000);
  const httplib::Result result = client.Get("/state");
  if (!result || result->status != 200) return nullptr;
  return nlohmann::json::parse(result->body);
}

// Faults mid-stream: each of candidate_generator, vin_scorer and guidance_server is SIGKILLed while
// a recording streams at 10 Hz and started again (as nbv_launch's restart: on-failure would). The
// page must go stale (or, for the server, be unreachable), then show a recommendation again, and
// never one for a snippet older than a snippet it showed before. How long each takes is reported
// by bench/guidance_bench.sh, not asserted here.
TEST_CASE(
    "Guidance faults: a killed candidate_generator, vin_scorer or guidance_server makes the page "
    "stale, then it recovers",
    "[dds][guidance]") {
  testing::IsolateDds("guidance_faults");
  TempDir out;
  // A one-room walk of 20 s, long enough for three faults.
  std::string made;
  REQUIRE(testing::RunCommand(testing::BinDir() + "/nbv_sim --out " + out.File("scene") +
                                  " --seed 11 --rooms 1 --duration 20",
                              &made) == 0);
  const std::string recording = ExportRecording(out, out.File("scene"));
  int port = 0;
  std::unique_ptr<testing::ChildProcess> server = StartGuidanceServer(&port);
  std::map<std::string, std::unique_ptr<testing::ChildProcess>> components;
  components["vin_scorer"] = testing::StartComponent("vin_scorer");
  components["candidate_generator"] =
      testing::StartComponent("candidate_generator", {"snippets.stride_frames=1"});
  // 10 updates per recording second at half its pace: about 40 s of stream.
  auto replay = testing::StartComponent("sensor_replay",
                                        {"scene_dirs=" + recording,
                                         "pace=realtime",
                                         "speed=0.5",
                                         "snippets.stride_frames=1",
                                         "max_in_flight=16"});
  int newest_shown = -1;
  // Polls the page state until `done` holds (false after 20 s).
  const auto wait_for = [&](const std::function<bool(const nlohmann::json&)>& done) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < deadline) {
      const nlohmann::json state = ServerState(port);
      if (!state.is_null() && !state.at("recommendation").is_null()) {
        const int shown = state.at("recommendation").at("snippet_id").get<int>();
        CHECK(shown == state.at("snippet_id").get<int>());
        CHECK(shown >= newest_shown);  // never a recommendation for an older pose
        newest_shown = std::max(newest_shown, shown);
      }
      if (done(state)) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return false;
  };
  const auto recommending = [](const nlohmann::json& state) {
    return !state.is_null() && !state.at("stale").get<bool>() &&
           !state.at("recommendation").is_null() &&
           state.at("recommendation").at("valid").get<bool>();
  };
  REQUIRE(wait_for(recommending));
  for (const std::string name : {"candidate_generator", "vin_scorer"}) {
    INFO(name);
    components[name]->Kill(SIGKILL);
    components[name]->Wait();
    CHECK(wait_for([](const nlohmann::json& state) {
      return !state.is_null() && state.at("stale").get<bool>();
    }));
    components[name] =
        testing::StartComponent(name,
                                name == std::string("candidate_generator")
                                    ? std::vector<std::string>{"snippets.stride_frames=1"}
                                    : std::vector<std::string>{});
    const int before = newest_shown;
    CHECK(wait_for([&](const nlohmann::json& state) {
      return recommending(state) && state.at("snippet_id").get<int>() > before;
    }));
  }
  server->Kill(SIGKILL);
  server->Wait();
  CHECK(ServerState(port).is_null());  // the page shows the server unreachable
  newest_shown = -1;                   // a new server: its own history
  const int same_port = port;
  server = StartGuidanceServer(&port);
  CHECK(port == same_port);
  CHECK(wait_for(recommending));
  CHECK(testing::WaitOrKill(replay.get(), std::chrono::seconds(60)) == 0);
}

}  // namespace
}  // namespace nbv
