// SPDX-License-Identifier: Apache-2.0
#include "components/mesh_oracle_node.h"

#include <cstdio>

#include "components/conversions.h"
#include "util/errors.h"

namespace nbv::components {

MeshOracleNode::MeshOracleNode(Runtime* runtime,
                               const oracle::LabelerOptions& labeler,
                               const std::string& config_sha256,
                               int shard,
                               int shards)
    : runtime_(runtime),
      labeler_options_(labeler),
      config_sha256_(config_sha256),
      shard_(shard),
      shards_(shards),
      topics_(runtime->participant()),
      mesh_reader_(runtime->participant(), topics_.scene_mesh, dds::WorkItemQos()),
      snippet_reader_(runtime->participant(), topics_.snippets, dds::WorkItemQos()),
      candidates_reader_(runtime->participant(), topics_.candidates, dds::WorkItemQos()),
      labels_writer_(runtime, topics_.oracle_labels, dds::WorkItemQos()),
      datasets_(runtime, topics_.dataset),
      waitset_(runtime->MakeWaitSet()) {
  for (const dds_entity_t reader :
       {mesh_reader_.get(), snippet_reader_.get(), candidates_reader_.get(), datasets_.reader()}) {
    waitset_.Attach(reader);
  }
}

int MeshOracleNode::Run() {
  while (!runtime_->ShouldStop()) {
    waitset_.Wait(std::chrono::milliseconds(200));
    mesh_reader_.Take([&](const nbv_msgs_msg_dds__SceneMesh_& msg) {
      Scene& scene = scenes_[msg.scene_id];
      scene.mesh = PreparedMeshFromMessage(msg, labeler_options_.mesh);
      scene.labeler = std::make_unique<oracle::OracleLabeler>(
          *scene.mesh, CalibrationFromMessage(msg.rgb), labeler_options_.oracle);
    });
    snippet_reader_.Take(
        [&](const nbv_msgs_msg_dds__Snippet_& msg) {
          const SnippetKey key{msg.scene_id, msg.snippet_id};
          if (Owns(key)) work_.Set(key, FromMessage(msg));
        },
        [&](const nbv_msgs_msg_dds__Snippet_& msg) {
          const SnippetKey key{msg.scene_id, msg.snippet_id};
          work_.Erase(key);
          if (Owns(key)) DisposeSnippet(&labels_writer_.writer(), key);
        });
    candidates_reader_.Take([&](const nbv_msgs_msg_dds__CandidateSet_& msg) {
      const SnippetKey key{msg.scene_id, msg.snippet_id};
      if (!Owns(key)) return;
      if (config_sha256_ != msg.config_sha256) {
        Fail(key.first + "/" + std::to_string(key.second) +
             ": refused: candidates computed with labeler configuration " + msg.config_sha256 +
             ", this worker's is " + config_sha256_);
        return;
      }
      work_.Set(key, FromMessage(msg));
    });
    work_.TakeComplete(
        [&](const SnippetKey& key, aria::Snippet& snippet, oracle::CandidateSet& candidates) {
          Label(snippet, candidates, *scenes_.at(key.first).labeler);
        },
        [&](const SnippetKey& key) { return scenes_.count(key.first) > 0; },
        [&] { return runtime_->ShouldStop(); });
    if (datasets_.Finished(processed_, errors_, last_error_)) return 0;  // leftovers are moot
    runtime_->Heartbeat("running", processed_, errors_, last_error_);
  }
  return 0;
}

void MeshOracleNode::Fail(const std::string& error) {
  ++errors_;
  last_error_ = error;
  runtime_->Log("error", error);
}

void MeshOracleNode::Label(const aria::Snippet& snippet,
                           const oracle::CandidateSet& candidates,
                           const oracle::OracleLabeler& labeler) {
  oracle::SnippetLabels labels;
  if (candidates.shell.empty()) {  // the candidate generator failed on this snippet
    labels.scene_id = snippet.scene_id;
    labels.snippet_index = snippet.index;
    labels.reason = oracle::LabelStatus::kNoCandidatesGenerated;
  } else {
    labels = labeler.Label(snippet, candidates);
  }
  if (!labels.valid) {
    ++errors_;
    last_error_ =
        snippet.scene_id + "/" + std::to_string(snippet.index) + ": " + ToString(labels.reason);
  }
  auto out = ToMessage(labels, labeler.camera());
  if (labels_writer_.Publish(out.get())) ++processed_;
}

void ParseShard(const std::string& text, int* shard, int* shards) {
  if (std::sscanf(text.c_str(), "%d/%d", shard, shards) != 2 || *shards < 1 || *shard < 0 ||
      *shard >= *shards) {
    throw ConfigError("shard = '" + text + "'; violated: i/N with 0 <= i < N");
  }
}

ComponentInfo MeshOracleComponent() {
  class Oracle : public Component {
   public:
    void RegisterParameters(ParameterSet* p) override {
      oracle::RegisterParameters(&labeler_, p);
      p->Add("shard", &shard_, "this worker's share i/N of the snippets (hash of the key)");
      parameters_ = p;
    }
    int Run(Runtime* runtime) override {
      int index = 0, count = 1;
      ParseShard(shard_, &index, &count);
      // Sharded workers are told apart in headers and heartbeats.
      if (count > 1 && !runtime->HasConfiguredName()) {
        runtime->SetName(runtime->name() + "_shard" + std::to_string(index) + "of" +
                         std::to_string(count));
      }
      return MeshOracleNode(
                 runtime, labeler_, oracle::LabelerConfigSignature(*parameters_), index, count)
          .Run();
    }

   private:
    oracle::LabelerOptions labeler_;
    std::string shard_ = "0/1";
    const ParameterSet* parameters_ = nullptr;
  };
  return {"mesh_oracle", "Label candidate views with the oracle RRI from the GT mesh.", [] {
            return std::make_unique<Oracle>();
          }};
}

}  // namespace nbv::components
