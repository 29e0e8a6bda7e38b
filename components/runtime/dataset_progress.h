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

  // Takes what arrived; true once every known dataset is complete. A source that went away keeps
  // its last state, so a restarting view_executor still holds the others back.
  bool AllComplete() {
    reader_.Take(
        [&](const nbv_msgs_msg_dds__Dataset_& msg) { complete_[msg.source] = msg.complete; });
    if (static_cast<int>(complete_.size()) < std::max(1, runtime_->expected_datasets()))
      return false;
    for (const auto& [source, complete] : complete_) {
      if (!complete) return false;
    }
    return true;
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
};

}  // namespace nbv::components
