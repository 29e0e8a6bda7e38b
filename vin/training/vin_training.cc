// SPDX-License-Identifier: Apache-2.0
#include "vin/training/vin_training.h"

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <future>
#include <nlohmann/json.hpp>
#include <numeric>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "dataset/labeled_sample.h"
#include "dataset/train_bins.h"
#include "util/atomic_file.h"
#include "util/errors.h"
#include "util/options_check.h"
#include "util/random.h"
#include "util/sha256.h"
#include "vin/features/ranking_metrics.h"
#include "vin/features/view_heuristics.h"
#include "viz/charts.h"

namespace nbv::vin {

namespace {

void RequireVinFeatures(const store::StoreReader& reader) {
  if (std::find(reader.blocks().begin(), reader.blocks().end(), "vin_features") ==
      reader.blocks().end()) {
    throw ConfigError(
        reader.directory() +
        " has no vin_features block: rebuild it with nbv_label --store-blocks vin_features");
  }
}

// The example of `sample` with the features in `stored` (the stored ones or recomputed).
VinExample ExampleOf(const store::StoreReader& reader,
                     const store::LoadedSample& sample,
                     const dataset::StoredVinFeatures& stored,
                     const oracle::RriBinner& binner,
                     const RunShape& shape) {
  if (stored.features.field.size != shape.grid_size) {
    throw ConfigError(reader.directory() + ": " + sample.record.key + " has a scene field of " +
                      std::to_string(stored.features.field.size) + "^3 voxels, the run " +
                      std::to_string(shape.grid_size) + "^3");
  }
  VinExample example;
  example.inputs = MakeInputs(stored.features,
                              shape.pool_grid,
                              stored.T_world_reference,
                              stored.T_world_frames,
                              stored.T_world_cams);
  AddViewRayInputs(shape, stored.features.field, stored.T_world_cams, &example.inputs);
  const torch::Tensor rri = TensorFromNpy(sample.Array("rri"));
  example.rri = rri.to(torch::kFloat).unsqueeze(0);
  std::vector<int64_t> labels;
  for (int64_t c = 0; c < rri.size(0); ++c) labels.push_back(binner.Label(rri[c].item<double>()));
  example.labels = torch::tensor(labels, torch::kLong).unsqueeze(0);
  example.valid = TensorFromNpy(sample.Array("candidates_valid")).to(torch::kBool).unsqueeze(0) &
                  torch::isfinite(example.rri);
  example.voxel_evidence = torch::tensor(stored.features.voxel_evidence).unsqueeze(0);
  example.T_world_voxel = stored.features.field.T_world_voxel;
  example.T_world_cams = stored.T_world_cams;
  return example;
}

}  // namespace

RunShape StoreRunShape(const store::StoreReader& reader,
                       size_t position,
                       const VinModelOptions& model) {
  RunShape shape = RunShape::Of(FeatureOptions{}, model);
  shape.grid_size = static_cast<int>(reader.Load(position).Array("vin_scene_field").shape.at(1));
  return shape;
}

VinExample LoadExample(const store::StoreReader& reader,
                       const store::LoadedSample& sample,
                       const oracle::RriBinner& binner,
                       const RunShape& shape,
                       const PointAugmentation* augmentation,
                       int entity) {
  RequireVinFeatures(reader);
  if (shape.entity_model() != (entity >= 0)) {
    throw ConfigError(reader.directory() + ": " + sample.record.key + ": " +
                      (entity >= 0 ? "an entity example for a scene model"
                                   : "a scene example for an entity model"));
  }
  dataset::StoredVinFeatures stored = dataset::ReadVinFeatures(sample, shape.half_extent_m);
  std::optional<dataset::LabeledSnippet> labeled;
  if (augmentation || entity >= 0) labeled = dataset::ReadLabeledSample(sample);
  if (augmentation) {
    stored.features = ComputeSnippetFeatures(
        PerturbedPoints(
            labeled->snippet, augmentation->dropout, augmentation->noise_m, augmentation->seed),
        stored.T_world_cams,
        labeled->camera,
        shape.Features());
  }
  VinExample example = ExampleOf(reader, sample, stored, binner, shape);
  if (entity < 0) return example;
  const std::vector<dataset::EntityTargets> targets = dataset::EntityTargetsOf(*labeled);
  const auto target = std::find_if(targets.begin(), targets.end(), [&](const auto& t) {
    return t.entity == static_cast<size_t>(entity);
  });
  if (target == targets.end()) {
    throw ConfigError(reader.directory() + ": " + sample.record.key + " has no entity label " +
                      std::to_string(entity) + " with status ok");
  }
  const int64_t count = static_cast<int64_t>(target->rri.size());
  if (count != example.rri.size(1)) {
    throw ConfigError(reader.directory() + ": " + sample.record.key + ": entity labels for " +
                      std::to_string(count) + " candidates, the features for " +
                      std::to_string(example.rri.size(1)));
  }
  std::vector<int64_t> labels;
  std::vector<uint8_t> valid;
  for (int64_t c = 0; c < count; ++c) {
    labels.push_back(binner.Label(target->rri[c]));
    valid.push_back(target->valid[c]);
  }
  example.rri = torch::tensor(target->rri, torch::kDouble).to(torch::kFloat).unsqueeze(0);
  example.labels = torch::tensor(labels, torch::kLong).unsqueeze(0);
  example.valid = torch::tensor(valid, torch::kUInt8).to(torch::kBool).unsqueeze(0);
  AddEntityInputs(ComputeEntityFeatures(labeled->labels.entities[entity].entity,
                                        stored.features.field,
                                        labeled->snippet.points_world,
                                        stored.T_world_cams,
                                        labeled->camera,
                                        1),
                  &example.inputs);
  return example;
}

std::vector<ExampleRef> ExampleRefs(const store::StoreReader& reader,
                                    const std::vector<size_t>& positions,
                                    TrainTarget target,
                                    std::vector<double>* seen_rri) {
  std::vector<ExampleRef> refs;
  for (const size_t position : positions) {
    if (target == TrainTarget::kScene) {
      refs.push_back({position, -1});
      continue;
    }
    for (const dataset::EntityTargets& t :
         dataset::EntityTargetsOf(dataset::ReadLabeledSample(reader.Load(position)))) {
      refs.push_back({position, static_cast<int>(t.entity)});
      for (size_t c = 0; seen_rri && c < t.rri.size(); ++c) {
        if (t.valid[c] && t.rri[c] != 0.0) seen_rri->push_back(t.rri[c]);
      }
    }
  }
  return refs;
}

const EnumNames<TrainTarget>& TrainTargetNames() {
  static const EnumNames<TrainTarget> kNames(
      "training target", {{TrainTarget::kScene, "scene"}, {TrainTarget::kEntity, "entity"}});
  return kNames;
}

aria::Snippet PerturbedPoints(const aria::Snippet& snippet,
                              double dropout,
                              double noise_m,
                              uint64_t seed) {
  Rng rng(seed);
  aria::Snippet perturbed = snippet;
  perturbed.point_uids.clear();
  perturbed.points_world.clear();
  perturbed.inv_dist_std.clear();
  perturbed.dist_std.clear();
  perturbed.num_observations.clear();
  perturbed.occupancy_bounds.setEmpty();
  for (size_t i = 0; i < snippet.num_points(); ++i) {
    // Always draw both, so that a point's fate does not depend on the other option.
    const bool kept = rng.Bernoulli(1.0 - dropout);
    // One draw per statement: the order of evaluation of function arguments is unspecified.
    Eigen::Vector3d offset;
    for (int axis = 0; axis < 3; ++axis) offset[axis] = noise_m * rng.Normal();
    if (!kept && !(i + 1 == snippet.num_points() && perturbed.points_world.empty())) continue;
    perturbed.point_uids.push_back(snippet.point_uids[i]);
    perturbed.points_world.push_back(snippet.points_world[i] + offset.cast<float>());
    perturbed.inv_dist_std.push_back(snippet.inv_dist_std[i]);
    perturbed.dist_std.push_back(snippet.dist_std[i]);
    perturbed.num_observations.push_back(snippet.num_observations[i]);
    perturbed.occupancy_bounds.extend(perturbed.points_world.back().cast<double>());
  }
  return perturbed;
}

bool TrainOptions::Check(std::string* error) const {
  if (!model.Check(error)) return false;
  OptionsCheck check("TrainOptions", error);
  check.Require(epochs >= 1, "epochs", "epochs >= 1", epochs)
      .Require(target == TrainTarget::kScene || (point_dropout == 0 && point_noise_m == 0),
               "point_dropout, point_noise_m",
               "0 for an entity target (point augmentation recomputes scene features only)",
               point_dropout,
               point_noise_m)
      .Require(model_width >= 1 && model_width <= 8, "model.width", "1 <= width <= 8", model_width)
      .Require(snippets_per_step >= 1, "snippets_per_step", ">= 1", snippets_per_step)
      .Require(learning_rate > 0, "learning_rate", "learning_rate > 0", learning_rate)
      .Require(num_classes >= 3, "num_classes", "num_classes >= 3", num_classes)
      .Require(aux_weight >= 0 && aux_min_weight >= 0 && aux_decay > 0 && aux_decay <= 1,
               "aux_weight, aux_min_weight, aux_decay",
               "weights >= 0, 0 < decay <= 1",
               aux_weight,
               aux_min_weight,
               aux_decay)
      .Require(coverage_strength >= 0 && coverage_strength <= 1 && coverage_anneal_epochs >= 1,
               "coverage_strength, coverage_anneal_epochs",
               "strength in [0, 1], epochs >= 1",
               coverage_strength,
               coverage_anneal_epochs)
      .Require(point_dropout >= 0 && point_dropout < 1,
               "point_dropout",
               "0 <= point_dropout < 1",
               point_dropout)
      .Require(point_noise_m >= 0 && point_noise_m < 1,
               "point_noise_m",
               "0 <= point_noise_m < 1 m",
               point_noise_m)
      .Require(coverage_floor >= 0 && coverage_floor <= 1,
               "coverage_floor",
               "0 <= coverage_floor <= 1",
               coverage_floor)
      .Require(lr_factor > 0 && lr_factor < 1 && lr_patience >= 0 && lr_cooldown >= 0,
               "lr_factor, lr_patience, lr_cooldown",
               "0 < factor < 1, patience and cooldown >= 0",
               lr_factor,
               lr_patience,
               lr_cooldown)
      .Require(std::isfinite(lr_threshold) && lr_threshold >= 0,
               "lr_threshold",
               "finite, >= 0",
               lr_threshold)
      .Require(min_lr >= 0 && min_lr <= learning_rate,
               "min_lr, learning_rate",
               "0 <= min_lr <= learning_rate",
               min_lr,
               learning_rate)
      .Require(std::isfinite(weight_decay) && weight_decay >= 0,
               "weight_decay",
               "finite, >= 0",
               weight_decay)
      .Require(std::isfinite(grad_clip) && grad_clip > 0, "grad_clip", "finite, > 0", grad_clip)
      .Require(std::isfinite(focal_gamma) && focal_gamma >= 0,
               "focal_gamma",
               "finite, >= 0 (0: plain cross-entropy)",
               focal_gamma)
      .Require(std::isfinite(coverage_power) && coverage_power > 0,
               "coverage_power",
               "finite, > 0",
               coverage_power)
      .Require(early_stopping_patience >= 1,
               "early_stopping_patience",
               "early_stopping_patience >= 1",
               early_stopping_patience)
      .Require(train_scenes >= 0, "train_scenes", ">= 0 (0: every train scene)", train_scenes);
  return check.ok();
}

std::vector<size_t> TrainPositions(const store::StoreReader& reader, int train_scenes) {
  std::vector<size_t> positions = reader.Split("train");
  if (train_scenes == 0) return positions;
  std::set<std::string> scenes;
  for (const size_t position : positions) scenes.insert(reader.records()[position].scene_id);
  if (static_cast<size_t>(train_scenes) > scenes.size()) {
    throw ConfigError(reader.directory() + ": train_scenes = " + std::to_string(train_scenes) +
                      ", but the train split has " + std::to_string(scenes.size()) + " scenes");
  }
  std::vector<std::pair<std::string, std::string>> ranked;  // (subset hash, scene)
  for (const std::string& scene : scenes) ranked.emplace_back(Sha256Hex("subset|" + scene), scene);
  std::sort(ranked.begin(), ranked.end());
  std::set<std::string> kept;
  for (int i = 0; i < train_scenes; ++i) kept.insert(ranked[static_cast<size_t>(i)].second);
  positions.erase(
      std::remove_if(positions.begin(),
                     positions.end(),
                     [&](size_t p) { return kept.count(reader.records()[p].scene_id) == 0; }),
      positions.end());
  return positions;
}

VinModelOptions TrainedModelOptions(const TrainOptions& options) {
  VinModelOptions model = options.model;
  model.num_classes = options.num_classes;
  if (options.target == TrainTarget::kEntity) {
    model.entity_features = EntityFeatures::kCount;
    model.scene_channels = kNumSceneChannels + 1;
  }
  if (options.view_rays) model.view_ray_features = ViewRayFeatures::kCount;
  if (options.view_ray_map) model.view_ray_map_channels = ViewRayMap::kCount;
  for (int* width : {&model.field_dim,
                     &model.pose_hidden,
                     &model.pose_dim,
                     &model.grid_channels,
                     &model.grid_dim,
                     &model.head_hidden}) {
    *width *= options.model_width;
  }
  return model;
}

void RegisterTrainOptions(TrainOptions* o, ParameterSet* p) {
  p->AddEnum("target", &o->target, TrainTargetNames(), "scene RRI or entity RRI_e");
  p->Add("epochs", &o->epochs, "maximum number of epochs");
  p->Add("snippets_per_step",
         &o->snippets_per_step,
         "snippets per optimiser step (gradient accumulation)");
  p->Add("learning_rate", &o->learning_rate, "AdamW learning rate");
  p->Add("weight_decay", &o->weight_decay, "AdamW weight decay");
  p->Add("grad_clip", &o->grad_clip, "gradient norm clip");
  p->Add("num_classes", &o->num_classes, "ordinal bins K (quantiles of the train RRI)");
  p->Add("seed", &o->seed, "seed of initialisation and shuffling");
  p->Add("shuffle_candidates", &o->shuffle_candidates, "permute candidates within each snippet");
  p->Add("early_stopping_patience",
         &o->early_stopping_patience,
         "epochs without a better validation loss before stopping");
  p->Add("train_scenes",
         &o->train_scenes,
         "train on the first N train scenes only, nested by sha256('subset|' + id) (0: all)");
  p->AddEnum("loss", &o->loss, ThresholdLossNames(), "threshold loss");
  p->Add("focal_gamma", &o->focal_gamma, "focal loss exponent");
  p->Add("aux_weight",
         &o->aux_weight,
         "initial weight of the auxiliary Huber loss on the expected RRI (0: off)");
  p->Add("aux_decay", &o->aux_decay, "per-epoch decay of the auxiliary weight");
  p->Add("aux_min_weight", &o->aux_min_weight, "floor of the decayed auxiliary weight");
  p->Add("coverage_strength",
         &o->coverage_strength,
         "initial coverage-weight strength lambda_0 (0: off)");
  p->Add("coverage_anneal_epochs",
         &o->coverage_anneal_epochs,
         "epochs over which the strength falls to 0");
  p->Add("coverage_floor",
         &o->coverage_floor,
         "weight of a candidate with no voxel evidence at full strength");
  p->Add("coverage_power", &o->coverage_power, "exponent of the voxel evidence in the weight");
  p->Add("point_dropout",
         &o->point_dropout,
         "augmentation: fraction of semi-dense points dropped per example and epoch (0: off)");
  p->Add("point_noise_m",
         &o->point_noise_m,
         "augmentation: Gaussian noise on the kept points, m (0: off)");
  p->Add("lr_factor", &o->lr_factor, "ReduceLROnPlateau factor");
  p->Add("lr_patience", &o->lr_patience, "ReduceLROnPlateau patience, epochs");
  p->Add("lr_threshold", &o->lr_threshold, "ReduceLROnPlateau relative improvement threshold");
  p->Add("lr_cooldown", &o->lr_cooldown, "ReduceLROnPlateau cooldown, epochs");
  p->Add("min_lr", &o->min_lr, "smallest learning rate");
  p->Add("model.head_dropout", &o->model.head_dropout, "dropout of the scoring head");
  p->Add("model.view_rays",
         &o->view_rays,
         "the view-ray branch: per-candidate evidence of rays through the scene field in the head "
         "(docs/vin.md; off: the paper's v3 inputs)");
  p->Add("model.view_ray_map",
         &o->view_ray_map,
         "the view-ray map: the same rays as a per-candidate image, encoded by a small CNN into "
         "the head (docs/vin.md; off: the paper's v3 inputs)");
  p->Add("model.view_ray_grid", &o->model.view_ray_grid, "view-ray branch and map: rays per side");
  p->Add("model.width",
         &o->model_width,
         "width multiplier of the network's layers (1: the paper's 74,104 parameters)");
  p->Add(
      "model.trajectory_encoder",
      &o->model.trajectory_encoder,
      "trajectory context: the candidates attend to the snippet's rig poses (97,274 parameters)");
}

namespace {

// ReduceLROnPlateau (mode min, relative threshold), as PyTorch's.
class PlateauSchedule {
 public:
  explicit PlateauSchedule(const TrainOptions& options)
      : options_(options), lr_(options.learning_rate) {}
  // The learning rate for the next epoch after a validation loss.
  double Step(double loss) {
    if (loss < best_ * (1 - options_.lr_threshold)) {
      best_ = loss;
      bad_epochs_ = 0;
    } else {
      ++bad_epochs_;
    }
    if (cooldown_ > 0) {
      --cooldown_;
      bad_epochs_ = 0;
    }
    if (bad_epochs_ > options_.lr_patience) {
      lr_ = std::max(lr_ * options_.lr_factor, options_.min_lr);
      cooldown_ = options_.lr_cooldown;
      bad_epochs_ = 0;
    }
    return lr_;
  }

