// SPDX-License-Identifier: Apache-2.0
// vin_scorer: scores every snippet's candidates with a trained VIN v3 model (vin::VinScorer) and
// publishes the predictions on nbv/vin_scores, for any subscriber that picks the next view.
#include <map>
#include <memory>

#include "components/conversions.h"
#include "components/pipeline_topics.h"
#include "components/runtime.h"
#include "components/snippet_key.h"
#include "oracle/oracle_parameters.h"
#include "util/errors.h"
#include "vin/vin_scorer.h"

namespace nbv::components {
namespace {

class VinScorerNode {
 public:
  VinScorerNode(Runtime* runtime, const std::string& model_dir, const vin::FeatureOptions& features,
                const oracle::RenderOptions& render)
      : runtime_(runtime),
        render_(render),
        scorer_(model_dir, features),
        topics_(runtime->participant()),
        scores_topic_(runtime->participant(), &nbv_msg_VinScores_desc, dds::kVinScoresTopic, dds::WorkItemQos()),
        mesh_reader_(runtime->participant(), topics_.scene_mesh, dds::WorkItemQos()),
        snippet_reader_(runtime->participant(), topics_.snippets, dds::WorkItemQos()),
        candidates_reader_(runtime->participant(), topics_.candidates, dds::WorkItemQos()),
        scores_writer_(runtime->participant(), scores_topic_, dds::WorkItemQos()),
        waitset_(runtime->participant()) {
    for (const dds_entity_t reader : {mesh_reader_.get(), snippet_reader_.get(), candidates_reader_.get()}) {
      waitset_.Attach(reader);
    }
    runtime_->Log("info", "model " + scorer_.model_id());
  }

  int Run() {
    while (!runtime_->ShouldStop()) {
      waitset_.Wait(std::chrono::milliseconds(200));
      mesh_reader_.Take([&](const nbv_msg_SceneMesh& msg) {
        cameras_.insert_or_assign(msg.scene_id, oracle::CandidateCamera(CalibrationFromMessage(msg.rgb), render_));
      });
      snippet_reader_.Take(
          [&](const nbv_msg_Snippet& msg) { work_[{msg.scene_id, msg.snippet_id}].snippet = std::make_unique<aria::Snippet>(FromMessage(msg)); },
          [&](const nbv_msg_Snippet& msg) {
            const SnippetKey key{msg.scene_id, msg.snippet_id};
            work_.erase(key);
            DisposeSnippet(&scores_writer_, key);
          });
      candidates_reader_.Take([&](const nbv_msg_CandidateSet& msg) {
        work_[{msg.scene_id, msg.snippet_id}].candidates = std::make_unique<oracle::CandidateSet>(FromMessage(msg));
      });
      for (auto it = work_.begin(); it != work_.end();) {
        const auto camera = cameras_.find(it->first.first);
        if (!it->second.snippet || !it->second.candidates || camera == cameras_.end()) {
          ++it;
          continue;
        }
        Publish(it->first, *it->second.snippet, *it->second.candidates, camera->second);
        it = work_.erase(it);
      }
      runtime_->Heartbeat("running", processed_, 0, "");
    }
    return 0;
  }

 private:
  struct Work {
    std::unique_ptr<aria::Snippet> snippet;
    std::unique_ptr<oracle::CandidateSet> candidates;
  };

  void Publish(const SnippetKey& key, const aria::Snippet& snippet, const oracle::CandidateSet& set,
               const geometry::CameraModel& camera) {
    std::vector<geometry::Rigid3d> poses;
    for (const int index : set.kept) poses.push_back(set.shell.at(static_cast<size_t>(index)).T_world_cam);
    const vin::CandidateScores scores = scorer_.Score(snippet, set.T_world_reference, poses, camera);
    Outgoing<nbv_msg_VinScores> out;
    out.msg.scene_id = out.storage.String(key.first);
    out.msg.snippet_id = key.second;
    FillHeader(&out.msg.header, &out.storage, runtime_->name(), runtime_->NextSeq());
    out.msg.model_id = out.storage.String(scorer_.model_id());
    out.msg.num_classes = scorer_.bins().num_classes;
    out.storage.Set(&out.msg.expected_score, scores.expected_score);
    out.storage.Set(&out.msg.expected_rri, scores.expected_rri);
    out.storage.Set(&out.msg.probabilities, scores.probabilities);
    out.storage.Bools(&out.msg.valid, scores.valid);
    out.msg.best_index = scores.best_index;
    scores_writer_.Write(out.msg);
    ++processed_;
  }

  Runtime* runtime_;
  oracle::RenderOptions render_;
  vin::VinScorer scorer_;
  PipelineTopics topics_;
  dds::Topic scores_topic_;
  dds::Reader<nbv_msg_SceneMesh> mesh_reader_;
  dds::Reader<nbv_msg_Snippet> snippet_reader_;
  dds::Reader<nbv_msg_CandidateSet> candidates_reader_;
  dds::Writer<nbv_msg_VinScores> scores_writer_;
  dds::WaitSet waitset_;
  std::map<std::string, geometry::CameraModel> cameras_;
  std::map<SnippetKey, Work> work_;
  uint64_t processed_ = 0;
};

}  // namespace
}  // namespace nbv::components

int main(int argc, char** argv) {
  using namespace nbv::components;
  nbv::oracle::LabelerOptions labeler;  // render.* decides the candidate camera, as for the oracle
  std::string model_dir = nbv::vin::DefaultModelDir();
  nbv::vin::FeatureOptions features;
  return RunComponentMain(
      argc, argv, "vin_scorer", "Score candidate views with a trained VIN v3 model; publish nbv/vin_scores.",
      [&](nbv::ParameterSet* p) {
        p->Add("model_dir", &model_dir, "run directory of nbv_vin train (model.pt, bin_values.pt, bins.json, config.json); default: the committed model");
        nbv::oracle::RegisterParameters(&labeler, p);
        nbv::vin::RegisterParameters(&features, p);
      },
      [&](Runtime* runtime) {
        nbv::vin::SetCpuThreads(features.num_threads);
        return VinScorerNode(runtime, model_dir, features, labeler.oracle.render).Run();
      });
}
