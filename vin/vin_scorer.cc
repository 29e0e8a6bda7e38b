// SPDX-License-Identifier: Apache-2.0
#include "vin/vin_scorer.h"

#include <cmath>
#include <filesystem>

#include "util/sha256.h"
#include "vin/vin_training.h"

namespace nbv::vin {

VinScorer::VinScorer(const std::string& run_dir) {
  TrainedRun run = LoadTrainedRun(run_dir);
  model_ = run.model;
  bins_ = std::move(run.bins);
  model_id_ = std::filesystem::path(run_dir).filename().string() + "@" + Sha256OfFile(run_dir + "/model.pt").substr(0, 12);
}

CandidateScores VinScorer::Score(const aria::Snippet& snippet, const geometry::Rigid3d& T_world_reference,
                                 const std::vector<geometry::Rigid3d>& T_world_cams, const geometry::CameraModel& camera) {
  CandidateScores scores;
  if (T_world_cams.empty()) return scores;
  const SnippetFeatures features = ComputeSnippetFeatures(snippet, T_world_cams, camera, features_);
  torch::NoGradGuard no_grad;
  const VinOutputs out = model_->forward(MakeInputs(features, T_world_reference, T_world_cams));
  const torch::Tensor score = out.expected_normalized.reshape({-1}).contiguous();
  const torch::Tensor p = out.probabilities.reshape({-1, bins_.num_classes}).contiguous();
  scores.expected_score.assign(score.data_ptr<float>(), score.data_ptr<float>() + score.numel());
  scores.probabilities.assign(p.data_ptr<float>(), p.data_ptr<float>() + p.numel());
  float best = -1;
  for (size_t c = 0; c < T_world_cams.size(); ++c) {
    double rri = 0;
    for (int k = 0; k < bins_.num_classes; ++k) {
      const double mean = std::isfinite(bins_.bin_means[k]) ? bins_.bin_means[k] : 0.0;
      rri += scores.probabilities[c * bins_.num_classes + k] * mean;
    }
    scores.expected_rri.push_back(static_cast<float>(rri));
    const bool valid = features.voxel_valid[c] > 0 && features.semidense_stats[c][2] > 0;
    scores.valid.push_back(valid);
    if (valid && scores.expected_score[c] > best) {
      best = scores.expected_score[c];
      scores.best_index = static_cast<int>(c);
    }
  }
  return scores;
}

}  // namespace nbv::vin
