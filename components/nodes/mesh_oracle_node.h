// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <thread>

#include "aria/snippetizer.h"
#include "components/nodes/worker_pool.h"
#include "components/runtime/dataset_progress.h"
#include "components/runtime/pipeline_topics.h"
#include "components/runtime/runtime.h"
#include "components/runtime/snippet_join.h"
#include "oracle/oracle_labeler.h"
#include "oracle/oracle_parameters.h"

namespace nbv::components {

// mesh_oracle: labels each snippet's candidates with the oracle RRI (oracle::OracleLabeler) against
// the scene's prepared GT mesh. Any number of workers, on one host or several, share the snippets
// through leases on nbv/workers (WorkerPool): each labels the snippets it owns among the workers
// whose leases it sees alive, and takes over the share of a worker whose lease lapses. Workers
// share work only with workers of the same labeler configuration (config_sha256, the pool);
// candidate sets computed with another configuration are refused: logged, counted as errors in
// the heartbeat, never labeled. Exits (0) once every replayed dataset is complete (every snippet
// is stored or reported).
class MeshOracleNode {
 public:
  MeshOracleNode(Runtime* runtime,
                 const oracle::LabelerOptions& labeler,
                 const std::string& config_sha256,
                 double lease_s);
  ~MeshOracleNode();
  int Run();

 private:
  // A scene is labeled once its calibration and mesh have both arrived (the labeler needs both);
  // a scene whose calibration says it has no mesh gets invalid labels, kNoGtMesh.
  struct Scene {
    std::optional<geometry::CameraCalibration> rgb;
    std::string calibration_mesh_sha256;  // "" in the calibration: the scene has no mesh
    std::vector<aria::Entity> entities;   // the calibration's, for entity labels
    std::unique_ptr<geometry::TriangleMesh> mesh;
    std::unique_ptr<oracle::OracleLabeler> labeler;
    std::string mesh_sha256;  // of the source's mesh, as its SceneMesh message says
    bool reported_no_mesh = false;
    bool ready() const { return labeler || (rgb && calibration_mesh_sha256.empty()); }
  };

  // Builds the scene's labeler once it has both its calibration and its mesh.
  void CompleteScene(Scene* scene);
  void Label(const aria::Snippet& snippet, const oracle::CandidateSet& candidates, Scene* scene);
  // The lease is renewed from a thread of its own, so a long mesh preparation or labeling does not
  // let it lapse: it says the process is alive and connected.
  void RenewLeases();
  void TakeLeases();
  void Fail(const std::string& error);

  Runtime* runtime_;
  oracle::LabelerOptions labeler_options_;
  std::string config_sha256_;
  std::chrono::milliseconds lease_;
  WorkerPool pool_;
  PipelineTopics topics_;
  dds::Topic workers_topic_;
  dds::Reader<nbv_msgs_msg_dds__SceneCalibration_> calibration_reader_;
  dds::Reader<nbv_msgs_msg_dds__SceneMesh_> mesh_reader_;
  dds::Reader<nbv_msgs_msg_dds__Snippet_> snippet_reader_;
  dds::Reader<nbv_msgs_msg_dds__CandidateSet_> candidates_reader_;
  dds::Reader<nbv_msgs_msg_dds__WorkerLease_> lease_reader_;
  Publisher<nbv_msgs_msg_dds__OracleLabels_> labels_writer_;
  Publisher<nbv_msgs_msg_dds__WorkerLease_> lease_writer_;
  DatasetProgress datasets_;  // nbv/dataset: exit once every dataset is complete
  dds::WaitSet waitset_;
  std::map<std::string, Scene> scenes_;
  SnippetJoin<aria::Snippet, oracle::CandidateSet> work_;
  std::set<SnippetKey> labeled_;  // keys this worker published labels for, until disposed
  std::atomic<uint64_t> processed_{0};
  uint64_t errors_ = 0;
  std::string last_error_;
  std::atomic<bool> leaving_{false};
  std::thread renewer_;
};

ComponentInfo MeshOracleComponent();

}  // namespace nbv::components
