// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

#include "aria/entities.h"
#include "aria/snippetizer.h"
#include "geometry/camera_model.h"
#include "oracle/rri_binning.h"
#include "vin/features/vin_features.h"
#include "vin/net/trained_model.h"

namespace nbv::vin {

// VIN predictions for one snippet's candidates.
struct CandidateScores {
  std::vector<float> expected_score;  // in [0, 1], the ranking score
  std::vector<float> expected_rri;    // sum_k p_k u_k with the run's monotone bin values (eq. 43)
  std::vector<float> probabilities;   // K per candidate
  std::vector<bool> valid;            // eq. 35: voxel evidence > 0 and semi-dense visibility > 0
  int best_index = -1;                // highest expected score among valid candidates
  double features_ms = 0, network_ms = 0;  // where the time went
};

// Eq. 51 on predictions, for a focus (nbv/focus): expected_rri = entity_weight * the entity
// model's + scene_weight * the scene model's, expected_score the same weighted mean of the scores
// (/ (entity_weight + scene_weight), in [0, 1]), the entity model's probabilities and validity,
// best_index recomputed; `scene` may be nullptr when scene_weight is 0. Throws ConfigError for
// predictions of different candidates.
CandidateScores WeightedScores(const CandidateScores& entity,
                               double entity_weight,
                               const CandidateScores* scene,
                               double scene_weight);

// The committed default run, vin/models/default (trained by bringup/train_vin.sh; docs/vin.md).
std::string DefaultModelDir();
// The committed entity model, vin/models/entity (trained by bringup/train_vin_entity.sh).
std::string DefaultEntityModelDir();

// A trained scorer loaded from a run directory (model.pt, bin_values.pt, bins.json, config.json, as
// nbv_vin train writes) or an ensemble of runs (TrainedModel). Refuses a run whose config and bins
// disagree, or a model or bin-values file that does not load, with a message naming the file, and
// feature options whose shapes differ from the run's (RunShape). `features` also carry an external
// scene-field directory and the threads. An entity model (nbv_vin train --set target=entity) scores
// candidates for one entity, given to Score; a scene model for none. Not thread-safe.
class VinScorer {
 public:
  explicit VinScorer(const std::string& run_dir, const FeatureOptions& features = {});
  CandidateScores Score(const aria::Snippet& snippet,
                        const geometry::Rigid3d& T_world_reference,
                        const std::vector<geometry::Rigid3d>& T_world_cams,
                        const geometry::CameraModel& camera,
                        const aria::Entity* entity = nullptr);
  const std::string& model_id() const { return model_.id(); }
  bool entity_model() const { return model_.shape().entity_model(); }
  const oracle::RriBinner& bins() const { return model_.bins(); }

 private:
  TrainedModel model_;
  FeatureOptions features_;
};

}  // namespace nbv::vin
