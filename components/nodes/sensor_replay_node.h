// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

#include "aria/snippetizer.h"
#include "components/nodes/dataset_source.h"
#include "components/runtime/pipeline_topics.h"
#include "components/runtime/runtime.h"
#include "util/index_range.h"

namespace nbv::components {

struct SensorReplayOptions {
  std::string scene_dirs;  // comma-separated scene directories (ASE, MPS or ATEK shards)
  // Comma-separated GT meshes, one per scene directory in the same order; empty: every scene's
  // own scene_ply_<id>.ply. ATEK shards hold no mesh.
  std::string mesh_paths;
  // Which snippets of each scene to publish, "A:B" (half-open), "A:" or ":B"; empty: all. The
  // closed loop publishes only its episodes' start snippets.
  std::string snippet_range;
  DatasetSourceOptions source;  // in-flight bound, rate, keep_stored (meshes are kept with them)
  aria::SnippetOptions snippets;
  aria::SceneLoadOptions scene;  // scene.world_bound_m
};

// sensor_replay: reads Aria scenes and publishes each scene's mesh and its snippets through a
// DatasetSource (back-pressure, disposal once stored, the dataset announcement); a scene's mesh is
// disposed once all of its snippets are stored.
class SensorReplayNode {
 public:
  SensorReplayNode(Runtime* runtime, const SensorReplayOptions& options);
  // Publishes every scene, then waits until the store acknowledged every snippet.
  int Run();

 private:
  // Publishes the scene's mesh and its snippets in `range`.
  void ReplayScene(const std::string& dir, const std::string& mesh_path, const IndexRange& range);
  void DisposeMesh(const std::string& scene_id);

  Runtime* runtime_;
  SensorReplayOptions options_;
  PipelineTopics topics_;
  Publisher<nbv_msgs_msg_dds__SceneMesh_> mesh_writer_;
  Publisher<nbv_msgs_msg_dds__Snippet_> snippet_writer_;
  DatasetSource source_;
};

ComponentInfo SensorReplayComponent();

}  // namespace nbv::components
