// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "oracle/rri_binning.h"
#include "store/store_reader.h"
#include "util/parameters.h"
#include "vin/features/vin_features.h"
#include "vin/net/vin_inputs.h"
#include "vin/net/vin_model.h"
#include "vin/net/vin_run.h"
#include "vin/training/threshold_losses.h"

namespace nbv::vin {

// What a model learns to predict: the scene's RRI (the paper's VIN) or one entity's RRI_e (an
// entity model, docs/entities.md; one example per snippet and labeled entity).
enum class TrainTarget { kScene, kEntity };
const EnumNames<TrainTarget>& TrainTargetNames();  // scene | entity

// One example of a store: a sample and, for an entity model, one of its entity labels.
struct ExampleRef {
  size_t position = 0;  // in the store's records
  int entity = -1;      // index in the sample's entity labels; -1: the scene
  size_t store = 0;     // which store of a training run: 0 the main one, i its i-th extra store
};
// The examples of `positions` for `target`: one per sample, or one per sample and entity labeled
// kOk (a sample without such entities gives none). For an entity target, `seen_rri` (optional)
// receives the RRI_e targets of the views that see their entity (RRI_e != 0), what an entity
// model's bins are fitted on, from the same pass over the samples.
std::vector<ExampleRef> ExampleRefs(const store::StoreReader& reader,
                                    const std::vector<size_t>& positions,
                                    TrainTarget target,
                                    std::vector<double>* seen_rri = nullptr);

// One snippet of a store as network inputs (B = 1) with its labels. Needs the store's
// vin_features block (nbv_label --store-blocks vin_features).
struct VinExample {
  VinInputs inputs;
  torch::Tensor rri;             // [1, C] float
  torch::Tensor labels;          // [1, C] long, ordinal bins
  torch::Tensor valid;           // [1, C] bool
  torch::Tensor voxel_evidence;  // [1, C] float: v_q, the coverage of the curriculum
  // What the features were computed for, as stored: the scene field's frame and every candidate's
  // pose (valid or not), for the heuristics evaluated on the same example.
  geometry::Rigid3d T_world_voxel;
  std::vector<geometry::Rigid3d> T_world_cams;
};

// `snippet` with a seeded `dropout` fraction of its semi-dense points removed and Gaussian noise of
// `noise_m` (m) added to the others' positions, and the occupancy bounds of what is left; at least
// one point is kept. The same seed gives the same points.
aria::Snippet PerturbedPoints(const aria::Snippet& snippet,
                              double dropout,
                              double noise_m,
                              uint64_t seed);

// Perturbs an example's points (PerturbedPoints) and recomputes its features from them.
struct PointAugmentation {
  double dropout = 0.0;
  double noise_m = 0.0;
  uint64_t seed = 0;
};

// The shape of a run on a store: the features' defaults (nbv_label computes the vin_features block
// with them, so the cube's extent is theirs) at the grid of the field stored at `position`, and the
// model's pooling, grids and classes.
RunShape StoreRunShape(const store::StoreReader& reader,
                       size_t position,
                       const VinModelOptions& model);

// The example of a sample loaded from `reader`, for a network of `shape`: the stored features, or
// with `augmentation` features recomputed from the perturbed points (the labels stay the stored
// ones). With `entity` >= 0 (an entity model's shape), the example of the sample's entity label
// of that index: its RRI_e targets (dataset::EntityTargetsOf) and the entity's inputs
// (ComputeEntityFeatures, AddEntityInputs). Throws ConfigError naming the store and what to
// rebuild when the vin_features block is missing or of another shape, and for an entity that is
// not labeled kOk or a shape that does not match the kind of example.
VinExample LoadExample(const store::StoreReader& reader,
                       const store::LoadedSample& sample,
                       const oracle::RriBinner& binner,
                       const RunShape& shape,
                       const PointAugmentation* augmentation = nullptr,
                       int entity = -1);

// Training configuration: the defaults are the Jan 2026 VIN v3 run (paper table 9, original HEAD
// config), except the gradient accumulation that suits our smaller stores. All keys can be set from
// a YAML file (nbv_vin train --config FILE) or --set key=value; RegisterTrainOptions lists them.
struct TrainOptions {
  // scene: the paper's VIN on the scene RRI. entity: an entity model on RRI_e, with the box
  // channel and entity features (docs/entities.md), bins fitted on the train split's RRI_e.
  TrainTarget target = TrainTarget::kScene;
  int epochs = 55;
  int snippets_per_step = 4;    // gradient accumulation over this many snippets
  double learning_rate = 8e-4;  // AdamW
  double weight_decay = 0.013244782;
  double grad_clip = 4.0;
  int num_classes = 15;
  uint64_t seed = 0;
  bool shuffle_candidates = true;
  int early_stopping_patience = 15;  // epochs without a better validation loss
  // Train on the first N scenes of the train split only (0: all), in the order of
  // sha256("subset|" + scene id), so that smaller subsets nest in larger ones: the points of a
  // learning curve. Bins are fitted on the subset; validation and test are unchanged.
  int train_scenes = 0;
  // Threshold loss (paper VIII-D): coral | balanced_bce | focal.
  ThresholdLoss loss = ThresholdLoss::kCoral;
  double focal_gamma = 2.0;
  // Auxiliary Huber loss on the expected RRI (eq. 47, 56, 71): weight max(w0 gamma^t, w_min); 0:
  // off.
  double aux_weight = 0.0;
  double aux_decay = 0.9;
  double aux_min_weight = 0.1;
  // Coverage-weight curriculum (eq. 72): candidate weight lerp(1, floor + (1 - floor) v_q^power,
  // lambda_t), lambda_t linear from `coverage_strength` to 0 over `coverage_anneal_epochs`; 0: off.
  double coverage_strength = 0.6;
  int coverage_anneal_epochs = 6;
  double coverage_floor = 0.2;
  double coverage_power = 1.0;
  // Point augmentation of training examples (docs/vin.md, "Augmentations"): each epoch drops this
  // fraction of a snippet's semi-dense points, moves the others by isotropic Gaussian noise of
  // this standard deviation (m) and recomputes its features from them. Approximate: the labels stay
  // the oracle's for the stored points. 0 and 0: the stored features (exact, and no feature work).
  double point_dropout = 0.0;
  double point_noise_m = 0.0;
  // ReduceLROnPlateau on the validation loss, once per epoch.
  double lr_factor = 0.4;
  int lr_patience = 2;
  double lr_threshold = 1e-3;  // relative improvement that counts
  int lr_cooldown = 1;
  double min_lr = 8e-7;
  VinModelOptions model;
  // The view-ray branch (model.view_ray_features = ViewRayFeatures::kCount): model.view_rays.
  bool view_rays = false;
  // The view-ray map (model.view_ray_map_channels = ViewRayMap::kCount): model.view_ray_map.
  bool view_ray_map = false;
  // Width x N (issue 31's ablation): model.field_dim, pose_hidden, pose_dim, grid_channels,
  // grid_dim and head_hidden times this (recorded in the run's shape); 1: the paper's widths.
  int model_width = 1;

