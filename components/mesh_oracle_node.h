// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <map>
#include <memory>
#include <string>

#include "aria/snippets.h"
#include "components/dataset_progress.h"
#include "components/pipeline_topics.h"
#include "components/runtime.h"
#include "components/snippet_join.h"
#include "oracle/oracle_labeler.h"
#include "oracle/oracle_parameters.h"

namespace nbv::components {

// mesh_oracle: labels each snippet's candidates with the oracle RRI (oracle::OracleLabeler) against
// the scene's prepared GT mesh. With shard i/N several workers split the snippets by a stable hash
// of their key, so that together they label each snippet exactly once. Candidate sets computed
// with another labeler configuration (config_sha256) are refused: logged, counted as errors in the
// heartbeat, never labeled. Exits (0) once every replayed dataset is complete (every snippet is
// stored or reported).
class MeshOracleNode {
 public:
  MeshOracleNode(Runtime* runtime,
                 const oracle::LabelerOptions& labeler,
                 const std::string& config_sha256,
                 int shard,
                 int shards);
  int Run();

 private:
  struct Scene {
    std::unique_ptr<geometry::TriangleMesh> mesh;
    std::unique_ptr<oracle::OracleLabeler> labeler;
  };

  void Label(const aria::Snippet& snippet,
             const oracle::CandidateSet& candidates,
             const oracle::OracleLabeler& labeler);
  bool Owns(const SnippetKey& key) const { return ShardOf(key, shards_) == shard_; }
  void Fail(const std::string& error);

  Runtime* runtime_;
  oracle::LabelerOptions labeler_options_;
  std::string config_sha256_;
  int shard_, shards_;
  PipelineTopics topics_;
  dds::Reader<nbv_msgs_msg_dds__SceneMesh_> mesh_reader_;
  dds::Reader<nbv_msgs_msg_dds__Snippet_> snippet_reader_;
  dds::Reader<nbv_msgs_msg_dds__CandidateSet_> candidates_reader_;
  Publisher<nbv_msgs_msg_dds__OracleLabels_> labels_writer_;
  DatasetProgress datasets_;  // nbv/dataset: exit once every dataset is complete
  dds::WaitSet waitset_;
  std::map<std::string, Scene> scenes_;
  SnippetJoin<aria::Snippet, oracle::CandidateSet> work_;
  uint64_t processed_ = 0, errors_ = 0;
  std::string last_error_;
};

// "i/N" with 0 <= i < N; ConfigError otherwise.
void ParseShard(const std::string& text, int* shard, int* shards);

ComponentInfo MeshOracleComponent();

}  // namespace nbv::components
