// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include "aria/snippets.h"
#include "components/pipeline_topics.h"
#include "components/runtime.h"
#include "components/snippet_key.h"
#include "util/index_range.h"

namespace nbv::components {

struct SensorReplayOptions {
  std::string scene_dirs;  // comma-separated scene directories
  int max_in_flight = 8;   // snippets published but not yet acknowledged by the store
  double rate_hz = 0.0;  // at most this many snippets per second; 0: as fast as downstream keeps up
  // Which snippets of each scene to publish, "A:B" (half-open), "A:" or ":B"; empty: all. The
  // closed loop publishes only its episodes' start snippets.
  std::string snippet_range;
  // Keep stored snippets and meshes alive and stay after the dataset is complete, until stopped:
  // the closed loop with a store still needs the start snippets (docs/closed_loop.md).
  bool keep_stored = false;
  aria::SnippetOptions snippets;
};

// sensor_replay: reads Aria scenes and publishes each scene's mesh and its snippets, keeping at
// most max_in_flight snippets unacknowledged by the store (back-pressure), disposing each snippet
// once stored, and announcing the dataset (complete once every snippet is acknowledged).
class SensorReplayNode {
 public:
  SensorReplayNode(Runtime* runtime, const SensorReplayOptions& options);
  // Publishes every scene, then waits until the store acknowledged every snippet.
  int Run();

 private:
  // Publishes the scene's mesh and its snippets in `range`.
  void ReplayScene(const std::string& dir, const IndexRange& range);
  void DisposeMesh(const std::string& scene_id);
  void ProcessAcks(std::chrono::milliseconds wait);
  void PublishDataset();

  Runtime* runtime_;
  SensorReplayOptions options_;
  PipelineTopics topics_;
  Publisher<nbv_msg_SceneMesh> mesh_writer_;
  Publisher<nbv_msg_Dataset> dataset_writer_;
  Publisher<nbv_msg_Snippet> snippet_writer_;
  dds::Reader<nbv_msg_StoreAck> ack_reader_;
  dds::WaitSet waitset_;
  std::set<SnippetKey> pending_;
  std::map<std::string, int> unacknowledged_in_scene_;
  std::string current_scene_;  // the scene being published (its mesh stays)
  std::vector<std::string> scenes_, skipped_;
  std::vector<int32_t> counts_;
  uint64_t acknowledged_ = 0;
  bool complete_ = false, all_published_ = false;
};

ComponentInfo SensorReplayComponent();

}  // namespace nbv::components
