// SPDX-License-Identifier: Apache-2.0
#include "vin/net/vin_scorer.h"

#include <chrono>
#include <cmath>

#include "util/errors.h"
#include "vin/net/vin_inputs.h"
#include "vin/net/vin_run.h"

namespace nbv::vin {

namespace {

// The highest expected score among the valid candidates, -1 if none is valid.
int BestValidIndex(const CandidateScores& scores) {
  int best = -1;
  for (size_t c = 0; c < scores.expected_score.size(); ++c) {
    if (scores.valid[c] && (best < 0 || scores.expected_score[c] > scores.expected_score[best]))
      best = static_cast<int>(c);
  }
  return best;
}

}  // namespace

CandidateScores WeightedScores(const CandidateScores& entity,
                               double entity_weight,
                               const CandidateScores* scene,
                               double scene_weight) {
  const size_t count = entity.expected_score.size();
  if (scene_weight > 0 && (scene == nullptr || scene->expected_score.size() != count))
    throw ConfigError("eq. 51 with a scene weight needs the scene model's scores of the same " +
                      std::to_string(count) + " candidates");
  CandidateScores total = entity;
  const double norm = entity_weight + scene_weight;
  for (size_t c = 0; c < count; ++c) {
    const double scene_score = scene_weight > 0 ? scene->expected_score[c] : 0.0;
    const double scene_rri = scene_weight > 0 ? scene->expected_rri[c] : 0.0;
    total.expected_score[c] = static_cast<float>(
        (entity_weight * entity.expected_score[c] + scene_weight * scene_score) / norm);
    total.expected_rri[c] =
        static_cast<float>(entity_weight * entity.expected_rri[c] + scene_weight * scene_rri);
  }
  if (scene_weight > 0) {
    total.features_ms += scene->features_ms;
    total.network_ms += scene->network_ms;
  }
  total.best_index = BestValidIndex(total);
  return total;
}

std::string DefaultModelDir() { return NBV_DEFAULT_MODEL_DIR; }
std::string DefaultEntityModelDir() { return NBV_ENTITY_MODEL_DIR; }

VinScorer::VinScorer(const std::string& run_dir, const FeatureOptions& features)
    : model_(run_dir), features_(features) {
  model_.shape().CheckFeatures(features, run_dir);
}

CandidateScores VinScorer::Score(const aria::Snippet& snippet,
                                 const geometry::Rigid3d& T_world_reference,
                                 const std::vector<geometry::Rigid3d>& T_world_cams,
                                 const geometry::CameraModel& camera,
                                 const aria::Entity* entity) {
  if (entity_model() != (entity != nullptr)) {
    throw ConfigError(model_id() + (entity
                                        ? " is a scene model: it scores no entity"
                                        : " is an entity model: it needs an entity to score for"));
  }
  CandidateScores scores;
  if (T_world_cams.empty()) return scores;
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const SnippetFeatures features = ComputeSnippetFeatures(snippet, T_world_cams, camera, features_);
  const auto features_done = Clock::now();
  // Inference mode, not only no-grad: no version counters or views tracked (~5 % of the forward).
  const c10::InferenceMode inference;
  VinInputs inputs = MakeInputs(
      features, model_.shape().pool_grid, T_world_reference, snippet.T_world_rig, T_world_cams);
  AddViewRayInputs(model_.shape(), features.field, T_world_cams, &inputs);
  if (entity) {
    AddEntityInputs(ComputeEntityFeatures(*entity,
                                          features.field,
                                          snippet.points_world,
                                          T_world_cams,
                                          camera,
                                          features_.num_threads),
                    &inputs);
  }
  const Prediction out = model_.Predict(inputs);
  const torch::Tensor score = out.expected_normalized.reshape({-1}).contiguous();
  const torch::Tensor p = out.probabilities.reshape({-1, bins().num_classes}).contiguous();
  scores.expected_score.assign(score.data_ptr<float>(), score.data_ptr<float>() + score.numel());
  scores.probabilities.assign(p.data_ptr<float>(), p.data_ptr<float>() + p.numel());
  const torch::Tensor rri = out.expected_rri.reshape({-1}).contiguous();
  scores.expected_rri.assign(rri.data_ptr<float>(), rri.data_ptr<float>() + rri.numel());
  scores.features_ms = std::chrono::duration<double, std::milli>(features_done - start).count();
  scores.network_ms =
      std::chrono::duration<double, std::milli>(Clock::now() - features_done).count();
  for (size_t c = 0; c < T_world_cams.size(); ++c) {
    scores.valid.push_back(features.voxel_evidence[c] > 0 &&
                           features.semidense_stats[c][ProjectionStats::kVisibility] > 0);
  }
  scores.best_index = BestValidIndex(scores);
  return scores;
}

}  // namespace nbv::vin
