// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <set>
#include <string>

#include "aria/snippetizer.h"
#include "components/nodes/dataset_source.h"
#include "components/runtime/pipeline_topics.h"
#include "components/runtime/runtime.h"
#include "util/enum_names.h"
#include "util/index_range.h"

namespace nbv::components {

// fast: as fast as downstream keeps up (back-pressure from the store); realtime: each snippet when
// its last frame's time has come (scaled by speed), never waiting for a store, as a device would
// (DatasetSourceOptions::live).
enum class ReplayPace { kFast, kRealtime };
const EnumNames<ReplayPace>& ReplayPaceNames();

struct SensorReplayOptions {
  std::string scene_dirs;  // comma-separated scene directories (ASE, MPS or ATEK shards)
  // Comma-separated GT meshes, one per scene directory in the same order; empty: every scene's
  // own scene_ply_<id>.ply when it has one. ATEK shards and real recordings hold no mesh.
  std::string mesh_paths;
  // Which snippets of each scene to publish, "A:B" (half-open), "A:" or ":B"; empty: all. The
  // closed loop publishes only its episodes' start snippets.
  std::string snippet_range;
  DatasetSourceOptions source;  // in-flight bound, rate, keep_stored (meshes are kept with them)
  ReplayPace pace = ReplayPace::kFast;
  double speed = 1.0;  // realtime: recording seconds per wall second
  aria::SnippetOptions snippets;
  aria::SceneLoadOptions scene;  // scene.world_bound_m
};

// sensor_replay: reads Aria scenes and publishes each scene's RGB calibration, its GT mesh when
// it has one (a real recording has none: its snippets carry no mesh hash) and its snippets
// through a DatasetSource (back-pressure, disposal once stored, the dataset announcement); a
// scene's calibration and mesh are disposed once all of its snippets are stored.
class SensorReplayNode {
 public:
  SensorReplayNode(Runtime* runtime, const SensorReplayOptions& options);
  // Publishes every scene, then waits until the store acknowledged every snippet.
  int Run();

 private:
  // Publishes the scene's calibration, mesh and its snippets in `range`.
  void ReplayScene(const std::string& dir, const std::string& mesh_path, const IndexRange& range);
  void DisposeScene(const std::string& scene_id);

  Runtime* runtime_;
  SensorReplayOptions options_;
  PipelineTopics topics_;
  Publisher<nbv_msgs_msg_dds__SceneCalibration_> calibration_writer_;
  Publisher<nbv_msgs_msg_dds__SceneMesh_> mesh_writer_;
  Publisher<nbv_msgs_msg_dds__Snippet_> snippet_writer_;
  DatasetSource source_;
  std::set<std::string> scenes_with_mesh_;  // published and not yet disposed
};

ComponentInfo SensorReplayComponent();

}  // namespace nbv::components
