// SPDX-License-Identifier: Apache-2.0
#include "components/nodes/candidate_generator_node.h"

#include "components/messages/conversions.h"
#include "mapping/point_rules.h"
#include "oracle/candidate_generator.h"
#include "util/errors.h"

namespace nbv::components {

CandidateGeneratorNode::CandidateGeneratorNode(Runtime* runtime,
                                               const oracle::LabelerOptions& labeler,
                                               const std::string& config_sha256,
                                               bool episode_walk_maps)
    : runtime_(runtime),
      labeler_(labeler),
      config_sha256_(config_sha256),
      episode_walk_maps_(episode_walk_maps),
      topics_(runtime->participant()),
      calibration_reader_(runtime->participant(), topics_.scene_calibration, dds::WorkItemQos()),
      mesh_reader_(runtime->participant(), topics_.scene_mesh, dds::WorkItemQos()),
      snippet_reader_(runtime->participant(), topics_.snippets, dds::WorkItemQos()),
      candidates_writer_(runtime, topics_.candidates, dds::WorkItemQos()),
      datasets_(runtime, topics_.dataset),
      waitset_(runtime->MakeWaitSet()) {
  waitset_.Attach(calibration_reader_.get());
  waitset_.Attach(mesh_reader_.get());
  waitset_.Attach(snippet_reader_.get());
  waitset_.Attach(datasets_.reader());
}

int CandidateGeneratorNode::Run() {
  while (!runtime_->ShouldStop()) {
    waitset_.Wait(std::chrono::milliseconds(200));
    // Scenes are forgotten when their calibration or mesh is disposed (all snippets stored), as in
    // mesh_oracle.
    calibration_reader_.Take(
        [](const nbv_msgs_msg_dds__SceneCalibration_&) {},
        [&](const nbv_msgs_msg_dds__SceneCalibration_& msg) { scenes_.erase(msg.scene_id); });
    mesh_reader_.Take(
        [&](const nbv_msgs_msg_dds__SceneMesh_& msg) {
          Scene& scene = scenes_[msg.scene_id];
          scene.mesh = PreparedMeshFromMessage(msg, labeler_.mesh);
          scene.raycaster = std::make_unique<geometry::MeshRaycaster>(*scene.mesh);
          scene.mesh_sha256 = msg.mesh_sha256;
        },
        [&](const nbv_msgs_msg_dds__SceneMesh_& msg) { scenes_.erase(msg.scene_id); });
    snippet_reader_.Take(
        [&](const nbv_msgs_msg_dds__Snippet_& msg) {
          const SnippetKey key{msg.scene_id, msg.snippet_id};
          aria::Snippet snippet = FromMessage(msg);
          try {
            pruning_[key] = oracle::ResolvePruning(labeler_.oracle.candidates.pruning,
                                                   !snippet.mesh_sha256.empty());
          } catch (const std::exception& error) {
            Fail(key.first + "/" + std::to_string(key.second) + ": " + error.what());
            pruning_[key] = oracle::CandidatePruning::kAuto;  // published without candidates
          }
          waiting_.Set(key, std::move(snippet));
        },
        [&](const nbv_msgs_msg_dds__Snippet_& key) {
          waiting_.Erase({key.scene_id, key.snippet_id});
          pruning_.erase({key.scene_id, key.snippet_id});
          DisposeSnippet(&candidates_writer_.writer(), {key.scene_id, key.snippet_id});
        });
    waiting_.TakeComplete(
        [&](const SnippetKey& key, aria::Snippet& snippet) {
          Publish(snippet, &scenes_[key.first]);
          pruning_.erase(key);
        },
        [&](const SnippetKey& key) { return Ready(key); },
        [&] { return runtime_->ShouldStop(); });
    if (datasets_.Finished(processed_, errors_, last_error_)) return 0;  // leftovers are moot
    runtime_->Heartbeat("running", processed_, errors_, last_error_);
  }
  return 0;
}

void CandidateGeneratorNode::Fail(const std::string& error) {
  ++errors_;
  last_error_ = error;
  runtime_->Log("error", error);
}

bool CandidateGeneratorNode::Ready(const SnippetKey& key) const {
  const auto pruning = pruning_.find(key);
  if (pruning != pruning_.end() && pruning->second != oracle::CandidatePruning::kMesh) return true;
  const auto scene = scenes_.find(key.first);
  return scene != scenes_.end() && scene->second.raycaster != nullptr;
}

void CandidateGeneratorNode::Publish(const aria::Snippet& snippet, Scene* scene) {
  const SnippetKey key{snippet.scene_id, snippet.index};
  const oracle::CandidatePruning pruning = pruning_.at(key);
  const oracle::CandidateOptions& options = labeler_.oracle.candidates;
  oracle::CandidateSet set;
  try {
    if (pruning == oracle::CandidatePruning::kMesh) {
      const std::string mismatch =
          MeshMismatch(key, {{"snippet", snippet.mesh_sha256}, {"mesh", scene->mesh_sha256}});
      if (!mismatch.empty()) {  // never prune one scene's candidates against another's mesh
        Fail(mismatch);
        return;
      }
      set = oracle::GenerateSnippetCandidates(snippet, *scene->raycaster, options);
      set.mesh_sha256 = scene->mesh_sha256;
    } else if (pruning == oracle::CandidatePruning::kPoints) {
      if (!scene->points) {
        scene->points =
            std::make_unique<mapping::RecordingPointPruning>(options, episode_walk_maps_);
      }
      if (episode_walk_maps_ && snippet.episode_step == 1 &&
          !scene->points->HasWalkMap(snippet.episode_start)) {
        runtime_->Log("warning",
                      key.first + "/" + std::to_string(snippet.episode_start) +
                          ": the episode's start was not seen: its states are pruned against R_k "
                          "alone, without the walk's map");
      }
      set = scene->points->Candidates(snippet);
    }
  } catch (const std::exception& error) {
    Fail(key.first + "/" + std::to_string(key.second) + ": " + error.what());
  }
  auto out = ToMessage(snippet.scene_id, snippet.index, set, config_sha256_);
  if (candidates_writer_.Publish(out.get())) ++processed_;
}

ComponentInfo CandidateGeneratorComponent() {
  class Generator : public Component {
   public:
    void RegisterParameters(ParameterSet* p) override {
      oracle::RegisterParameters(&labeler_, p);
      p->Add("episode_walk_maps",
             &episode_walk_maps_,
             "with point pruning, keep the map before each recorded snippet, so that closed-loop "
             "episode states are pruned against the walk's map (nbv_rollout --pruning points); "
             "memory grows with the snippets replayed, so only for the closed loop");
      parameters_ = p;
    }
    int Run(Runtime* runtime) override {
      return CandidateGeneratorNode(runtime,
                                    labeler_,
                                    oracle::LabelerConfigSignature(*parameters_),
                                    episode_walk_maps_)
          .Run();
    }

   private:
    oracle::LabelerOptions labeler_;
    bool episode_walk_maps_ = false;
    const ParameterSet* parameters_ = nullptr;
  };
  return {"candidate_generator", "Sample and prune candidate views for every snippet.", [] {
            return std::make_unique<Generator>();
          }};
}

}  // namespace nbv::components
