// SPDX-License-Identifier: Apache-2.0
// nbv_topic: list the project's topics, show what is on the wire, print samples, or measure rates.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <iostream>
#include <map>
#include <optional>
#include <thread>
#include <utility>

#include "aria/entities.h"
#include "components/dds/qos_profiles.h"
#include "components/messages/conversions.h"
#include "components/runtime/pipeline_topics.h"
#include "components/runtime/runtime.h"
#include "components/runtime/topic_registry.h"
#include "geometry/rig_frames.h"
#include "util/csv_reader.h"
#include "util/errors.h"

namespace {

using namespace nbv::components;

// The focus's entity: a user's box, or the scene's object by uid or class from its latched
// calibration (a class with several objects is refused with their uids).
nbv::aria::Entity ResolveFocusEntity(Runtime& runtime,
                                     const std::string& scene_id,
                                     const std::string& entity_spec,
                                     const std::string& box_spec,
                                     std::chrono::duration<double> wait) {
  if (entity_spec.empty() == box_spec.empty())
    throw nbv::ConfigError("focus: give one of --entity and --box");
  if (!box_spec.empty())
    return nbv::aria::ParseEntityBox(box_spec, -1, "--box", nbv::geometry::kMaxWorldCoordinateM);
  const PipelineTopics topics(runtime.participant());
  nbv::dds::Reader<nbv_msgs_msg_dds__SceneCalibration_> reader(
      runtime.participant(), topics.scene_calibration, nbv::dds::WorkItemQos());
  std::optional<std::vector<nbv::aria::Entity>> entities;
  const auto deadline = std::chrono::steady_clock::now() + wait;
  while (!entities && std::chrono::steady_clock::now() < deadline && !runtime.ShouldStop()) {
    reader.Take([&](const nbv_msgs_msg_dds__SceneCalibration_& msg) {
      if (scene_id == msg.scene_id) entities = EntitiesFromMessage(msg);
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (!entities)
    throw nbv::ConfigError("focus: no calibration of scene " + scene_id + " on nbv/" +
                           "scene_calibration within " + std::to_string(wait.count()) +
                           " s (is sensor_replay running on this domain?)");
  std::vector<const nbv::aria::Entity*> matches;
  const std::optional<int64_t> uid = nbv::ParseInt64(entity_spec);
  std::string uids;
  for (const nbv::aria::Entity& e : *entities) {
    if (uid ? e.uid == *uid : e.class_name == entity_spec) {
      matches.push_back(&e);
      uids += (uids.empty() ? "" : ", ") + std::to_string(e.uid);
    }
  }
  if (matches.empty())
    throw nbv::ConfigError("focus: scene " + scene_id + " has no object " + entity_spec);
  if (matches.size() > 1)
    throw nbv::ConfigError("focus: scene " + scene_id + " has " + std::to_string(matches.size()) +
                           " objects of class " + entity_spec + " (uids " + uids +
                           "): give one by uid");
  return *matches.front();
}

// Publishes the focus and holds it (its writer keeps the latched sample) until stopped or
// `seconds` (> 0) have passed, then disposes it, which clears it.
int HoldFocus(Runtime& runtime,
              const std::string& scene_id,
              const nbv::aria::EntityFocus& focus,
              double seconds) {
  const PipelineTopics topics(runtime.participant());
  Publisher<nbv_msgs_msg_dds__Focus_> writer(&runtime, topics.focus, nbv::dds::WorkItemQos());
  auto out = ToMessage(scene_id, focus);
  if (!writer.Publish(out.get())) return 1;
  std::printf(
      "nbv_topic: focus of scene %s on entity %lld (%s), weights %g / %g; held until "
      "stopped\n",
      scene_id.c_str(),
      static_cast<long long>(focus.entity.uid),
      focus.entity.class_name.c_str(),
      focus.entity_weight,
      focus.scene_weight);
  std::fflush(stdout);
  const auto start = std::chrono::steady_clock::now();
  while (
      !runtime.ShouldStop() &&
      (seconds <= 0 ||
       std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < seconds))
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  writer.writer().Dispose(out->msg);
  std::printf("nbv_topic: focus of scene %s cleared\n", scene_id.c_str());
  return 0;
}

}  // namespace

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
  CLI::App* focus = app.add_subcommand(
      "focus",
      "Set a scene's focus on nbv/focus (docs/entities.md) and hold it until stopped (Ctrl-C or "
      "--timeout), which clears it");
  std::string scene_id, entity_spec, box_spec;
  nbv::aria::EntityFocus weights;
  double wait_s = 30;
  focus->add_option("--scene", scene_id, "Scene id")->required();
  focus->add_option("--entity",
                    entity_spec,
                    "The scene's object by uid, or the first of a class (from the scene's "
                    "calibration on nbv/scene_calibration)");
  focus->add_option("--box", box_spec, "A box of your own: cx,cy,cz,sx,sy,sz[,yaw_deg[,class]]");
  focus->add_option("--entity-weight", weights.entity_weight, "eq. 51's w_e")
      ->capture_default_str();
  focus->add_option("--scene-weight", weights.scene_weight, "eq. 51's lambda_scene")
      ->capture_default_str();
  focus->add_option("--wait", wait_s, "Seconds to wait for the scene's calibration")
      ->capture_default_str();
  focus->add_option("--timeout", seconds, "Clear the focus and stop after this many seconds");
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
    if (app.got_subcommand("focus")) {
      InstallShutdownHandlers();
      RuntimeOptions options;
      options.domain_id = domain;
      options.status_period_s = 1e9;
      Runtime runtime("nbv_topic", options);
      weights.entity = ResolveFocusEntity(
          runtime, scene_id, entity_spec, box_spec, std::chrono::duration<double>(wait_s));
      return HoldFocus(runtime, scene_id, weights, seconds);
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