 private:
  const TrainOptions& options_;
  double lr_, best_ = INFINITY;
  int bad_epochs_ = 0, cooldown_ = 0;
};

VinExample ShuffledCandidates(VinExample e) {
  const torch::Tensor permutation = torch::randperm(e.labels.size(1));
  e.inputs.T_rig_cam = e.inputs.T_rig_cam.index_select(1, permutation);
  e.inputs.semidense_stats = e.inputs.semidense_stats.index_select(1, permutation);
  e.inputs.semidense_grid = e.inputs.semidense_grid.index_select(1, permutation);
  e.inputs.voxel_stats = e.inputs.voxel_stats.index_select(1, permutation);
  if (e.inputs.entity_features.defined())
    e.inputs.entity_features = e.inputs.entity_features.index_select(1, permutation);
  if (e.inputs.view_rays.defined())
    e.inputs.view_rays = e.inputs.view_rays.index_select(1, permutation);
  if (e.inputs.view_ray_map.defined())
    e.inputs.view_ray_map = e.inputs.view_ray_map.index_select(1, permutation);
  e.rri = e.rri.index_select(1, permutation);
  e.labels = e.labels.index_select(1, permutation);
  e.valid = e.valid.index_select(1, permutation);
  e.voxel_evidence = e.voxel_evidence.index_select(1, permutation);
  return e;
}

// The objective of one snippet over its valid candidates: the (coverage-weighted) threshold loss
// plus the weighted auxiliary Huber loss.
struct Objective {
  ThresholdLoss kind;
  torch::Tensor priors;  // P(y > k) of the train labels
  double focal_gamma = 2;

