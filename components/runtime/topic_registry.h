// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "components/dds/dds.h"

namespace nbv::components {

// The project's topics, for nbv_topic: name, IDL type, key, QoS summary, and a way to subscribe
// with the topic's own QoS and turn each sample into JSON. Mirrors the topic table in
// docs/pipeline.md.
struct TopicInfo {
  std::string name;  // DDS name, e.g. rt/nbv/snippets
  std::string type;  // as on the wire, e.g. nbv_msgs::msg::dds_::Snippet_
  std::string key;
  std::string qos;  // human-readable summary
  // Subscribes and calls on_sample with each sample as JSON until `keep_going` returns false.
  std::function<void(const dds::Participant&,
                     const std::function<void(const nlohmann::json&)>& on_sample,
                     const std::function<bool()>& keep_going)>
      subscribe;
};

const std::vector<TopicInfo>& Topics();
// Accepts the DDS name or the ROS-style name ("/nbv/snippets", "nbv/snippets").
const TopicInfo* FindTopic(const std::string& name);

}  // namespace nbv::components
