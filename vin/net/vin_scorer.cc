// SPDX-License-Identifier: Apache-2.0
#include "vin/net/vin_scorer.h"

#include <chrono>
#include <cmath>
#include <filesystem>

#include "util/errors.h"
#include "util/sha256.h"
#include "vin/net/vin_inputs.h"
#include "vin/net/vin_run.h"

namespace nbv::vin {

std::string DefaultModelDir() { return NBV_DEFAULT_MODEL_DIR; }
std::string DefaultEntityModelDir() { return NBV_ENTITY_MODEL_DIR; }

VinScorer::VinScorer(const std::string& run_dir, const FeatureOptions& features)
    : features_(features) {
  TrainedRun run = LoadTrainedRun(run_dir);
  run.shape.CheckFeatures(features, run_dir);
  shape_ = run.shape;
  model_ = run.model;
  bin_values_ = run.bin_values;
  bins_ = std::move(run.bins);
  model_id_ = std::filesystem::path(run_dir).filename().string() + "@" +
              Sha256OfFile(run_dir + "/model.pt").substr(0, 12);
}

CandidateScores VinScorer::Score(const aria::Snippet& snippet,
                                 const geometry::Rigid3d& T_world_reference,
                                 const std::vector<geometry::Rigid3d>& T_world_cams,
                                 const geometry::CameraModel& camera,
                                 const aria::Entity* entity) {
  if (shape_.entity_model() != (entity != nullptr)) {
    throw ConfigError(model_id_ + (entity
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
  VinInputs inputs =
      MakeInputs(features, shape_.pool_grid, T_world_reference, snippet.T_world_rig, T_world_cams);
  if (entity) {
    AddEntityInputs(ComputeEntityFeatures(*entity,
                                          features.field,
                                          snippet.points_world,
                                          T_world_cams,
                                          camera,
                                          features_.num_threads),
                    &inputs);
  }
  const VinOutputs out = model_->forward(inputs);
  const torch::Tensor score = out.expected_normalized.reshape({-1}).contiguous();
  const torch::Tensor p = out.probabilities.reshape({-1, bins_.num_classes}).contiguous();
  scores.expected_score.assign(score.data_ptr<float>(), score.data_ptr<float>() + score.numel());
  scores.probabilities.assign(p.data_ptr<float>(), p.data_ptr<float>() + p.numel());
  const torch::Tensor rri = bin_values_->ExpectedRri(out.probabilities).reshape({-1}).contiguous();
  scores.expected_rri.assign(rri.data_ptr<float>(), rri.data_ptr<float>() + rri.numel());
  scores.features_ms = std::chrono::duration<double, std::milli>(features_done - start).count();
  scores.network_ms =
      std::chrono::duration<double, std::milli>(Clock::now() - features_done).count();
  float best = -1;
  for (size_t c = 0; c < T_world_cams.size(); ++c) {
    const bool valid = features.voxel_evidence[c] > 0 &&
                       features.semidense_stats[c][ProjectionStats::kVisibility] > 0;
    scores.valid.push_back(valid);
    if (valid && scores.expected_score[c] > best) {
      best = scores.expected_score[c];
      scores.best_index = static_cast<int>(c);
    }
  }
  return scores;
}

}  // namespace nbv::vin