  struct Terms {
    torch::Tensor total, threshold, huber;
  };
  Terms operator()(const VinOutputs& out,
                   const VinExample& e,
                   MonotoneBinValues& bin_values,
                   double coverage_strength,
                   double aux_weight,
                   const TrainOptions& options) const {
    const torch::Tensor mask = e.valid.reshape({-1});
    const torch::Tensor logits = out.logits.reshape({-1, out.logits.size(-1)}).index({mask});
    const torch::Tensor per_sample = ThresholdLossPerSample(
        logits, e.labels.reshape({-1}).index({mask}), kind, priors, focal_gamma);
    Terms terms;
    if (coverage_strength > 0) {
      const torch::Tensor coverage = e.voxel_evidence.reshape({-1}).index({mask}).clamp(0, 1);
      const torch::Tensor base = options.coverage_floor + (1 - options.coverage_floor) *
                                                              coverage.pow(options.coverage_power);
      const torch::Tensor weights = 1 + coverage_strength * (base - 1);
      terms.threshold = (weights * per_sample).sum() / weights.sum().clamp_min(1e-12);
    } else {
      terms.threshold = per_sample.mean();
    }
    terms.total = terms.threshold;
    if (aux_weight > 0) {
      const torch::Tensor predicted = bin_values->ExpectedRri(
          out.probabilities.reshape({-1, out.probabilities.size(-1)}).index({mask}));
      terms.huber = torch::nn::functional::huber_loss(predicted, e.rri.reshape({-1}).index({mask}));
      terms.total = terms.total + aux_weight * terms.huber;
    }
    return terms;
  }
};

std::vector<double> ToVector(const torch::Tensor& t) {
  const torch::Tensor d = t.to(torch::kDouble).contiguous().reshape({-1});
  return std::vector<double>(d.data_ptr<double>(), d.data_ptr<double>() + d.numel());
}

void WriteFigures(const std::string& dir,
                  const std::vector<EpochMetrics>& history,
                  const std::vector<std::vector<double>>& confusion,
                  const std::vector<double>& label_counts,
                  const std::vector<float>& train_rri,
                  const oracle::RriBinner& bins) {
  std::filesystem::create_directories(dir);
  std::vector<double> epochs;
  std::vector<double> train_loss, val_loss, spearman, top3, relative;
  for (const EpochMetrics& m : history) {
    epochs.push_back(m.epoch);
    train_loss.push_back(m.train_loss);
    val_loss.push_back(m.val_loss);
    relative.push_back(m.val_coral_relative);
    spearman.push_back(m.val_spearman);
    top3.push_back(m.val_top3);
  }
  viz::SaveLineChart(dir + "/learning_curves.png",
                     epochs,
                     {{"train loss", train_loss}, {"val loss", val_loss}},
                     {{"val CORAL rel", relative}, {"val Spearman", spearman}, {"val top-3", top3}},
                     "VIN v3 training",
                     "epoch");
  viz::SaveMatrix(dir + "/confusion_matrix.png",
                  confusion,
                  "validation confusion (best epoch), rows: true bin, columns: CORAL-decoded bin",
                  "predicted bin",
                  "true bin");
  viz::SaveBarChart(
      dir + "/label_histogram.png", label_counts, "train labels per ordinal bin", "bin");
  // RRI is heavy-tailed (most candidates add little), so the histogram is over log10 RRI.
  constexpr double kSmallest = 1e-6;
  std::vector<float> log_rri;
  for (const float r : train_rri)
    log_rri.push_back(static_cast<float>(std::log10(std::max<double>(r, kSmallest))));
  std::vector<double> log_edges;
  for (const double e : bins.edges) log_edges.push_back(std::log10(std::max(e, kSmallest)));
  viz::SaveHistogramWithMarkers(dir + "/rri_distribution.png",
                                log_rri,
                                60,
                                log_edges,
                                "train oracle RRI with the bin edges (log10, RRI below 1e-6 at -6)",
                                "log10 RRI");
}

// Examples are read from the store when they are used, not held: the scene fields of a
// 300-scene store take several GB. The read of the next example overlaps the use of the current
// one (one at a time, so the reader is never used concurrently); the examples and their order are
// those of a pass over memory, so results do not change. With an augmentation seed, each example's
// points are perturbed (TrainOptions::point_dropout, point_noise_m) and its features recomputed.
class ExampleStream {
 public:
  // readers[ExampleRef::store]: the main store first, then the extra training stores.
  ExampleStream(std::vector<const store::StoreReader*> readers,
                const oracle::RriBinner& binner,
                const RunShape& shape,
                const TrainOptions& options)
      : readers_(std::move(readers)), binner_(binner), shape_(shape), options_(options) {}

