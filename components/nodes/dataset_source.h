// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <chrono>
#include <deque>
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
  // A live source (sensor_replay at the recording's pace, as a device): it never waits for the
  // store. The oldest unacknowledged snippet leaves the bus (disposed, reported as dropped) once
  // max_in_flight newer ones are out, and Finish waits at most kLiveLinger for the last ones. Set
  // by the source, not a parameter.
  bool live = false;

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
  // Waits until another snippet may be published (live: drops the oldest unacknowledged one
  // instead); false when the component is stopping.
  bool WaitForRoom();
  // Counts a snippet of the current scene as published and paces to rate_hz.
  void Published(const SnippetKey& key);
  void EndScene();
  // After the last scene: waits until every snippet is acknowledged, announces the dataset
  // complete and waits until every store that acknowledged a snippet reports it finalised (with
  // none, until the announcement is acknowledged); with keep_stored, stays until stopped.
  int Finish();

  // How long a live source waits for its last snippets to be acknowledged before it drops them.
  static constexpr std::chrono::seconds kLiveLinger{2};
  uint64_t dropped() const { return dropped_; }

 private:
  void ProcessAcks(std::chrono::milliseconds wait);
  void PublishDataset();
  // `key` is done (acknowledged, or dropped by a live source): its parts leave the bus.
  void Release(const SnippetKey& key);
  void Drop(const SnippetKey& key);

  Runtime* runtime_;
  DatasetSourceOptions options_;
  std::function<void(const SnippetKey&)> on_stored_;
  std::function<void(const std::string&)> on_scene_stored_;
  Publisher<nbv_msgs_msg_dds__Dataset_> dataset_writer_;
  dds::Reader<nbv_msgs_msg_dds__StoreAck_> ack_reader_;
  dds::WaitSet waitset_;
  std::set<SnippetKey> pending_;
  std::deque<SnippetKey> publication_order_;  // live: the pending snippets, oldest first
  std::set<std::string> stores_;              // the stores that acknowledged a snippet
  std::set<std::string> finalized_stores_;    // those that reported this dataset finalised
  std::map<std::string, int> unacknowledged_in_scene_;
  std::string current_scene_;  // the scene being published (on_scene_stored waits for its end)
  std::vector<std::string> scenes_, skipped_;
  std::vector<int32_t> counts_;
  uint64_t acknowledged_ = 0, dropped_ = 0;
  bool complete_ = false, all_published_ = false;
};

}  // namespace nbv::components
