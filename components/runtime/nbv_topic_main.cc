// SPDX-License-Identifier: Apache-2.0
// nbv_topic: list the project's topics, show what is on the wire, print samples, or measure rates.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <iostream>
#include <map>
#include <utility>

#include "components/runtime/runtime.h"
#include "components/runtime/topic_registry.h"
#include "util/errors.h"

int main(int argc, char** argv) {
  using namespace nbv::components;
  CLI::App app{"Inspect the nbv topics from a shell (DDS domain: $NBV_DDS_DOMAIN or --domain)."};
  app.require_subcommand(1);
  std::string name;
  int domain = 0;
  try {
    domain = nbv::components::DefaultDomainId();
  } catch (const std::exception& error) {
    std::cerr << "nbv_topic: error: " << error.what() << "\n";
    return 1;
  }
  int count = 0;
  double seconds = 0;
  bool json = false;
  app.add_option("--domain", domain, "DDS domain id")->capture_default_str();
  app.add_subcommand("list", "Topics with their types, keys and QoS");
  CLI::App* discover = app.add_subcommand(
      "discover", "Topics and types that other participants on the domain write or read");
  double discover_seconds = 3;
  discover->add_option("--timeout", discover_seconds, "Listen this many seconds")
      ->capture_default_str();
  CLI::App* echo = app.add_subcommand("echo", "Print samples as they arrive");
  echo->add_option("TOPIC", name, "e.g. nbv/oracle_labels")->required();
  echo->add_flag("--json", json, "One JSON object per line (default: a short line per sample)");
  echo->add_option("--count", count, "Stop after this many samples");
  echo->add_option("--timeout", seconds, "Stop after this many seconds");
  CLI::App* hz = app.add_subcommand("hz", "Print the sample rate once per second");
  hz->add_option("TOPIC", name, "e.g. nbv/snippets")->required();
  hz->add_option("--timeout", seconds, "Stop after this many seconds");
  CLI11_PARSE(app, argc, argv);
  try {
    if (app.got_subcommand("list")) {
      for (const TopicInfo& topic : Topics()) {
        std::printf("%-22s %-38s key: %-22s %s\n",
                    topic.name.substr(2).c_str(),
                    topic.type.c_str(),
                    topic.key.c_str(),
                    topic.qos.c_str());
      }
      return 0;
    }
    if (app.got_subcommand("discover")) {
      const nbv::dds::Participant participant(domain);
      std::map<std::pair<std::string, std::string>, std::pair<int, int>> counts;
      for (const nbv::dds::DiscoveredEndpoint& endpoint : nbv::dds::DiscoverEndpoints(
               participant,
               std::chrono::milliseconds(static_cast<int64_t>(discover_seconds * 1000)))) {
        auto& [writers, readers] = counts[{endpoint.topic_name, endpoint.type_name}];
        ++(endpoint.is_writer ? writers : readers);
      }
      for (const auto& [topic_type, count] : counts) {
        std::printf("%-24s %-40s writers %d readers %d\n",
                    topic_type.first.c_str(),
                    topic_type.second.c_str(),
                    count.first,
                    count.second);
      }
      return 0;
    }
    const TopicInfo* topic = FindTopic(name);
    if (topic == nullptr)
      throw nbv::ConfigError("unknown topic '" + name + "' (see nbv_topic list)");
    InstallShutdownHandlers();
    RuntimeOptions options;
    options.domain_id = domain;
    options.status_period_s = 1e9;  // a tool, not a component: no heartbeats
    Runtime runtime("nbv_topic", options);
    const auto start = std::chrono::steady_clock::now();
    auto elapsed = [&] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    int received = 0;
    std::deque<double> arrivals;
    double last_print = 0;
    topic->subscribe(
        runtime.participant(),
        [&](const nlohmann::json& sample) {
          ++received;
          if (app.got_subcommand("echo")) {
            if (json) {
              std::cout << sample.dump() << std::endl;
            } else {
              nlohmann::json brief = sample;
              brief.erase("rri");
              brief.erase("expected_score");
              brief.erase("expected_rri");
              std::cout << topic->name.substr(2) << ": " << brief.dump() << std::endl;
            }
          } else {
            arrivals.push_back(elapsed());
          }
        },
        [&] {
          if (runtime.ShouldStop() || (count > 0 && received >= count) ||
              (seconds > 0 && elapsed() > seconds))
            return false;
          if (app.got_subcommand("hz") && elapsed() - last_print >= 1.0) {
            last_print = elapsed();
            while (!arrivals.empty() && arrivals.front() < last_print - 5.0) arrivals.pop_front();
            std::printf("%s: %.2f Hz over the last %.0f s (%d samples in all)\n",
                        topic->name.substr(2).c_str(),
                        arrivals.size() / std::min(5.0, std::max(last_print, 1e-3)),
                        std::min(5.0, last_print),
                        received);
            std::fflush(stdout);
          }
          return true;
        });
  } catch (const std::exception& error) {
    std::cerr << "nbv_topic: error: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
