// SPDX-License-Identifier: Apache-2.0
#include "components/guidance_server/guidance_server_node.h"

#include <chrono>
#include <cmath>
#include <thread>

#include "components/guidance_server/guidance_page.h"
#include "components/messages/conversions.h"
#include "components/vin_scorer/next_view_message.h"
#include "util/atomic_file.h"
#include "util/errors.h"
#include "util/options_check.h"
// Last: it includes <resolv.h>, whose _res macro breaks Eigen headers included after it.
#include <httplib.h>  // NOLINT(build/include_order)

namespace nbv::components {

bool GuidanceServerOptions::Check(std::string* error) const {
  return OptionsCheck("guidance_server", error)
      .Require(port >= 0 && port <= 65535, "port", "0 <= port <= 65535", port)
      .Require(std::isfinite(stale_after_s) && stale_after_s > 0 && stale_after_s <= 60,
               "stale_after_s",
               "0 < stale_after_s <= 60",
               stale_after_s)
      .Require(!address.empty(), "address", "not empty", 0)
      .ok();
}

GuidanceServerNode::GuidanceServerNode(Runtime* runtime, const GuidanceServerOptions& options)
    : runtime_(runtime),
      options_(options),
      topics_(runtime->participant()),
      state_(std::chrono::milliseconds(std::lround(options.stale_after_s * 1000))) {
  std::string error;
  if (!options.Check(&error)) throw ConfigError(error);
}

int GuidanceServerNode::Run() {
  dds::Reader<nbv_msgs_msg_dds__Snippet_> snippets(
      runtime_->participant(), topics_.snippets, dds::WorkItemQos());
  dds::Reader<nbv_msgs_msg_dds__CandidateSet_> candidates(
      runtime_->participant(), topics_.candidates, dds::WorkItemQos());
  dds::Reader<nbv_msgs_msg_dds__VinScores_> scores(
      runtime_->participant(), topics_.vin_scores, dds::WorkItemQos());
  dds::Reader<nbv_msgs_msg_dds__NextView_> next_views(
      runtime_->participant(), topics_.next_view, dds::WorkItemQos());
  dds::WaitSet waitset = runtime_->MakeWaitSet();
  for (const dds_entity_t reader :
       {snippets.get(), candidates.get(), scores.get(), next_views.get()})
    waitset.Attach(reader);

  httplib::Server server;
  const std::string page = GuidancePageHtml();
  server.Get("/", [&](const httplib::Request&, httplib::Response& res) {
    res.set_content(page, "text/html; charset=utf-8");
  });
  for (const auto& [route, file] : GuidancePageScripts()) {
    const std::string content = ReadFile(file);
    server.Get(route, [content](const httplib::Request&, httplib::Response& res) {
      res.set_content(content, "text/javascript");
    });
  }
  server.Get("/state", [&](const httplib::Request&, httplib::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    res.set_content(json_, "application/json");
  });
  server.Get("/events", [&](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-cache");
    res.set_chunked_content_provider(
        "text/event-stream",
        [&, sent = uint64_t{UINT64_MAX}](size_t, httplib::DataSink& sink) mutable {
          std::unique_lock<std::mutex> lock(mutex_);
          changed_.wait_for(lock, std::chrono::seconds(1), [&] {
            return json_version_ != sent || runtime_->ShouldStop();
          });
          if (runtime_->ShouldStop()) return false;
          std::string event = ": alive\n\n";  // a comment keeps the connection open
          if (json_version_ != sent) {
            // The first event also asks the page to reconnect 0.5 s after a lost connection (a
            // restarted server), not after the browser's default of about 3 s.
            event =
                std::string(sent == UINT64_MAX ? "retry: 500\n" : "") + "data: " + json_ + "\n\n";
            sent = json_version_;
          }
          lock.unlock();
          return sink.write(event.data(), event.size());
        });
  });
  const int port =
      options_.port == 0
          ? server.bind_to_any_port(options_.address)
          : (server.bind_to_port(options_.address, options_.port) ? options_.port : -1);
  if (port < 0) {
    throw SystemError("guidance_server: cannot listen on " + options_.address + ":" +
                      std::to_string(options_.port) + " (in use? set port=0 for any free one)");
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    json_ = state_.Json();
  }
  std::thread http([&] { server.listen_after_bind(); });
  runtime_->Log("info",
                "guidance page on http://" + options_.address + ":" + std::to_string(port) + "/");

  const auto publish = [&] {  // under mutex_
    if (state_.version() == json_version_) return;
    json_ = state_.Json();
    json_version_ = state_.version();
    changed_.notify_all();
  };
  uint64_t processed = 0;
  while (!runtime_->ShouldStop()) {
    waitset.Wait(std::chrono::milliseconds(100));
    std::lock_guard<std::mutex> lock(mutex_);
    const auto now = GuidanceState::Clock::now();
    snippets.Take([&](const nbv_msgs_msg_dds__Snippet_& msg) {
      try {
        state_.OnSnippet(FromMessage(msg), now);
      } catch (const std::exception& error) {
        runtime_->Log("error", std::string("refused snippet: ") + error.what());
      }
    });
    candidates.Take([&](const nbv_msgs_msg_dds__CandidateSet_& msg) {
      try {
        state_.OnCandidates(msg.scene_id, msg.snippet_id, FromMessage(msg));
      } catch (const std::exception& error) {
        runtime_->Log("error", std::string("refused candidates: ") + error.what());
      }
    });
    scores.Take([&](const nbv_msgs_msg_dds__VinScores_& msg) {
      state_.OnScores(msg.scene_id,
                      msg.snippet_id,
                      std::vector<float>(msg.expected_score._buffer,
                                         msg.expected_score._buffer + msg.expected_score._length));
    });
    next_views.Take([&](const nbv_msgs_msg_dds__NextView_& msg) {
      try {
        state_.OnNextView(RecommendationFromMessage(msg));
        ++processed;
      } catch (const std::exception& error) {
        runtime_->Log("error", std::string("refused next view: ") + error.what());
      }
    });
    state_.Tick(now);
    publish();
    runtime_->Heartbeat("running", processed, 0, "");
  }
  changed_.notify_all();
  server.stop();
  http.join();
  return 0;
}

ComponentInfo GuidanceServerComponent() {
  class Server : public Component {
   public:
    void RegisterParameters(ParameterSet* p) override {
      p->Add("address", &options_.address, "address the page is served on (loopback by default)");
      p->Add("port", &options_.port, "TCP port of the page (0: any free one, logged)");
      p->Add("stale_after_s",
             &options_.stale_after_s,
             "the page says the guidance is stale when the newest snippet has waited this long "
             "for its recommendation");
    }
    int Run(Runtime* runtime) override { return GuidanceServerNode(runtime, options_).Run(); }

   private:
    GuidanceServerOptions options_;
  };
  return {"guidance_server",
          "Serve the live next-view guidance page (nbv/next_view with its snippet and candidates).",
          [] { return std::make_unique<Server>(); }};
}

}  // namespace nbv::components
