// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "components/runtime/runtime.h"

namespace nbv::components {

// What a worker knows of the datasets on nbv/dataset (keyed by source: each sensor_replay, and a
// view_executor that records its episodes). Once every source that announced itself reports its
// dataset complete, every snippet has been stored or reported, so a worker has nothing left to do
// and exits instead of lingering as an orphan, and store_writer finalises.
class DatasetProgress {
 public:
  DatasetProgress(Runtime* runtime, const dds::Topic& dataset_topic)
      : runtime_(runtime), reader_(runtime->participant(), dataset_topic, dds::WorkItemQos()) {}

  dds_entity_t reader() const { return reader_.get(); }

  // Takes what arrived.
  void Take() {
    reader_.Take([&](const nbv_msgs_msg_dds__Dataset_& msg) {
      complete_[msg.source] = msg.complete;
      std::vector<std::string>& scenes = scenes_[msg.source];
      scenes.clear();
      for (uint32_t i = 0; i < msg.scene_ids._length; ++i)
        scenes.push_back(msg.scene_ids._buffer[i]);
    });
  }

  // Takes what arrived; true once every known dataset is complete. A source that went away keeps
  // its last state, so a restarting view_executor still holds the others back.
  bool AllComplete() {
    Take();
    if (static_cast<int>(complete_.size()) < std::max(1, runtime_->expected_datasets()))
      return false;
    for (const auto& [source, complete] : complete_) {
      if (!complete) return false;
    }
    return true;
  }

  // Why two sources' datasets cannot be recorded together: a scene id both announce (two scenes,
  // or one scene replayed twice, whose snippets would share keys); "" when there is none.
  std::string SharedSceneId() const {
    std::map<std::string, std::string> source_of;
    for (const auto& [source, scenes] : scenes_) {
      for (const std::string& scene : scenes) {
        const auto [first, added] = source_of.emplace(scene, source);
        if (!added && first->second != source) {
          return "the sources " + first->second + " and " + source + " both announce scene '" +
                 scene + "': their snippets would share keys; give the scenes distinct ids";
        }
      }
    }
    return "";
  }

  // The sources that announced a dataset, each once.
  std::vector<std::string> sources() const {
    std::vector<std::string> names;
    for (const auto& entry : complete_) names.push_back(entry.first);
    return names;
  }

  // AllComplete(), and then logs it and sends the worker's final heartbeat with its counters.
  bool Finished(uint64_t processed, uint64_t errors, const std::string& last_error) {
    if (!AllComplete()) return false;
    runtime_->Log("info", "every dataset is complete: exiting");
    runtime_->Heartbeat("finished", processed, errors, last_error, true);
    return true;
  }

 private:
  Runtime* runtime_;
  dds::Reader<nbv_msgs_msg_dds__Dataset_> reader_;
  std::map<std::string, bool> complete_;
  std::map<std::string, std::vector<std::string>> scenes_;  // announced scene ids per source
};

}  // namespace nbv::components
