// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "components/runtime/pipeline_topics.h"
#include "components/runtime/runtime.h"
#include "components/runtime/snippet_key.h"

namespace nbv::components {

struct DatasetSourceOptions {
  int max_in_flight = 8;  // snippets published but not yet acknowledged by the store
  double rate_hz = 0.0;  // at most this many snippets per second; 0: as fast as downstream keeps up
  // Keep stored snippets alive and stay after the dataset is complete, until stopped (the closed
  // loop with a store still needs its start snippets, docs/closed_loop.md).
  bool keep_stored = false;

  // max_in_flight >= 1 (0 would wait forever for room), rate_hz finite and >= 0.
  bool Check(std::string* error) const;
};

// Registers max_in_flight, rate_hz and keep_stored (the parameters of every source component).
void RegisterParameters(DatasetSourceOptions* options, ParameterSet* parameters);

// The source side of the dataset protocol (docs/pipeline.md), shared by sensor_replay and
// store_replay: announces scenes, their snippet counts and skipped inputs on nbv/dataset, keeps at
// most max_in_flight snippets unacknowledged on nbv/store_acks (back-pressure), hands every
// acknowledged snippet to `on_stored` and every scene whose snippets are all acknowledged to
// `on_scene_stored` (they dispose what the source published; neither is called with
// keep_stored), and announces the dataset complete once everything published is acknowledged.
class DatasetSource {
 public:
  DatasetSource(Runtime* runtime,
                const PipelineTopics& topics,
                const DatasetSourceOptions& options,
                std::function<void(const SnippetKey&)> on_stored,
                std::function<void(const std::string& scene_id)> on_scene_stored);

  // A scene that is not published, with why (reported in the dataset's skipped_scenes).
  void Skip(const std::string& what);
  // Announces a scene with `snippets` snippets to come.
  void BeginScene(const std::string& scene_id, int snippets);
  // Waits until another snippet may be published; false when the component is stopping.
  bool WaitForRoom();
  // Counts a snippet of the current scene as published and paces to rate_hz.
  void Published(const SnippetKey& key);
  void EndScene();
  // After the last scene: waits until every snippet is acknowledged, announces the dataset
  // complete and waits until every store that acknowledged a snippet reports it finalised (with
  // none, until the announcement is acknowledged); with keep_stored, stays until stopped.
  int Finish();

 private:
  void ProcessAcks(std::chrono::milliseconds wait);
  void PublishDataset();

  Runtime* runtime_;
  DatasetSourceOptions options_;
  std::function<void(const SnippetKey&)> on_stored_;
  std::function<void(const std::string&)> on_scene_stored_;
  Publisher<nbv_msgs_msg_dds__Dataset_> dataset_writer_;
  dds::Reader<nbv_msgs_msg_dds__StoreAck_> ack_reader_;
  dds::WaitSet waitset_;
  std::set<SnippetKey> pending_;
  std::set<std::string> stores_;            // the stores that acknowledged a snippet
  std::set<std::string> finalized_stores_;  // those that reported this dataset finalised
  std::map<std::string, int> unacknowledged_in_scene_;
  std::string current_scene_;  // the scene being published (on_scene_stored waits for its end)
  std::vector<std::string> scenes_, skipped_;
  std::vector<int32_t> counts_;
  uint64_t acknowledged_ = 0;
  bool complete_ = false, all_published_ = false;
};

}  // namespace nbv::components