  bool Check(std::string* error) const;
};

// The train split's positions, restricted to its first `train_scenes` scenes (TrainOptions; 0:
// all), in position order.
std::vector<size_t> TrainPositions(const store::StoreReader& reader, int train_scenes);

// The model a training run builds: options.model with its classes and, for an entity target, the
// box channel and entity features.
VinModelOptions TrainedModelOptions(const TrainOptions& options);

// Registers every TrainOptions field under its name (and model.head_dropout).
void RegisterTrainOptions(TrainOptions* options, ParameterSet* parameters);

struct EpochMetrics {
  int epoch = 0;
  double learning_rate = 0, coverage_strength = 0, aux_weight = 0, seconds = 0;
  double seconds_per_1000_snippets = 0;  // the epoch's time (train + validation) per 1000 snippets
  double train_loss = 0, train_spearman = 0, grad_norm = 0;
  // Validation (appendix XVIII-B): the training objective and plain CORAL loss (relative to a
  // uniform predictor, (K-1) ln 2), the other threshold losses as diagnostics, ranking and ordinal
  // metrics.
  double val_loss = 0, val_coral = 0, val_coral_relative = 0, val_balanced_bce = 0, val_focal = 0,
         val_aux_huber = 0;
  double val_spearman = 0, val_top3 = 0, val_monotonicity_violations = 0;
  double val_candidate_valid_fraction = 0, val_voxel_evidence_mean = 0,
         val_semidense_visibility_mean = 0;
};

// Where training is, for a progress line.
struct TrainProgress {
  int epoch = 0, epochs = 0, snippet = 0, snippets = 0;
  double running_loss = 0, eta_seconds = 0;
};

struct TrainCallbacks {
  std::function<void(const TrainProgress&)> on_progress;  // after every snippet
  std::function<void(const EpochMetrics&)> on_epoch;
};

// Trains on the store's train split (for an entity target, its (snippet, entity) examples) (bins
// fitted on train only, CORAL bias initialised to the class priors), validates on val (train if val
// is empty), and writes into out_dir: model.pt and bin_values.pt (best validation loss), bins.json,
// config.json (with the RunShape), metrics.jsonl and figures/ (learning curves, validation
// confusion matrix, label histogram, RRI distribution with bin edges). Seeded.
//
// Every sample of each `extra_train` store, whatever its split, trains too, after the main train
// split in the examples' order (bins and priors are fitted on all of them): the states of
// recorded closed-loop episodes (bringup/closed_loop_record.launch.yaml), which the walks of the
// main store never reach. Throws ConfigError when an extra store is the main store or another
// extra one, or holds a scene of the main store's val or test split (its labels would leak into
// the figures the run is chosen and reported on); train_scenes subsets the main store only.
std::vector<EpochMetrics> Train(const store::StoreReader& reader,
                                const TrainOptions& options,
                                const std::string& out_dir,
                                const TrainCallbacks& callbacks = {},
                                const std::vector<const store::StoreReader*>& extra_train = {});

}  // namespace nbv::vin
