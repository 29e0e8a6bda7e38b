// SPDX-License-Identifier: Apache-2.0
#include "components/vin_scorer/vin_scorer_node.h"

#include <cstdlib>

#include "components/messages/conversions.h"
#include "components/vin_scorer/next_view_message.h"
#include "oracle/oracle_parameters.h"

namespace nbv::components {

VinScorerNode::VinScorerNode(Runtime* runtime,
                             const std::string& model_dir,
                             const vin::FeatureOptions& features,
                             const oracle::RenderOptions& render)
    : runtime_(runtime),
      render_(render),
      scorer_(model_dir, features),
      topics_(runtime->participant()),
      calibration_reader_(runtime->participant(), topics_.scene_calibration, dds::WorkItemQos()),
      snippet_reader_(runtime->participant(), topics_.snippets, dds::WorkItemQos()),
      candidates_reader_(runtime->participant(), topics_.candidates, dds::WorkItemQos()),
      scores_writer_(runtime, topics_.vin_scores, dds::WorkItemQos()),
      next_view_writer_(runtime, topics_.next_view, dds::WorkItemQos()),
      waitset_(runtime->MakeWaitSet()) {
  for (const dds_entity_t reader :
       {calibration_reader_.get(), snippet_reader_.get(), candidates_reader_.get()}) {
    waitset_.Attach(reader);
  }
  runtime_->Log("info", "model " + scorer_.model_id());
  if (std::getenv("GOMP_SPINCOUNT") == nullptr) {
    runtime_->Log("info",
                  "GOMP_SPINCOUNT is not set: LibTorch's OpenMP threads spin after every forward "
                  "pass and slow the next snippet's features by ~3 ms; start with "
                  "GOMP_SPINCOUNT=20000 (bringup's launch files do)");
  }
}

int VinScorerNode::Run() {
  while (!runtime_->ShouldStop()) {
    waitset_.Wait(std::chrono::milliseconds(200));
    calibration_reader_.Take([&](const nbv_msgs_msg_dds__SceneCalibration_& msg) {
      cameras_.insert_or_assign(msg.scene_id,
                                oracle::CandidateCamera(CalibrationFromMessage(msg.rgb), render_));
    });
    snippet_reader_.Take(
        [&](const nbv_msgs_msg_dds__Snippet_& msg) {
          work_.Set({msg.scene_id, msg.snippet_id}, FromMessage(msg));
          published_ns_[{msg.scene_id, msg.snippet_id}] = msg.header.stamp_ns;
        },
        [&](const nbv_msgs_msg_dds__Snippet_& msg) {
          const SnippetKey key{msg.scene_id, msg.snippet_id};
          work_.Erase(key);
          published_ns_.erase(key);
          DisposeSnippet(&scores_writer_.writer(), key);
          DisposeSnippet(&next_view_writer_.writer(), key);
        });
    candidates_reader_.Take([&](const nbv_msgs_msg_dds__CandidateSet_& msg) {
      work_.Set({msg.scene_id, msg.snippet_id}, FromMessage(msg));
    });
    work_.TakeComplete(
        [&](const SnippetKey& key, aria::Snippet& snippet, oracle::CandidateSet& candidates) {
          Publish(key, snippet, candidates, cameras_.at(key.first));
        },
        [&](const SnippetKey& key) { return cameras_.count(key.first) > 0; },
        [&] { return runtime_->ShouldStop(); });
    runtime_->Heartbeat("running", processed_, 0, "");
  }
  return 0;
}

void VinScorerNode::Publish(const SnippetKey& key,
                            const aria::Snippet& snippet,
                            const oracle::CandidateSet& set,
                            const geometry::CameraModel& camera) {
  vin::CandidateScores scores;
  if (!set.kept.empty())
    scores = scorer_.Score(snippet, set.T_world_reference, set.KeptPoses(), camera);
  guidance::Recommendation next_view = guidance::Recommend(
      snippet, set, {scores.expected_score, scores.expected_rri, scores.valid}, scorer_.model_id());
  const auto published = published_ns_.find(key);
  if (published != published_ns_.end()) {
    next_view.latency_ms = (WallClockNs() - published->second) * 1e-6;
    published_ns_.erase(published);
  }
  next_view_writer_.Publish(ToMessage(next_view).get());
  Outgoing<nbv_msgs_msg_dds__VinScores_> out;
  out.msg.scene_id = out.storage.String(key.first);
  out.msg.snippet_id = key.second;
  out.msg.model_id = out.storage.String(scorer_.model_id());
  out.msg.num_classes = scorer_.bins().num_classes;
  out.storage.Set(&out.msg.expected_score, scores.expected_score);
  out.storage.Set(&out.msg.expected_rri, scores.expected_rri);
  out.storage.Set(&out.msg.probabilities, scores.probabilities);
  out.storage.Bools(&out.msg.valid, scores.valid);
  out.msg.best_index = scores.best_index;
  if (scores_writer_.Publish(&out)) ++processed_;
}

ComponentInfo VinScorerComponent() {
  class Scorer : public Component {
   public:
    void RegisterParameters(ParameterSet* p) override {
      p->Add("model_dir",
             &model_dir_,
             "run directory of nbv_vin train (model.pt, bin_values.pt, bins.json, config.json); "
             "default: the committed model");
      oracle::RegisterParameters(&labeler_, p);  // render.* decides the candidate camera
      vin::RegisterParameters(&features_, p);
    }
    int Run(Runtime* runtime) override {
      vin::ConfigureCpuRuntime(features_.num_threads);
      return VinScorerNode(runtime, model_dir_, features_, labeler_.oracle.render).Run();
    }

   private:
    oracle::LabelerOptions labeler_;
    std::string model_dir_ = vin::DefaultModelDir();
    vin::FeatureOptions features_;
  };
  return {"vin_scorer",
          "Score candidate views with a trained VIN v3 model; publish nbv/vin_scores.",
          [] { return std::make_unique<Scorer>(); }};
}

}  // namespace nbv::components
