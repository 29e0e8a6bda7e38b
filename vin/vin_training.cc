// SPDX-License-Identifier: Apache-2.0
#include "vin/vin_training.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "store/store_info.h"
#include "util/atomic_file.h"
#include "vin/metrics.h"

namespace nbv::vin {
namespace {

constexpr double kHalfExtent = 2.0;  // the vin_features defaults (FeatureOptions)
constexpr int kPoolGrid = 5;

torch::Tensor FromNpy(const NpyArray& array) {
  std::vector<int64_t> shape(array.shape.begin(), array.shape.end());
  const auto dtype = array.descriptor == "<f4" ? torch::kFloat : array.descriptor == "<f8" ? torch::kDouble
                     : array.descriptor == "<i4" ? torch::kInt : array.descriptor == "|u1" ? torch::kUInt8 : torch::kLong;
  torch::Tensor tensor = torch::empty(shape, torch::TensorOptions().dtype(dtype));
  std::memcpy(tensor.data_ptr(), array.data.data(), array.data.size());
  return tensor;
}

}  // namespace

VinInputs MakeInputs(const SnippetFeatures& features, const geometry::Rigid3d& T_world_reference,
                     const std::vector<geometry::Rigid3d>& T_world_cams) {
  const geometry::Rigid3d T_reference_world = T_world_reference.Inverse();
  const int64_t count = static_cast<int64_t>(T_world_cams.size());
  std::vector<float> poses;
  for (const geometry::Rigid3d& T_world_cam : T_world_cams) {
    const Eigen::Matrix4d m = (T_reference_world * T_world_cam).ToMatrix();
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) poses.push_back(static_cast<float>(m(r, c)));
    }
  }
  // Pooled voxel centres in the reference frame, normalised by the half extent.
  const SceneField& field = features.field;
  const double cell = 2.0 * field.half_extent_m / kPoolGrid;
  std::vector<float> positions;
  for (int z = 0; z < kPoolGrid; ++z) {
    for (int y = 0; y < kPoolGrid; ++y) {
      for (int x = 0; x < kPoolGrid; ++x) {
        const Eigen::Vector3d centre(-field.half_extent_m + (x + 0.5) * cell, (y + 0.5) * cell,
                                     -field.half_extent_m + (z + 0.5) * cell);
        const Eigen::Vector3d p = T_reference_world * (field.T_world_voxel * centre) / field.half_extent_m;
        positions.insert(positions.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
      }
    }
  }
  std::vector<float> stats, voxel_stats;
  for (int64_t c = 0; c < count; ++c) {
    stats.insert(stats.end(), features.semidense_stats[c].begin(), features.semidense_stats[c].end());
    voxel_stats.insert(voxel_stats.end(), features.voxel_stats[c].begin(), features.voxel_stats[c].end());
  }
  const int64_t v = field.size, g = static_cast<int64_t>(std::lround(std::sqrt(features.semidense_grids.size() / std::max<int64_t>(1, 3 * count))));
  VinInputs in;
  in.T_rig_cam = torch::tensor(poses).reshape({1, count, 4, 4});
  in.token_positions = torch::tensor(positions).reshape({1, -1, 3});
  in.scene_field = torch::tensor(field.channels).reshape({1, kNumSceneChannels, v, v, v});
  in.semidense_stats = torch::tensor(stats).reshape({1, count, 5});
  in.semidense_grid = torch::tensor(features.semidense_grids).reshape({1, count, 3, g, g});
  in.voxel_stats = torch::tensor(voxel_stats).reshape({1, count, 5});
  return in;
}

namespace {

geometry::Rigid3d PoseFrom34(const double* m) {
  Eigen::Matrix4d matrix = Eigen::Matrix4d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) matrix(r, c) = m[4 * r + c];
  }
  return geometry::Rigid3d::FromMatrix(matrix);
}

