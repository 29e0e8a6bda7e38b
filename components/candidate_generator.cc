// SPDX-License-Identifier: Apache-2.0
// candidate_generator: samples and prunes candidate poses around each snippet's last rig pose
// (oracle::GenerateCandidates) against the scene's prepared mesh; disposes a snippet's candidates
// when the snippet is disposed.
#include <map>
#include <memory>

#include "components/conversions.h"
#include "components/pipeline_topics.h"
#include "components/runtime.h"
#include "components/snippet_key.h"
#include "geometry/mesh_raycaster.h"
#include "oracle/oracle_parameters.h"

namespace nbv::components {
namespace {

class CandidateGeneratorNode {
 public:
  CandidateGeneratorNode(Runtime* runtime, const oracle::OracleOptions& oracle, const oracle::MeshOptions& mesh,
                         const std::string& signature)
      : runtime_(runtime),
        oracle_(oracle),
        mesh_options_(mesh),
        signature_(signature),
        topics_(runtime->participant()),
        mesh_reader_(runtime->participant(), topics_.scene_mesh, dds::WorkItemQos()),
        snippet_reader_(runtime->participant(), topics_.snippets, dds::WorkItemQos()),
        candidates_writer_(runtime->participant(), topics_.candidates, dds::WorkItemQos()),
        waitset_(runtime->participant()) {
    waitset_.Attach(mesh_reader_.get());
    waitset_.Attach(snippet_reader_.get());
  }

  int Run() {
    while (!runtime_->ShouldStop()) {
      waitset_.Wait(std::chrono::milliseconds(200));
      mesh_reader_.Take([&](const nbv_msg_SceneMesh& msg) {
        Scene& scene = scenes_[msg.scene_id];
        scene.mesh = PreparedMeshFromMessage(msg, mesh_options_);
        scene.raycaster = std::make_unique<geometry::MeshRaycaster>(*scene.mesh);
      });
      snippet_reader_.Take([&](const nbv_msg_Snippet& msg) { waiting_[{msg.scene_id, msg.snippet_id}] = FromMessage(msg); },
                           [&](const nbv_msg_Snippet& key) { Dispose({key.scene_id, key.snippet_id}); });
      for (auto it = waiting_.begin(); it != waiting_.end();) {
        const auto scene = scenes_.find(it->first.first);
        if (scene == scenes_.end()) {  // the mesh has not arrived yet
          ++it;
          continue;
        }
        Publish(it->second, *scene->second.raycaster);
        it = waiting_.erase(it);
      }
      runtime_->Heartbeat("running", processed_, errors_, last_error_);
    }
    return 0;
  }

 private:
  struct Scene {
    std::unique_ptr<geometry::TriangleMesh> mesh;
    std::unique_ptr<geometry::MeshRaycaster> raycaster;
  };

  void Publish(const aria::Snippet& snippet, const geometry::MeshRaycaster& raycaster) {
    oracle::CandidateSet set;
    try {
      if (snippet.T_world_rig.empty()) throw std::runtime_error("snippet has no frames");
      set = oracle::GenerateCandidates(snippet.last_T_world_rig(), snippet.occupancy_bounds, snippet.scene_id,
                                       snippet.index, raycaster, oracle_.candidates);
    } catch (const std::exception& error) {
      ++errors_;
      last_error_ = snippet.scene_id + "/" + std::to_string(snippet.index) + ": " + error.what();
      runtime_->Log("error", last_error_);
    }
    auto out = ToMessage(snippet.scene_id, snippet.index, set, signature_);
    FillHeader(&out->msg.header, &out->storage, runtime_->name(), runtime_->NextSeq());
    candidates_writer_.Write(out->msg);
    ++processed_;
  }

  void Dispose(const SnippetKey& key) {
    waiting_.erase(key);
    DisposeSnippet(&candidates_writer_, key);
  }

  Runtime* runtime_;
  oracle::OracleOptions oracle_;
  oracle::MeshOptions mesh_options_;
  std::string signature_;
  PipelineTopics topics_;
  dds::Reader<nbv_msg_SceneMesh> mesh_reader_;
  dds::Reader<nbv_msg_Snippet> snippet_reader_;
  dds::Writer<nbv_msg_CandidateSet> candidates_writer_;
  dds::WaitSet waitset_;
  std::map<std::string, Scene> scenes_;
  std::map<SnippetKey, aria::Snippet> waiting_;
  uint64_t processed_ = 0, errors_ = 0;
  std::string last_error_;
};

}  // namespace
}  // namespace nbv::components

int main(int argc, char** argv) {
  using namespace nbv::components;
  nbv::oracle::LabelerOptions labeler;
  nbv::ParameterSet* registered = nullptr;
  return RunComponentMain(
      argc, argv, "candidate_generator", "Sample and prune candidate views for every snippet.",
      [&](nbv::ParameterSet* p) {
        nbv::oracle::RegisterParameters(&labeler, p);
        registered = p;
      },
      [&](Runtime* runtime) {
        return CandidateGeneratorNode(runtime, labeler.oracle, labeler.mesh, nbv::oracle::LabelerConfigSignature(*registered))
            .Run();
      });
}
