// SPDX-License-Identifier: Apache-2.0
#include "components/vin_scorer/vin_scorer_node.h"

#include <cstdlib>

#include "components/messages/conversions.h"
#include "components/vin_scorer/next_view_message.h"
#include "oracle/oracle_parameters.h"
#include "util/errors.h"

namespace nbv::components {

VinScorerNode::VinScorerNode(Runtime* runtime,
                             const std::string& model_dir,
                             const std::string& entity_model_dir,
                             const vin::FeatureOptions& features,
                             const oracle::RenderOptions& render)
    : runtime_(runtime),
      render_(render),
      scorer_(model_dir, features),
      entity_model_dir_(entity_model_dir),
      features_(features),
      topics_(runtime->participant()),
      focus_reader_(runtime->participant(), topics_.focus, dds::WorkItemQos()),
      calibration_reader_(runtime->participant(), topics_.scene_calibration, dds::WorkItemQos()),
      snippet_reader_(runtime->participant(), topics_.snippets, dds::WorkItemQos()),
      candidates_reader_(runtime->participant(), topics_.candidates, dds::WorkItemQos()),
      scores_writer_(runtime, topics_.vin_scores, dds::WorkItemQos()),
      next_view_writer_(runtime, topics_.next_view, dds::WorkItemQos()),
      waitset_(runtime->MakeWaitSet()) {
  for (const dds_entity_t reader : {calibration_reader_.get(),
                                    snippet_reader_.get(),
                                    candidates_reader_.get(),
                                    focus_reader_.get()}) {
    waitset_.Attach(reader);
  }
  if (scorer_.entity_model())
    throw ConfigError("model_dir " + model_dir +
                      " is an entity model; give it as entity_model_dir");
  if (!vin::ModelShape(entity_model_dir).entity_model())
    throw ConfigError("entity_model_dir " + entity_model_dir +
                      " is a scene model (train one with nbv_vin train --set target=entity)");
  runtime_->Log("info", "model " + scorer_.model_id() + ", entity model " + entity_model_dir);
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
    focus_reader_.Take(
        [&](const nbv_msgs_msg_dds__Focus_& msg) {
          aria::EntityFocus focus;
          try {
            focus = FocusFromMessage(msg);
          } catch (const ConfigError& error) {  // a person's bad focus must not stop the scorer
            runtime_->Log(
                "warning",
                std::string("focus refused, the scene's focus unchanged: ") + error.what());
            return;
          }
          runtime_->Log("info",
                        std::string("scene ") + msg.scene_id + ": focus on entity " +
                            std::to_string(focus.entity.uid) + " (" + focus.entity.class_name +
                            ")");
          focus_.insert_or_assign(msg.scene_id, focus);
        },
        [&](const nbv_msgs_msg_dds__Focus_& msg) {
          runtime_->Log("info", std::string("scene ") + msg.scene_id + ": focus cleared");
          focus_.erase(msg.scene_id);
        });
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
  const auto focus = focus_.find(key.first);
  const bool focused = focus != focus_.end();
  std::string model_id = scorer_.model_id();
  vin::CandidateScores scores;
  if (focused) {
    if (!entity_scorer_) entity_scorer_.emplace(entity_model_dir_, features_);
    const double scene_weight = focus->second.scene_weight;
    model_id = entity_scorer_->model_id() + (scene_weight > 0 ? "+" + scorer_.model_id() : "");
    if (!set.kept.empty()) {
      const vin::CandidateScores entity = entity_scorer_->Score(
          snippet, set.T_world_reference, set.KeptPoses(), camera, &focus->second.entity);
      vin::CandidateScores scene;
      if (scene_weight > 0)
        scene = scorer_.Score(snippet, set.T_world_reference, set.KeptPoses(), camera);
      scores = vin::WeightedScores(entity, focus->second.entity_weight, &scene, scene_weight);
    }
  } else if (!set.kept.empty()) {
    scores = scorer_.Score(snippet, set.T_world_reference, set.KeptPoses(), camera);
  }
  guidance::Recommendation next_view = guidance::Recommend(
      snippet, set, {scores.expected_score, scores.expected_rri, scores.valid}, model_id);
  const auto published = published_ns_.find(key);
  if (published != published_ns_.end()) {
    next_view.latency_ms = (WallClockNs() - published->second) * 1e-6;
    published_ns_.erase(published);
  }
  next_view_writer_.Publish(ToMessage(next_view).get());
  Outgoing<nbv_msgs_msg_dds__VinScores_> out;
  out.msg.scene_id = out.storage.String(key.first);
  out.msg.snippet_id = key.second;
  out.msg.model_id = out.storage.String(model_id);
  out.msg.num_classes = (focused ? *entity_scorer_ : scorer_).bins().num_classes;
  out.msg.focused = focused;
  out.msg.focus_entity_uid = focused ? focus->second.entity.uid : 0;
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
             "run directory of nbv_vin train (model.pt, bin_values.pt, bins.json, config.json) or "
             "an ensemble of runs (nbv_vin ensemble); default: the committed model");
      p->Add("entity_model_dir",
             &entity_model_dir_,
             "entity model run directory (nbv_vin train --set target=entity), used while a "
             "scene has a focus (nbv/focus); default: the committed entity model");
      oracle::RegisterParameters(&labeler_, p);  // render.* decides the candidate camera
      vin::RegisterParameters(&features_, p);
    }
    int Run(Runtime* runtime) override {
      vin::ConfigureCpuRuntime(features_.num_threads);
      return VinScorerNode(
                 runtime, model_dir_, entity_model_dir_, features_, labeler_.oracle.render)
          .Run();
    }

   private:
    oracle::LabelerOptions labeler_;
    std::string model_dir_ = vin::DefaultModelDir();
    std::string entity_model_dir_ = vin::DefaultEntityModelDir();
    vin::FeatureOptions features_;
  };
  return {"vin_scorer",
          "Score candidate views with a trained VIN v3 model; publish nbv/vin_scores.",
          [] { return std::make_unique<Scorer>(); }};
}

}  // namespace nbv::components