template <typename T>
std::vector<T> Values(const NpyArray& array) {
  std::vector<T> values(static_cast<size_t>(array.num_elements()));
  std::memcpy(values.data(), array.data.data(), values.size() * sizeof(T));
  return values;
}

}  // namespace

VinExample LoadExample(const store::StoreReader& reader, const store::LoadedSample& sample, const oracle::RriBinner& binner) {
  if (std::find(reader.blocks().begin(), reader.blocks().end(), "vin_features") == reader.blocks().end()) {
    throw std::runtime_error(reader.directory() +
                             " has no vin_features block: rebuild it with nbv_label --store-blocks vin_features");
  }
  // The stored block is a SnippetFeatures; rebuild it and share MakeInputs with vin_scorer.
  SnippetFeatures features;
  const NpyArray field = sample.Array("vin_scene_field");
  features.field.size = static_cast<int>(field.shape.at(1));
  features.field.half_extent_m = kHalfExtent;
  features.field.channels = Values<float>(field);
  features.field.T_world_voxel = PoseFrom34(Values<double>(sample.Array("vin_T_world_voxel")).data());
  const std::vector<float> stats = Values<float>(sample.Array("vin_semidense_stats"));
  const std::vector<float> voxel_stats = Values<float>(sample.Array("vin_voxel_stats"));
  for (size_t c = 0; c + 4 < stats.size(); c += 5) {
    features.semidense_stats.push_back({stats[c], stats[c + 1], stats[c + 2], stats[c + 3], stats[c + 4]});
    features.voxel_stats.push_back(
        {voxel_stats[c], voxel_stats[c + 1], voxel_stats[c + 2], voxel_stats[c + 3], voxel_stats[c + 4]});
  }
  features.semidense_grids = Values<float>(sample.Array("vin_semidense_grid"));
  features.voxel_valid = Values<float>(sample.Array("vin_voxel_valid"));
  const std::vector<double> cams = Values<double>(sample.Array("candidates_T_world_cam"));
  std::vector<geometry::Rigid3d> T_world_cams;
  for (size_t c = 0; c + 11 < cams.size(); c += 12) T_world_cams.push_back(PoseFrom34(cams.data() + c));
  VinExample example;
  example.inputs = MakeInputs(features, PoseFrom34(Values<double>(sample.Array("T_world_reference")).data()), T_world_cams);
  const torch::Tensor rri = FromNpy(sample.Array("rri"));
  example.rri = rri.to(torch::kFloat).unsqueeze(0);
  std::vector<int64_t> labels;
  for (int64_t c = 0; c < rri.size(0); ++c) labels.push_back(binner.Label(rri[c].item<double>()));
  example.labels = torch::tensor(labels, torch::kLong).unsqueeze(0);
  example.valid = FromNpy(sample.Array("candidates_valid")).to(torch::kBool).unsqueeze(0) & torch::isfinite(example.rri);
  return example;
}

