// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "oracle/rri_binning.h"
#include "store/store_reader.h"
#include "vin/vin_features.h"
#include "vin/vin_model.h"

namespace nbv::vin {

// Network inputs (B = 1) of one snippet from its parameter-free features and candidate poses; the
// one place that turns features into tensors, for training, evaluation and vin_scorer.
VinInputs MakeInputs(const SnippetFeatures& features, const geometry::Rigid3d& T_world_reference,
                     const std::vector<geometry::Rigid3d>& T_world_cams);

// One snippet of a store as network inputs (B = 1) with its labels. Needs the store's
// vin_features block (nbv_label --store-blocks vin_features).
struct VinExample {
  VinInputs inputs;
  torch::Tensor rri;     // [1, C] float
  torch::Tensor labels;  // [1, C] long, ordinal bins
  torch::Tensor valid;   // [1, C] bool
};

// The example of a sample loaded from `reader`. Throws std::runtime_error naming the store and what
// to rebuild when the vin_features block is missing.
VinExample LoadExample(const store::StoreReader& reader, const store::LoadedSample& sample, const oracle::RriBinner& binner);

struct TrainOptions {
  int epochs = 20;
  int snippets_per_step = 4;     // gradient accumulation over this many snippets
  double learning_rate = 8e-4;   // AdamW (the original's HEAD config)
  double weight_decay = 0.013244782;
  double grad_clip = 4.0;
  int num_classes = 15;
  uint64_t seed = 0;
  bool shuffle_candidates = true;
  int early_stopping_patience = 15;  // epochs without a better validation loss
  VinModelOptions model;
};

struct EpochMetrics {
  int epoch = 0;
  double train_loss = 0, val_loss = 0, val_coral_relative = 0, val_spearman = 0, val_top3 = 0,
         val_monotonicity_violations = 0, grad_norm = 0;
};

// Trains on the store's train split (bins fitted on train only, CORAL bias initialised to the
// class priors), validates on val (train if val is empty), writes model.pt, bins.json,
// metrics.jsonl and config.json into out_dir. Seeded.
std::vector<EpochMetrics> Train(const store::StoreReader& reader, const TrainOptions& options, const std::string& out_dir,
                                const std::function<void(const EpochMetrics&)>& on_epoch = {});

// A run directory written by Train, loaded for inference (model in eval mode). Throws
// std::runtime_error naming the file when config.json and bins.json disagree or model.pt does not load.
struct TrainedRun {
  VinModel model{nullptr};
  oracle::RriBinner bins;
};
TrainedRun LoadTrainedRun(const std::string& run_dir);

}  // namespace nbv::vin
