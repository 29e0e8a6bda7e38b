// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <map>
#include <memory>
#include <string>

#include "aria/snippetizer.h"
#include "components/runtime/dataset_progress.h"
#include "components/runtime/pipeline_topics.h"
#include "components/runtime/runtime.h"
#include "components/runtime/snippet_join.h"
#include "geometry/mesh_raycaster.h"
#include "mapping/point_rules.h"
#include "oracle/oracle_parameters.h"

namespace nbv::components {

// candidate_generator: samples and prunes candidate poses around each snippet's last rig pose
// (oracle::GenerateCandidates) against the scene's prepared mesh, or, for a scene without one
// (candidates.pruning auto) or with pruning = points, against the device's own map of the
// recording (mapping::RecordingPointPruning: the scene's snippets inserted in the order they
// arrive, in index order from one replay; a closed-loop episode state against a copy of the map
// before its start, with episode_walk_maps, or against R_k alone); each candidate set carries the
// labeler configuration's signature.
// Disposes a snippet's candidates when the snippet is disposed. Exits (0) once every replayed
// dataset is complete (every snippet is stored or reported).
class CandidateGeneratorNode {
 public:
  CandidateGeneratorNode(Runtime* runtime,
                         const oracle::LabelerOptions& labeler,
                         const std::string& config_sha256,
                         bool episode_walk_maps = false);
  int Run();

 private:
  struct Scene {
    std::unique_ptr<geometry::TriangleMesh> mesh;
    std::unique_ptr<geometry::MeshRaycaster> raycaster;
    std::string mesh_sha256;  // of the source's mesh, as its SceneMesh message says
    std::unique_ptr<mapping::RecordingPointPruning> points;  // point pruning of its snippets
  };

  // A refused or failed snippet: logged and counted in the heartbeat.
  void Fail(const std::string& error);
  // Whether the snippet's candidates can be made now (point pruning, or its scene's mesh is here).
  bool Ready(const SnippetKey& key) const;
  void Publish(const aria::Snippet& snippet, Scene* scene);

  Runtime* runtime_;
  oracle::LabelerOptions labeler_;
  std::string config_sha256_;
  bool episode_walk_maps_;
  PipelineTopics topics_;
  dds::Reader<nbv_msgs_msg_dds__SceneCalibration_> calibration_reader_;
  dds::Reader<nbv_msgs_msg_dds__SceneMesh_> mesh_reader_;
  dds::Reader<nbv_msgs_msg_dds__Snippet_> snippet_reader_;
  Publisher<nbv_msgs_msg_dds__CandidateSet_> candidates_writer_;
  DatasetProgress datasets_;  // nbv/dataset: exit once every dataset is complete
  dds::WaitSet waitset_;
  std::map<std::string, Scene> scenes_;
  SnippetJoin<aria::Snippet> waiting_;  // snippets whose scene mesh has not arrived yet
  std::map<SnippetKey, oracle::CandidatePruning> pruning_;  // of each waiting snippet
  uint64_t processed_ = 0, errors_ = 0;
  std::string last_error_;
};

ComponentInfo CandidateGeneratorComponent();

}  // namespace nbv::components