std::vector<EpochMetrics> Train(const store::StoreReader& reader, const TrainOptions& options, const std::string& out_dir,
                                const std::function<void(const EpochMetrics&)>& on_epoch) {
  torch::manual_seed(options.seed);
  std::mt19937_64 shuffle_rng(options.seed);
  std::vector<size_t> train = reader.Split("train"), val = reader.Split("val");
  if (train.empty()) throw std::runtime_error(reader.directory() + ": the train split is empty");
  if (val.empty()) val = train;  // tiny stores: validate on train, and say so in config.json
  const oracle::RriBinner binner = store::FitBinsOnTrain(reader, options.num_classes);
  VinModelOptions model_options = options.model;
  model_options.num_classes = options.num_classes;
  VinModel model(model_options);
  // CORAL bias initialised to the prior logits logit(P(y > k)) of the train labels.
  std::vector<VinExample> train_examples, val_examples;
  for (const size_t p : train) train_examples.push_back(LoadExample(reader, reader.Load(p), binner));
  for (const size_t p : val) val_examples.push_back(LoadExample(reader, reader.Load(p), binner));
  {
    std::vector<double> above(options.num_classes - 1, 0.0);
    double total = 0;
    for (const VinExample& e : train_examples) {
      const torch::Tensor labels = e.labels.masked_select(e.valid);
      total += labels.numel();
      for (int k = 0; k + 1 < options.num_classes; ++k) above[k] += (labels > k).sum().item<double>();
    }
    torch::NoGradGuard no_grad;
    for (const auto& named : model->named_parameters()) {
      if (named.key() != "coral_bias") continue;
      for (int k = 0; k + 1 < options.num_classes; ++k) {
        const double p = std::clamp(above[k] / std::max(total, 1.0), 1e-4, 1 - 1e-4);
        named.value()[k] = std::log(p / (1 - p));
      }
    }
  }
  torch::optim::AdamW optimizer(model->parameters(),
                                torch::optim::AdamWOptions(options.learning_rate).weight_decay(options.weight_decay));
  auto masked_loss = [](const VinOutputs& out, const VinExample& e) {
    const torch::Tensor mask = e.valid.reshape({-1});
    return CoralLoss(out.logits.reshape({-1, out.logits.size(-1)}).index({mask}), e.labels.reshape({-1}).index({mask}));
  };
  std::vector<EpochMetrics> history;
  double best_val = INFINITY;
  int since_best = 0;
  std::filesystem::create_directories(out_dir);
  std::string metrics_lines;
  for (int epoch = 1; epoch <= options.epochs; ++epoch) {
    EpochMetrics metrics;
    metrics.epoch = epoch;
    model->train();
    std::vector<size_t> order(train_examples.size());
    std::iota(order.begin(), order.end(), size_t{0});
    std::shuffle(order.begin(), order.end(), shuffle_rng);
    optimizer.zero_grad();
    double loss_sum = 0, norm_sum = 0;
    int steps = 0;
    for (size_t i = 0; i < order.size(); ++i) {
      VinExample e = train_examples[order[i]];
      if (options.shuffle_candidates) {
        const torch::Tensor permutation = torch::randperm(e.labels.size(1));
        e.inputs.T_rig_cam = e.inputs.T_rig_cam.index_select(1, permutation);
        e.inputs.semidense_stats = e.inputs.semidense_stats.index_select(1, permutation);
        e.inputs.semidense_grid = e.inputs.semidense_grid.index_select(1, permutation);
        e.inputs.voxel_stats = e.inputs.voxel_stats.index_select(1, permutation);
        e.labels = e.labels.index_select(1, permutation);
        e.valid = e.valid.index_select(1, permutation);
      }
      const torch::Tensor loss = masked_loss(model->forward(e.inputs), e) / options.snippets_per_step;
      loss.backward();
      loss_sum += loss.item<double>() * options.snippets_per_step;
      if ((i + 1) % options.snippets_per_step == 0 || i + 1 == order.size()) {
        norm_sum += torch::nn::utils::clip_grad_norm_(model->parameters(), options.grad_clip);
        optimizer.step();
        optimizer.zero_grad();
        ++steps;
      }
    }
    metrics.train_loss = loss_sum / order.size();
    metrics.grad_norm = norm_sum / std::max(steps, 1);
    model->eval();
    torch::NoGradGuard no_grad;
    std::vector<double> scores, rris;
    std::vector<float> probabilities, logits;
    std::vector<int> labels;
    double val_loss = 0;
    for (const VinExample& e : val_examples) {
      const VinOutputs out = model->forward(e.inputs);
      val_loss += masked_loss(out, e).item<double>();
      const torch::Tensor mask = e.valid.reshape({-1});
      const torch::Tensor s = out.expected_normalized.reshape({-1}).index({mask}), r = e.rri.reshape({-1}).index({mask});
      for (int64_t c = 0; c < s.numel(); ++c) {
        scores.push_back(s[c].item<double>());
        rris.push_back(r[c].item<double>());
      }
      const torch::Tensor p = out.probabilities.reshape({-1, options.num_classes}).index({mask}).contiguous();
      probabilities.insert(probabilities.end(), p.data_ptr<float>(), p.data_ptr<float>() + p.numel());
      const torch::Tensor l = out.logits.reshape({-1, options.num_classes - 1}).index({mask}).contiguous();
      logits.insert(logits.end(), l.data_ptr<float>(), l.data_ptr<float>() + l.numel());
      const torch::Tensor y = e.labels.reshape({-1}).index({mask});
      for (int64_t c = 0; c < y.numel(); ++c) labels.push_back(static_cast<int>(y[c].item<int64_t>()));
    }
    metrics.val_loss = val_loss / val_examples.size();
    metrics.val_coral_relative = metrics.val_loss / ((options.num_classes - 1) * std::log(2.0));
    metrics.val_spearman = Spearman(scores, rris);
    metrics.val_top3 = TopKAccuracy(probabilities, labels, options.num_classes, 3);
    metrics.val_monotonicity_violations = MonotonicityViolationRate(logits, options.num_classes - 1);
    history.push_back(metrics);
    metrics_lines += nlohmann::json{{"epoch", metrics.epoch}, {"train_loss", metrics.train_loss}, {"val_loss", metrics.val_loss},
                                    {"val_coral_relative", metrics.val_coral_relative}, {"val_spearman", metrics.val_spearman},
                                    {"val_top3", metrics.val_top3},
                                    {"val_monotonicity_violations", metrics.val_monotonicity_violations},
                                    {"grad_norm", metrics.grad_norm}}
                         .dump() +
                     "\n";
    if (on_epoch) on_epoch(metrics);
    if (metrics.val_loss < best_val - 1e-9) {
      best_val = metrics.val_loss;
      since_best = 0;
      torch::save(model, out_dir + "/model.pt");
    } else if (++since_best >= options.early_stopping_patience) {
      break;
    }
  }
  WriteFileAtomically(out_dir + "/metrics.jsonl", metrics_lines);
  WriteFileAtomically(out_dir + "/bins.json", store::BinsJsonWithProvenance(binner, reader));
  WriteFileAtomically(out_dir + "/config.json",
                      nlohmann::json{{"epochs", options.epochs}, {"learning_rate", options.learning_rate},
                                     {"weight_decay", options.weight_decay}, {"grad_clip", options.grad_clip},
                                     {"num_classes", options.num_classes}, {"seed", options.seed},
                                     {"snippets_per_step", options.snippets_per_step},
                                     {"validated_on", reader.Split("val").empty() ? "train (no val split)" : "val"},
                                     {"parameters", model->NumParameters()}}
                              .dump(2) +
                          "\n");
  return history;
}

TrainedRun LoadTrainedRun(const std::string& run_dir) {
  TrainedRun run;
  run.bins = oracle::RriBinner::FromJson(ReadFile(run_dir + "/bins.json"), run_dir + "/bins.json");
  const nlohmann::json config = nlohmann::json::parse(ReadFile(run_dir + "/config.json"));
  if (config.value("num_classes", -1) != run.bins.num_classes) {
    throw std::runtime_error(run_dir + "/config.json: num_classes " + config.value("num_classes", nlohmann::json(-1)).dump() +
                             " does not match the " + std::to_string(run.bins.num_classes) + " classes of bins.json");
  }
  VinModelOptions options;
  options.num_classes = run.bins.num_classes;
  run.model = VinModel(options);
  try {
    torch::load(run.model, run_dir + "/model.pt");
  } catch (const std::exception& error) {
    throw std::runtime_error(run_dir + "/model.pt: cannot load a VIN v3 model with " + std::to_string(run.bins.num_classes) +
                             " classes: " + error.what());
  }
  run.model->eval();
  return run;
}

}  // namespace nbv::vin
