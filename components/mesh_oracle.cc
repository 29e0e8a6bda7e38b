// SPDX-License-Identifier: Apache-2.0
// mesh_oracle: labels each snippet's candidates with the oracle RRI (oracle::OracleLabeler) against
// the scene's prepared GT mesh. With --set shard=i/N several workers split the snippets by a stable
// hash of their key, so that together they label each snippet exactly once.
#include <map>
#include <memory>

#include "components/conversions.h"
#include "components/pipeline_topics.h"
#include "components/runtime.h"
#include "components/snippet_key.h"
#include "oracle/oracle_parameters.h"
#include "util/errors.h"

namespace nbv::components {
namespace {

class MeshOracleNode {
 public:
  MeshOracleNode(Runtime* runtime, const oracle::OracleOptions& oracle, const oracle::MeshOptions& mesh, int shard,
                 int shards)
      : runtime_(runtime),
        oracle_(oracle),
        mesh_options_(mesh),
        shard_(shard),
        shards_(shards),
        topics_(runtime->participant()),
        mesh_reader_(runtime->participant(), topics_.scene_mesh, dds::WorkItemQos()),
        snippet_reader_(runtime->participant(), topics_.snippets, dds::WorkItemQos()),
        candidates_reader_(runtime->participant(), topics_.candidates, dds::WorkItemQos()),
        labels_writer_(runtime->participant(), topics_.oracle_labels, dds::WorkItemQos()),
        waitset_(runtime->participant()) {
    for (const dds_entity_t reader : {mesh_reader_.get(), snippet_reader_.get(), candidates_reader_.get()}) {
      waitset_.Attach(reader);
    }
  }

  int Run() {
    while (!runtime_->ShouldStop()) {
      waitset_.Wait(std::chrono::milliseconds(200));
      mesh_reader_.Take([&](const nbv_msg_SceneMesh& msg) {
        Scene& scene = scenes_[msg.scene_id];
        scene.mesh = PreparedMeshFromMessage(msg, mesh_options_);
        scene.labeler = std::make_unique<oracle::OracleLabeler>(*scene.mesh, CalibrationFromMessage(msg.rgb), oracle_);
      });
      snippet_reader_.Take(
          [&](const nbv_msg_Snippet& msg) {
            const SnippetKey key{msg.scene_id, msg.snippet_id};
            if (ShardOf(key, shards_) == shard_) work_[key].snippet = std::make_unique<aria::Snippet>(FromMessage(msg));
          },
          [&](const nbv_msg_Snippet& msg) { Dispose({msg.scene_id, msg.snippet_id}); });
      candidates_reader_.Take([&](const nbv_msg_CandidateSet& msg) {
        const SnippetKey key{msg.scene_id, msg.snippet_id};
        if (ShardOf(key, shards_) == shard_) work_[key].candidates = std::make_unique<oracle::CandidateSet>(FromMessage(msg));
      });
      for (auto it = work_.begin(); it != work_.end();) {
        const auto scene = scenes_.find(it->first.first);
        if (!it->second.snippet || !it->second.candidates || scene == scenes_.end()) {
          ++it;
          continue;
        }
        Label(*it->second.snippet, *it->second.candidates, *scene->second.labeler);
        it = work_.erase(it);
        if (runtime_->ShouldStop()) break;
      }
      runtime_->Heartbeat("running", processed_, errors_, last_error_);
    }
    return 0;
  }

 private:
  struct Scene {
    std::unique_ptr<geometry::TriangleMesh> mesh;
    std::unique_ptr<oracle::OracleLabeler> labeler;
  };
  struct Work {
    std::unique_ptr<aria::Snippet> snippet;
    std::unique_ptr<oracle::CandidateSet> candidates;
  };

  void Label(const aria::Snippet& snippet, const oracle::CandidateSet& candidates, const oracle::OracleLabeler& labeler) {
    oracle::SnippetLabels labels;
    if (candidates.shell.empty()) {  // the candidate generator failed on this snippet
      labels.scene_id = snippet.scene_id;
      labels.snippet_index = snippet.index;
      labels.reason = "no_candidates_generated";
    } else {
      labels = labeler.Label(snippet, candidates);
    }
    if (!labels.valid) {
      ++errors_;
      last_error_ = snippet.scene_id + "/" + std::to_string(snippet.index) + ": " + labels.reason;
    }
    auto out = ToMessage(labels, labeler.camera());
    FillHeader(&out->msg.header, &out->storage, runtime_->name(), runtime_->NextSeq());
    labels_writer_.Write(out->msg);
    ++processed_;
  }

  void Dispose(const SnippetKey& key) {
    work_.erase(key);
    if (ShardOf(key, shards_) != shard_) return;
    DisposeSnippet(&labels_writer_, key);
  }

  Runtime* runtime_;
  oracle::OracleOptions oracle_;
  oracle::MeshOptions mesh_options_;
  int shard_, shards_;
  PipelineTopics topics_;
  dds::Reader<nbv_msg_SceneMesh> mesh_reader_;
  dds::Reader<nbv_msg_Snippet> snippet_reader_;
  dds::Reader<nbv_msg_CandidateSet> candidates_reader_;
  dds::Writer<nbv_msg_OracleLabels> labels_writer_;
  dds::WaitSet waitset_;
  std::map<std::string, Scene> scenes_;
  std::map<SnippetKey, Work> work_;
  uint64_t processed_ = 0, errors_ = 0;
  std::string last_error_;
};

// "i/N" with 0 <= i < N.
void ParseShard(const std::string& text, int* shard, int* shards) {
  if (std::sscanf(text.c_str(), "%d/%d", shard, shards) != 2 || *shards < 1 || *shard < 0 || *shard >= *shards) {
    throw nbv::ConfigError("shard = '" + text + "'; expected i/N with 0 <= i < N");
  }
}

}  // namespace
}  // namespace nbv::components

int main(int argc, char** argv) {
  using namespace nbv::components;
  nbv::oracle::LabelerOptions labeler;
  std::string shard = "0/1";
  return RunComponentMain(
      argc, argv, "mesh_oracle", "Label candidate views with the oracle RRI from the GT mesh.",
      [&](nbv::ParameterSet* p) {
        nbv::oracle::RegisterParameters(&labeler, p);
        p->Add("shard", &shard, "this worker's share i/N of the snippets (hash of the key)");
      },
      [&](Runtime* runtime) {
        int index = 0, count = 1;
        ParseShard(shard, &index, &count);
        return MeshOracleNode(runtime, labeler.oracle, labeler.mesh, index, count).Run();
      });
}
