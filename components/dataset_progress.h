// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <map>
#include <string>

#include "components/runtime.h"

namespace nbv::components {

// What a worker knows of the datasets being replayed (nbv/dataset, keyed by source). Once every
// replay that announced itself reports its dataset complete, every snippet has been stored or
// reported, so a worker has nothing left to do and exits instead of lingering as an orphan.
class DatasetProgress {
 public:
  DatasetProgress(Runtime* runtime, const dds::Topic& dataset_topic)
      : runtime_(runtime), reader_(runtime->participant(), dataset_topic, dds::WorkItemQos()) {}

  dds_entity_t reader() const { return reader_.get(); }

  // Takes what arrived; true once every known dataset is complete, after logging it and sending
  // the worker's final heartbeat with its counters.
  bool Finished(uint64_t processed, uint64_t errors, const std::string& last_error) {
    reader_.Take([&](const nbv_msg_Dataset& msg) { complete_[msg.source] = msg.complete; });
    if (complete_.empty()) return false;
    for (const auto& [source, complete] : complete_) {
      if (!complete) return false;
    }
    runtime_->Log("info", "every dataset is complete: exiting");
    runtime_->Heartbeat("finished", processed, errors, last_error, true);
    return true;
  }

 private:
  Runtime* runtime_;
  dds::Reader<nbv_msg_Dataset> reader_;
  std::map<std::string, bool> complete_;
};

}  // namespace nbv::components
