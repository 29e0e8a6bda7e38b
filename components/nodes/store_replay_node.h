// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include "components/nodes/dataset_source.h"
#include "components/runtime/pipeline_topics.h"
#include "components/runtime/runtime.h"

namespace nbv::components {

struct StoreReplayOptions {
  std::string store_dir;  // a finalised store
  std::string split;      // "train", "val" or "test"; empty: every sample
  DatasetSourceOptions source;
};

// store_replay, the counterpart of store_writer (as `ros2 bag play` is of record): publishes a
// finished store's samples, read back with dataset::ReadLabeledSample, as the messages that
// recorded them (snippet, candidate set, oracle labels) through a DatasetSource, scene by scene in
// index order, so that a subscriber that joins after recording (vin_scorer, a planner, another
// store_writer) consumes the dataset over DDS. The store holds no meshes and no scores, so none
// are published. A sample that fails its hash or does not parse stops the replay with its shard,
// key and field named.
class StoreReplayNode {
 public:
  StoreReplayNode(Runtime* runtime, const StoreReplayOptions& options);
  int Run();

 private:
  Runtime* runtime_;
  StoreReplayOptions options_;
  PipelineTopics topics_;
  Publisher<nbv_msgs_msg_dds__Snippet_> snippet_writer_;
  Publisher<nbv_msgs_msg_dds__CandidateSet_> candidates_writer_;
  Publisher<nbv_msgs_msg_dds__OracleLabels_> labels_writer_;
  DatasetSource source_;
};

ComponentInfo StoreReplayComponent();

}  // namespace nbv::components