  void ForEach(const std::vector<ExampleRef>& refs,
               const std::function<void(size_t, const VinExample&)>& use,
               std::optional<uint64_t> augmentation_seed = std::nullopt) const {
    if (refs.empty()) return;
    VinExample current = Load(refs[0], augmentation_seed);
    for (size_t i = 0; i < refs.size(); ++i) {
      std::future<VinExample> next;
      if (i + 1 < refs.size()) {
        next = std::async(std::launch::async, [this, ref = refs[i + 1], augmentation_seed] {
          return Load(ref, augmentation_seed);
        });
      }
      use(i, current);
      if (next.valid()) current = next.get();
    }
  }

 private:
  VinExample Load(const ExampleRef& ref, std::optional<uint64_t> augmentation_seed) const {
    const store::StoreReader& reader = *readers_.at(ref.store);
    const store::LoadedSample sample = reader.Load(ref.position);
    if (!augmentation_seed)
      return LoadExample(reader, sample, binner_, shape_, nullptr, ref.entity);
    // The main store's seeds are those of a run without extra stores.
    uint64_t seed = DeriveSeed(*augmentation_seed, ref.position);
    if (ref.store > 0) seed = DeriveSeed(seed, ref.store);
    const PointAugmentation augmentation{options_.point_dropout, options_.point_noise_m, seed};
    return LoadExample(reader, sample, binner_, shape_, &augmentation, ref.entity);
  }
  const std::vector<const store::StoreReader*> readers_;
  const oracle::RriBinner& binner_;
  const RunShape& shape_;
  const TrainOptions& options_;
};

// Class priors P(y > k) of the train labels: the CORAL bias starts at their logits, and the
// balanced and focal losses weight thresholds by them. Also the label counts and RRI values, for
// the figures.
struct TrainLabels {
  std::vector<double> counts;  // per ordinal bin
  std::vector<float> rri;
  std::vector<float> priors;  // P(y > k), k = 0..K-2
};

TrainLabels SummariseTrainLabels(const ExampleStream& examples,
                                 const std::vector<ExampleRef>& train,
                                 int num_classes) {
  TrainLabels labels;
  labels.counts.assign(num_classes, 0.0);
  examples.ForEach(train, [&](size_t, const VinExample& e) {
    for (const double y : ToVector(e.labels.masked_select(e.valid)))
      labels.counts[static_cast<size_t>(y)] += 1;
    for (const double r : ToVector(e.rri.masked_select(e.valid)))
      labels.rri.push_back(static_cast<float>(r));
  });
  const double total =
      std::max(1.0, std::accumulate(labels.counts.begin(), labels.counts.end(), 0.0));
  for (int k = 0; k + 1 < num_classes; ++k) {
    const double above = std::accumulate(labels.counts.begin() + k + 1, labels.counts.end(), 0.0);
    labels.priors.push_back(static_cast<float>(std::clamp(above / total, 1e-4, 1 - 1e-4)));
  }
  return labels;
}

void StartCoralBiasAtPriors(VinModel& model, const std::vector<float>& priors) {
  torch::NoGradGuard no_grad;
  for (const auto& named : model->named_parameters()) {
    if (named.key() != "coral_bias") continue;
    for (size_t k = 0; k < priors.size(); ++k)
      named.value()[k] = std::log(priors[k] / (1 - priors[k]));
  }
}

// Bins and configuration are written before the first epoch, so that the best model so far is a
// loadable run even if training is interrupted.
void WriteRunConfig(const std::string& out_dir,
                    const store::StoreReader& reader,
                    const oracle::RriBinner& binner,
                    const RunShape& shape,
                    int64_t num_parameters,
                    size_t train_snippets,
                    const std::vector<const store::StoreReader*>& extra_train,
                    const TrainOptions& options) {
  std::filesystem::create_directories(out_dir);
  WriteFileAtomically(out_dir + "/bins.json",
                      dataset::BinsJsonWithProvenance(binner, reader, train_snippets, extra_train));
  ParameterSet parameters;
  TrainOptions recorded = options;
  RegisterTrainOptions(&recorded, &parameters);
  nlohmann::json config{
      {"shape", nlohmann::json::parse(shape.ToJson())},
      {"validated_on", reader.Split("val").empty() ? "train (no val split)" : "val"},
      {"parameters", num_parameters},
      {"train_snippets", train_snippets},
      {"store", reader.directory()}};
  for (const store::StoreReader* extra : extra_train)
    config["extra_train_stores"].push_back(extra->directory());
  for (const auto& [key, value] : parameters.Values()) config["train"][key] = value;
  WriteFileAtomically(out_dir + "/config.json", config.dump(2) + "\n");
}

// What every epoch works on: the model, its optimiser and objective, and where examples come from.
struct Trainee {
  const TrainOptions& options;
  const ExampleStream& examples;
  VinModel& model;
  MonotoneBinValues& bin_values;
  const Objective& objective;
  const std::vector<torch::Tensor>& parameters;  // model and bin values, as the optimiser has them
  torch::optim::AdamW& optimizer;
};

// The epoch's learning rate and annealed loss weights.
EpochMetrics StartEpoch(int epoch, double learning_rate, const TrainOptions& options) {
  EpochMetrics m;
  m.epoch = epoch;
  m.learning_rate = learning_rate;
  m.coverage_strength =
      options.coverage_strength *
      std::max(0.0, 1.0 - static_cast<double>(epoch - 1) / options.coverage_anneal_epochs);
  m.aux_weight = options.aux_weight > 0
                     ? std::max(options.aux_weight * std::pow(options.aux_decay, epoch - 1),
                                options.aux_min_weight)
                     : 0.0;
  return m;
}

// One pass over the train split in `order`, stepping the optimiser every snippets_per_step
// snippets; fills the train metrics of m.
void TrainOneEpoch(const Trainee& t,
                   const std::vector<ExampleRef>& order,
                   std::optional<uint64_t> augmentation_seed,
                   const std::function<void(int done, double running_loss)>& on_snippet,
                   EpochMetrics* m) {
  const TrainOptions& options = t.options;
  for (auto& group : t.optimizer.param_groups())
    static_cast<torch::optim::AdamWOptions&>(group.options()).lr(m->learning_rate);
  t.model->train();
  t.optimizer.zero_grad();
  double loss_sum = 0, norm_sum = 0;
  int steps = 0;
  std::vector<double> scores, rris;
  t.examples.ForEach(
      order,
      [&](size_t i, const VinExample& loaded) {
        const VinExample e = options.shuffle_candidates ? ShuffledCandidates(loaded) : loaded;
        const VinOutputs out = t.model->forward(e.inputs);
        const torch::Tensor loss =
            t.objective(out, e, t.bin_values, m->coverage_strength, m->aux_weight, options).total;
        (loss / options.snippets_per_step).backward();
        loss_sum += loss.item<double>();
        for (const double s : ToVector(out.expected_normalized.detach().masked_select(e.valid)))
          scores.push_back(s);
        for (const double r : ToVector(e.rri.masked_select(e.valid))) rris.push_back(r);
        if ((i + 1) % options.snippets_per_step == 0 || i + 1 == order.size()) {
          norm_sum += torch::nn::utils::clip_grad_norm_(t.parameters, options.grad_clip);
          t.optimizer.step();
          t.optimizer.zero_grad();
          ++steps;
        }
        on_snippet(static_cast<int>(i + 1), loss_sum / (i + 1));
      },
      augmentation_seed);
  m->train_loss = loss_sum / order.size();
  m->train_spearman = Spearman(scores, rris);
  m->grad_norm = norm_sum / std::max(steps, 1);
}

// The validation predictions the confusion matrix of the best epoch is made from.
struct ValidationPredictions {
  std::vector<float> logits;  // (valid candidates, K-1), row-major
  std::vector<int> labels;
};

// Fills the validation metrics of m.
ValidationPredictions Validate(const Trainee& t,
                               const std::vector<ExampleRef>& val,
                               EpochMetrics* m) {
  const int K = t.options.num_classes;
  const Objective& objective = t.objective;
  t.model->eval();
  torch::NoGradGuard no_grad;
  std::vector<double> scores, rris;
  std::vector<float> probabilities;
  ValidationPredictions predictions;
  double candidates = 0, valid = 0;
  t.examples.ForEach(val, [&](size_t, const VinExample& e) {
    const VinOutputs out = t.model->forward(e.inputs);
    const Objective::Terms terms = objective(out, e, t.bin_values, 0.0, m->aux_weight, t.options);
    m->val_loss += terms.total.item<double>();
    if (terms.huber.defined()) m->val_aux_huber += terms.huber.item<double>();
    const torch::Tensor mask = e.valid.reshape({-1});
    const torch::Tensor l = out.logits.reshape({-1, K - 1}).index({mask}).contiguous();
    const torch::Tensor y = e.labels.reshape({-1}).index({mask});
    m->val_coral += ThresholdLossPerSample(l, y, ThresholdLoss::kCoral).mean().item<double>();
    m->val_balanced_bce +=
        ThresholdLossPerSample(l, y, ThresholdLoss::kBalancedBce, objective.priors)
            .mean()
            .item<double>();
    m->val_focal +=
        ThresholdLossPerSample(l, y, ThresholdLoss::kFocal, objective.priors, t.options.focal_gamma)
            .mean()
            .item<double>();
    for (const double s : ToVector(out.expected_normalized.masked_select(e.valid)))
      scores.push_back(s);
    for (const double r : ToVector(e.rri.masked_select(e.valid))) rris.push_back(r);
    const torch::Tensor p = out.probabilities.reshape({-1, K}).index({mask}).contiguous();
    probabilities.insert(probabilities.end(), p.data_ptr<float>(), p.data_ptr<float>() + p.numel());
    predictions.logits.insert(
        predictions.logits.end(), l.data_ptr<float>(), l.data_ptr<float>() + l.numel());
    for (const double v : ToVector(y)) predictions.labels.push_back(static_cast<int>(v));
    candidates += static_cast<double>(e.valid.numel());
    valid += e.valid.sum().item<double>();
    m->val_voxel_evidence_mean += e.voxel_evidence.masked_select(e.valid).sum().item<double>();
    m->val_semidense_visibility_mean +=
        e.inputs.semidense_stats.select(-1, ProjectionStats::kVisibility)
            .masked_select(e.valid)
            .sum()
            .item<double>();
  });
  const double snippets = static_cast<double>(val.size());
  m->val_loss /= snippets;
  m->val_aux_huber /= snippets;
  m->val_coral /= snippets;
  m->val_balanced_bce /= snippets;
  m->val_focal /= snippets;
  m->val_coral_relative = m->val_coral / ((K - 1) * std::log(2.0));
  m->val_spearman = Spearman(scores, rris);
  m->val_top3 = TopKAccuracy(probabilities, predictions.labels, K, 3);
  m->val_monotonicity_violations = MonotonicityViolationRate(predictions.logits, K - 1);
  m->val_candidate_valid_fraction = valid / std::max(candidates, 1.0);
  m->val_voxel_evidence_mean /= std::max(valid, 1.0);
  m->val_semidense_visibility_mean /= std::max(valid, 1.0);
  return predictions;
}

std::string MetricsLine(const EpochMetrics& m) {
  return nlohmann::json{{"epoch", m.epoch},
                        {"learning_rate", m.learning_rate},
                        {"coverage_strength", m.coverage_strength},
                        {"aux_weight", m.aux_weight},
                        {"seconds", m.seconds},
                        {"seconds_per_1000_snippets", m.seconds_per_1000_snippets},
                        {"train_loss", m.train_loss},
                        {"train_spearman", m.train_spearman},
                        {"grad_norm", m.grad_norm},
                        {"val_loss", m.val_loss},
                        {"val_coral", m.val_coral},
                        {"val_coral_relative", m.val_coral_relative},
                        {"val_balanced_bce", m.val_balanced_bce},
                        {"val_focal", m.val_focal},
                        {"val_aux_huber", m.val_aux_huber},
                        {"val_spearman", m.val_spearman},
                        {"val_top3", m.val_top3},
                        {"val_monotonicity_violations", m.val_monotonicity_violations},
                        {"val_candidate_valid_fraction", m.val_candidate_valid_fraction},
                        {"val_voxel_evidence_mean", m.val_voxel_evidence_mean},
                        {"val_semidense_visibility_mean", m.val_semidense_visibility_mean}}
             .dump() +
         "\n";
}

// Rows: true bin; columns: the class CORAL decodes (thresholds passed), as the paper's eq. 50.
std::vector<std::vector<double>> ConfusionMatrix(const ValidationPredictions& predictions, int K) {
  std::vector<std::vector<double>> confusion(K, std::vector<double>(K, 0.0));
  const std::vector<int> decoded = CoralDecodedClasses(predictions.logits, K - 1);
  for (size_t i = 0; i < predictions.labels.size(); ++i)
    confusion[predictions.labels[i]][decoded[i]] += 1;
  return confusion;
}

// An extra store that is the main store or another extra one would count its samples twice; a
// scene of the main store's val or test split would leak its labels into what the run is chosen
// and reported on.
void CheckExtraTrainStores(const store::StoreReader& reader,
                           const std::vector<const store::StoreReader*>& extra_train) {
  std::set<std::filesystem::path> directories{
      std::filesystem::weakly_canonical(reader.directory())};
  std::set<std::string> held_out;
  for (const store::IndexRecord& record : reader.records()) {
    if (record.split != "train") held_out.insert(record.scene_id);
  }
  for (const store::StoreReader* extra : extra_train) {
    if (!directories.insert(std::filesystem::weakly_canonical(extra->directory())).second) {
      throw ConfigError(extra->directory() +
                        ": given twice (as the store or an extra training store)");
    }
    for (const store::IndexRecord& record : extra->records()) {
      if (held_out.count(record.scene_id) == 0) continue;
      throw ConfigError(extra->directory() + ": sample " + record.key + " is of scene " +
                        record.scene_id + ", which " + reader.directory() +
                        " holds out for validation or test; an extra training store must hold "
                        "other scenes");
    }
  }
}

// Atomic writes, so that an interrupted run never leaves a half-written model.
void SaveCheckpoint(const std::string& out_dir, VinModel& model, MonotoneBinValues& bin_values) {
  std::ostringstream model_bytes, bin_value_bytes;
  torch::save(model, model_bytes);
  torch::save(bin_values, bin_value_bytes);
  WriteFileAtomically(out_dir + "/model.pt", model_bytes.str());
  WriteFileAtomically(out_dir + "/bin_values.pt", bin_value_bytes.str());
}

}  // namespace

std::vector<EpochMetrics> Train(const store::StoreReader& reader,
                                const TrainOptions& options,
                                const std::string& out_dir,
                                const TrainCallbacks& callbacks,
                                const std::vector<const store::StoreReader*>& extra_train) {
  std::string error;
  if (!options.Check(&error)) throw ConfigError(error);
  CheckExtraTrainStores(reader, extra_train);
  torch::manual_seed(options.seed);
  Rng shuffle_rng(options.seed);
  const bool entity = options.target == TrainTarget::kEntity;
  std::vector<const store::StoreReader*> readers{&reader};
  readers.insert(readers.end(), extra_train.begin(), extra_train.end());
  std::vector<std::vector<size_t>> train_positions{TrainPositions(reader, options.train_scenes)};
  for (const store::StoreReader* extra : extra_train) {
    std::vector<size_t> every(extra->records().size());
    std::iota(every.begin(), every.end(), size_t{0});
    train_positions.push_back(std::move(every));
  }
  std::vector<size_t> val_positions = reader.Split("val");
  if (train_positions.front().empty())
    throw ConfigError(reader.directory() + ": the train split is empty");
  // Tiny stores: validate on train, and say so in config.json.
  if (val_positions.empty()) val_positions = train_positions.front();
  std::vector<double> seen_rri;  // an entity model's bins are fitted on these (docs/entities.md)
  std::vector<ExampleRef> train;
  size_t train_snippets = 0;
  for (size_t r = 0; r < readers.size(); ++r) {
    for (ExampleRef ref : ExampleRefs(*readers[r], train_positions[r], options.target, &seen_rri)) {
      ref.store = r;
      train.push_back(ref);
    }
    train_snippets += train_positions[r].size();
  }
  const std::vector<ExampleRef> val = ExampleRefs(reader, val_positions, options.target);
  if (entity && seen_rri.empty()) {
    throw ConfigError(reader.directory() +
                      ": the train split has no entity label whose candidates see the entity "
                      "(label with --store-blocks vin_features entities and entities.* set)");
  }
  const oracle::RriBinner binner =
      entity ? oracle::RriBinner::Fit(seen_rri, options.num_classes)
             : dataset::FitBins(readers, train_positions, options.num_classes);
  if (val.empty()) throw ConfigError(reader.directory() + ": no validation example");
  const int K = options.num_classes;
  const VinModelOptions model_options = TrainedModelOptions(options);
  VinModel model(model_options);
  const RunShape shape = StoreRunShape(reader, train_positions.front().front(), model_options);
  MonotoneBinValues bin_values(
      std::vector<double>(binner.bin_means.begin(), binner.bin_means.end()));
  const ExampleStream examples(readers, binner, shape, options);
  const bool augment = options.point_dropout > 0 || options.point_noise_m > 0;

  const TrainLabels train_labels = SummariseTrainLabels(examples, train, K);
  StartCoralBiasAtPriors(model, train_labels.priors);
  const Objective objective{options.loss, torch::tensor(train_labels.priors), options.focal_gamma};
  std::vector<torch::Tensor> parameters = model->parameters();
  for (const torch::Tensor& p : bin_values->parameters()) parameters.push_back(p);
  torch::optim::AdamW optimizer(
      parameters,
      torch::optim::AdamWOptions(options.learning_rate).weight_decay(options.weight_decay));
  const Trainee trainee{options, examples, model, bin_values, objective, parameters, optimizer};
  PlateauSchedule schedule(options);
  WriteRunConfig(
      out_dir, reader, binner, shape, model->NumParameters(), train_snippets, extra_train, options);

  std::vector<EpochMetrics> history;
  std::vector<std::vector<double>> best_confusion(K, std::vector<double>(K, 0.0));
  double best_val = INFINITY, learning_rate = options.learning_rate;
  int since_best = 0;
  std::string metrics_lines;
  const auto start = std::chrono::steady_clock::now();
  const double work_per_epoch = static_cast<double>(train.size() + val.size());
  for (int epoch = 1; epoch <= options.epochs; ++epoch) {
    const auto epoch_start = std::chrono::steady_clock::now();
    EpochMetrics m = StartEpoch(epoch, learning_rate, options);
    std::vector<ExampleRef> order = train;
    shuffle_rng.Shuffle(&order);
    const std::optional<uint64_t> augmentation =
        augment ? std::optional<uint64_t>(DeriveSeed(options.seed ^ 0xA0637ull, epoch))
                : std::nullopt;
    TrainOneEpoch(
        trainee,
        order,
        augmentation,
        [&](int done_in_epoch, double running_loss) {
          if (!callbacks.on_progress) return;
          const double elapsed =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          const double done = (epoch - 1) * work_per_epoch + done_in_epoch;
          callbacks.on_progress({epoch,
                                 options.epochs,
                                 done_in_epoch,
                                 static_cast<int>(order.size()),
                                 running_loss,
                                 elapsed / done * (options.epochs * work_per_epoch - done)});
        },
        &m);
    const ValidationPredictions predictions = Validate(trainee, val, &m);
    m.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - epoch_start).count();
    m.seconds_per_1000_snippets = m.seconds * 1000.0 / std::max(work_per_epoch, 1.0);
    history.push_back(m);
    metrics_lines += MetricsLine(m);
    WriteFileAtomically(out_dir + "/metrics.jsonl", metrics_lines);
    if (callbacks.on_epoch) callbacks.on_epoch(m);
    learning_rate = schedule.Step(m.val_loss);
    if (m.val_loss < best_val - 1e-9) {
      best_val = m.val_loss;
      since_best = 0;
      best_confusion = ConfusionMatrix(predictions, K);
      SaveCheckpoint(out_dir, model, bin_values);
    } else if (++since_best >= options.early_stopping_patience) {
      break;
    }
  }
  WriteFigures(
      out_dir + "/figures", history, best_confusion, train_labels.counts, train_labels.rri, binner);
  return history;
}

}  // namespace nbv::vin
