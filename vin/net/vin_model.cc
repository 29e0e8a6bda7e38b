// SPDX-License-Identifier: Apache-2.0
#include "vin/net/vin_model.h"

#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "util/allocator.h"
#include "util/errors.h"
#include "util/hash.h"
#include "util/options_check.h"

namespace nbv::vin {
namespace {

namespace F = torch::nn::functional;

// Learnable Fourier features: [cos(x W^T), sin(x W^T)] / sqrt(2 F) for W of F x D.
torch::Tensor FourierFeatures(const torch::Tensor& x, const torch::Tensor& frequencies) {
  const torch::Tensor projected = torch::matmul(x, frequencies.t());
  return torch::cat({torch::cos(projected), torch::sin(projected)}, -1) /
         std::sqrt(2.0 * frequencies.size(0));
}

// A scene field's voxels as indices into its distinct channel vectors: a computed field has at
// most a few hundred (each channel takes a handful of values), whatever its size.
struct DistinctVoxels {
  std::vector<uint16_t> id;    // [N] row of each voxel
  std::vector<float> rows;     // [K, C] the distinct vectors
  std::vector<int64_t> count;  // [K] voxels holding each
};

// Nothing when the field has more than max_distinct vectors (an external field, say): then
// grouping them does not pay. Vectors are told apart by their bits.
std::optional<DistinctVoxels> FindDistinctVoxels(const float* field,
                                                 int64_t channels,
                                                 int64_t voxels,
                                                 size_t max_distinct) {
  constexpr int kMaxChannels = 16;
  if (channels > kMaxChannels || max_distinct > 65535) return std::nullopt;
  const int bits = static_cast<int>(std::ceil(std::log2(2.0 * max_distinct)));
  std::vector<int32_t> table(size_t{1} << bits, -1);  // open addressing, linear probing
  const size_t key_bytes = static_cast<size_t>(channels) * sizeof(float);
  DistinctVoxels distinct;
  distinct.id.resize(static_cast<size_t>(voxels));
  float key[kMaxChannels];
  for (int64_t v = 0; v < voxels; ++v) {
    uint64_t hash = 0;
    for (int64_t c = 0; c < channels; ++c) {
      key[c] = field[c * voxels + v];
      hash = HashCombine(hash, BitsOf(key[c]));
    }
    size_t slot = hash >> (64 - bits);
    int32_t id = table[slot];
    while (id >= 0 &&
           std::memcmp(&distinct.rows[static_cast<size_t>(id) * channels], key, key_bytes) != 0) {
      slot = (slot + 1) & (table.size() - 1);
      id = table[slot];
    }
    if (id < 0) {
      if (distinct.count.size() == max_distinct) return std::nullopt;
      id = table[slot] = static_cast<int32_t>(distinct.count.size());
      distinct.rows.insert(distinct.rows.end(), key, key + channels);
      distinct.count.push_back(0);
    }
    distinct.id[static_cast<size_t>(v)] = static_cast<uint16_t>(id);
    ++distinct.count[static_cast<size_t>(id)];
  }
  return distinct;
}

// LibTorch's adaptive average pooling of n samples into m windows, [floor(i n / m),
// ceil((i + 1) n / m)): the windows (one or two) that hold each sample, and each window's length.
struct PoolWindows {
  std::vector<std::vector<int64_t>> of_sample;
  std::vector<int64_t> length;
};

PoolWindows AdaptivePoolWindows(int64_t n, int64_t m) {
  PoolWindows windows;
  windows.of_sample.resize(static_cast<size_t>(n));
  for (int64_t i = 0; i < m; ++i) {
    const int64_t start = i * n / m, end = ((i + 1) * n + m - 1) / m;
    for (int64_t j = start; j < end; ++j) windows.of_sample[static_cast<size_t>(j)].push_back(i);
    windows.length.push_back(end - start);
  }
  return windows;
}

}  // namespace

void ConfigureCpuRuntime(int num_threads) {
  KeepFreedBuffers();
  torch::set_num_threads(std::max(1, num_threads));
  // openblas_set_num_threads, looked up so that any libblas.so.3 alternative works (reference BLAS
  // has no threads of its own).
  using SetThreads = void (*)(int);
  if (const auto set_blas_threads =
          reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) {
    set_blas_threads(1);
  }
}

bool VinModelOptions::Check(std::string* error) const {
  OptionsCheck check("VinModelOptions", error);
  check.Require(scene_channels >= 1, "scene_channels", "scene_channels >= 1", scene_channels)
      .Require(field_groups > 0 && field_dim % field_groups == 0 && field_dim % 4 == 0,
               "field_dim, field_groups",
               "field_dim divisible by field_groups and by 4",
               field_dim,
               field_groups)
      .Require(attention_heads > 0 && field_dim % attention_heads == 0,
               "attention_heads",
               "attention_heads divides field_dim",
               attention_heads)
      .Require(num_classes >= 2, "num_classes", "num_classes >= 2", num_classes)
      .Require(semidense_grid >= 3, "semidense_grid", "semidense_grid >= 3", semidense_grid)
      .Require(head_dropout >= 0 && head_dropout < 1, "head_dropout", "0 <= p < 1", head_dropout)
      .Require(entity_features >= 0, "entity_features", "entity_features >= 0", entity_features)
      .Require(view_ray_features >= 0 && view_ray_grid >= 1,
               "view_ray_features, view_ray_grid",
               ">= 0 and >= 1",
               view_ray_features,
               view_ray_grid)
      .Require(view_ray_map_channels >= 0 && (view_ray_map_channels == 0 || view_ray_grid >= 3),
               "view_ray_map_channels, view_ray_grid",
               ">= 0, and with the map at least 3 rays per side",
               view_ray_map_channels,
               view_ray_grid)
      .Require(!trajectory_encoder || (pose_dim % 4 == 0 && pose_dim % attention_heads == 0),
               "pose_dim",
               "with the trajectory encoder, divisible by 4 and by attention_heads",
               pose_dim);
  return check.ok();
}

torch::Tensor CoralLevels(const torch::Tensor& labels, int num_classes) {
  const torch::Tensor thresholds =
      torch::arange(num_classes - 1, labels.options().dtype(torch::kLong));
  return (labels.unsqueeze(-1).to(torch::kLong) > thresholds).to(torch::kFloat);
}

torch::Tensor CoralProbabilities(const torch::Tensor& logits) {
  const torch::Tensor s = torch::sigmoid(logits);
  const int64_t k = logits.size(-1);
  const torch::Tensor first = 1 - s.narrow(-1, 0, 1);
  const torch::Tensor middle = s.narrow(-1, 0, k - 1) - s.narrow(-1, 1, k - 1);
  const torch::Tensor last = s.narrow(-1, k - 1, 1);
  const torch::Tensor probabilities = torch::cat({first, middle, last}, -1).clamp_min(0);
  return probabilities / probabilities.sum(-1, true).clamp_min(1e-12);
}

MonotoneBinValuesImpl::MonotoneBinValuesImpl(const std::vector<double>& bin_means) {
  if (bin_means.size() < 2) throw ConfigError("MonotoneBinValues: needs at least two bins");
  std::vector<double> means = bin_means;
  double first = 0;
  for (const double m : means) {
    if (std::isfinite(m)) {
      first = m;
      break;
    }
  }
  std::vector<float> deltas;
  double previous = std::isfinite(means[0]) ? means[0] : first;
  const double u0 = previous;
  for (size_t k = 1; k < means.size(); ++k) {
    const double current = std::isfinite(means[k]) ? std::max(means[k], previous) : previous;
    const double step = std::max(current - previous, 1e-4);  // softplus^-1 needs a positive step
    deltas.push_back(
        static_cast<float>(step + std::log(-std::expm1(-step))));  // log(exp(step) - 1)
    previous = current;
  }
  u0_ = register_parameter("u0", torch::tensor({static_cast<float>(u0)}));
  deltas_ = register_parameter("deltas", torch::tensor(deltas));
}

torch::Tensor MonotoneBinValuesImpl::values() const {
  return torch::cat({u0_, u0_ + torch::cumsum(F::softplus(deltas_), 0)});
}

torch::Tensor MonotoneBinValuesImpl::ExpectedRri(const torch::Tensor& probabilities) const {
  return (probabilities * values()).sum(-1);
}

VinModelImpl::VinModelImpl(const VinModelOptions& options) : options_(options) {
  std::string error;
  if (!options.Check(&error)) throw ConfigError(error);
  const int fd = options.field_dim;
  pose_log_scales_ = register_parameter("pose_log_scales", torch::zeros({2}));
  pose_frequencies_ =
      register_parameter("pose_frequencies", torch::randn({options.pose_fourier, 9}));
  pose_fc1_ =
      register_module("pose_fc1", torch::nn::Linear(2 * options.pose_fourier, options.pose_hidden));
  pose_fc2_ = register_module("pose_fc2", torch::nn::Linear(options.pose_hidden, options.pose_dim));
  field_conv_ = register_module(
      "field_conv",
      torch::nn::Conv3d(torch::nn::Conv3dOptions(options.scene_channels, fd, 1).bias(false)));
  field_norm_ = register_module("field_norm", torch::nn::GroupNorm(options.field_groups, fd));
  kv_proj_ = register_module("kv_proj", torch::nn::Linear(fd, fd));
  q_proj_ = register_module("q_proj", torch::nn::Linear(options.pose_dim, fd));
  position_frequencies_ =
      register_parameter("position_frequencies", torch::randn({options.position_fourier, 3}));
  position_fc1_ =
      register_module("position_fc1", torch::nn::Linear(2 * options.position_fourier, 16));
  position_fc2_ = register_module("position_fc2", torch::nn::Linear(16, options.position_fourier));
  position_proj_ =
      register_module("position_proj", torch::nn::Linear(options.position_fourier, fd));
  attention_ = register_module("attention",
                               torch::nn::MultiheadAttention(torch::nn::MultiheadAttentionOptions(
                                   fd, options.attention_heads)));
  query_norm_ =
      register_module("query_norm", torch::nn::LayerNorm(torch::nn::LayerNormOptions({fd})));
  key_value_norm_ =
      register_module("key_value_norm", torch::nn::LayerNorm(torch::nn::LayerNormOptions({fd})));
  mlp_norm_ = register_module("mlp_norm", torch::nn::LayerNorm(torch::nn::LayerNormOptions({fd})));
  mlp_fc1_ = register_module("mlp_fc1", torch::nn::Linear(fd, 2 * fd));
  mlp_fc2_ = register_module("mlp_fc2", torch::nn::Linear(2 * fd, fd));
  film_ = register_module("film", torch::nn::Linear(5, 2 * fd));
  film_norm_ = register_module("film_norm", torch::nn::GroupNorm(4, fd));
  grid_conv1_ = register_module(
      "grid_conv1",
      torch::nn::Conv2d(torch::nn::Conv2dOptions(3, options.grid_channels, 3).padding(1)));
  grid_conv2_ = register_module(
      "grid_conv2",
      torch::nn::Conv2d(torch::nn::Conv2dOptions(options.grid_channels, options.grid_channels, 3)));
  grid_fc_ =
      register_module("grid_fc", torch::nn::Linear(4 * options.grid_channels, options.grid_dim));
  if (options.view_ray_map_channels > 0) {
    ray_conv1_ = register_module(
        "ray_conv1",
        torch::nn::Conv2d(
            torch::nn::Conv2dOptions(options.view_ray_map_channels, options.grid_channels, 3)
                .padding(1)));
    ray_conv2_ = register_module(
        "ray_conv2",
        torch::nn::Conv2d(
            torch::nn::Conv2dOptions(options.grid_channels, options.grid_channels, 3).stride(2)));
    ray_fc_ =
        register_module("ray_fc", torch::nn::Linear(4 * options.grid_channels, options.grid_dim));
  }
  if (options.trajectory_encoder) {
    trajectory_log_scales_ = register_parameter("trajectory_log_scales", torch::zeros({2}));
    trajectory_frequencies_ =
        register_parameter("trajectory_frequencies", torch::randn({options.pose_fourier, 9}));
    trajectory_fc1_ = register_module(
        "trajectory_fc1", torch::nn::Linear(2 * options.pose_fourier, options.pose_hidden));
    trajectory_fc2_ =
        register_module("trajectory_fc2", torch::nn::Linear(options.pose_hidden, options.pose_dim));
    trajectory_attention_ =
        register_module("trajectory_attention",
                        torch::nn::MultiheadAttention(torch::nn::MultiheadAttentionOptions(
                            options.pose_dim, options.attention_heads)));
    trajectory_norm_ =
        register_module("trajectory_norm", torch::nn::GroupNorm(4, options.pose_dim));
  }
  // 77 with the defaults, 109 with the trajectory context, 84 for an entity model.
  const int head_input = options.pose_dim + fd + 5 + options.grid_dim +
                         (options.trajectory_encoder ? options.pose_dim : 0) +
                         options.entity_features + options.view_ray_features +
                         (options.view_ray_map_channels > 0 ? options.grid_dim : 0);
  head_fc1_ = register_module("head_fc1", torch::nn::Linear(head_input, options.head_hidden));
  head_fc2_ =
      register_module("head_fc2", torch::nn::Linear(options.head_hidden, options.head_hidden));
  coral_weight_ = register_module(
      "coral_weight",
      torch::nn::Linear(torch::nn::LinearOptions(options.head_hidden, 1).bias(false)));
  coral_bias_ = register_parameter("coral_bias", torch::zeros({options.num_classes - 1}));
  dropout_ = register_module("dropout", torch::nn::Dropout(options.head_dropout));
}

int64_t VinModelImpl::NumParameters() const {
  int64_t count = 0;
  for (const torch::Tensor& p : parameters()) {
    if (p.requires_grad()) count += p.numel();
  }
  return count;
}

namespace {

// The R6D + learnable-Fourier pose encoder: [t s_t, r6d(R) s_r] -> LFF -> MLP.
torch::Tensor EncodeR6dLff(const torch::Tensor& T,
                           const torch::Tensor& log_scales,
                           const torch::Tensor& frequencies,
                           torch::nn::Linear& fc1,
                           torch::nn::Linear& fc2) {
  const torch::Tensor scales = torch::exp(log_scales) + 1e-6;
  const torch::Tensor translation = T.index({"...", torch::indexing::Slice(0, 3), 3});
  // 6D rotation: the first two rows of R (PyTorch3D matrix_to_rotation_6d).
  const torch::Tensor r6d =
      T.index({"...", torch::indexing::Slice(0, 2), torch::indexing::Slice(0, 3)}).flatten(-2);
  const torch::Tensor pose = torch::cat({translation * scales[0], r6d * scales[1]}, -1);
  return fc2(F::gelu(fc1(FourierFeatures(pose, frequencies))));
}

}  // namespace

torch::Tensor VinModelImpl::EncodePose(const torch::Tensor& T_rig_cam) {
  return EncodeR6dLff(T_rig_cam, pose_log_scales_, pose_frequencies_, pose_fc1_, pose_fc2_);
}

torch::Tensor VinModelImpl::EncodeTrajectory(const torch::Tensor& T_rig_frames) {
  return EncodeR6dLff(T_rig_frames,
                      trajectory_log_scales_,
                      trajectory_frequencies_,
                      trajectory_fc1_,
                      trajectory_fc2_);
}

torch::Tensor VinModelImpl::FieldTokensOfModules(const torch::Tensor& scene_field) {
  const torch::Tensor field = F::gelu(field_norm_(field_conv_(scene_field)));
  return F::adaptive_avg_pool3d(field, F::AdaptiveAvgPool3dFuncOptions(options_.pool_grid))
      .flatten(2)
      .transpose(1, 2);
}

torch::Tensor VinModelImpl::FieldTokens(const torch::Tensor& scene_field) {
  if (is_training() || torch::GradMode::is_enabled()) return FieldTokensOfModules(scene_field);
  // Inference: the convolution, normalisation and GELU act on each voxel's channel vector alone,
  // and a computed field holds a few hundred distinct ones among its 110k voxels: evaluate them
  // once per distinct vector, GroupNorm's statistics and the pooling weighted by how many voxels
  // hold each (the modules' passes over every voxel took half of the network's time). The same
  // function to float rounding (tests); fields with many distinct vectors take the modules.
  constexpr size_t kMaxDistinct = 4096;
  const torch::Tensor x = scene_field.to(torch::kFloat).contiguous();
  const int64_t channels = x.size(1), depth = x.size(2), height = x.size(3), width = x.size(4);
  const int64_t voxels = depth * height * width, pool = options_.pool_grid;
  const int64_t fd = options_.field_dim, groups = options_.field_groups, per_group = fd / groups;
  const PoolWindows z_windows = AdaptivePoolWindows(depth, pool),
                    y_windows = AdaptivePoolWindows(height, pool),
                    x_windows = AdaptivePoolWindows(width, pool);
  std::vector<float> window_voxels;  // per window, [z][y][x]
  for (const int64_t lz : z_windows.length) {
    for (const int64_t ly : y_windows.length) {
      for (const int64_t lx : x_windows.length)
        window_voxels.push_back(static_cast<float>(lz * ly * lx));
    }
  }
  std::vector<torch::Tensor> tokens;
  for (int64_t b = 0; b < x.size(0); ++b) {
    const std::optional<DistinctVoxels> distinct =
        FindDistinctVoxels(x[b].data_ptr<float>(), channels, voxels, kMaxDistinct);
    if (!distinct) {
      tokens.push_back(FieldTokensOfModules(x.slice(0, b, b + 1)));
      continue;
    }
    const int64_t k = static_cast<int64_t>(distinct->count.size());
    const torch::Tensor rows =
        torch::from_blob(const_cast<float*>(distinct->rows.data()), {k, channels});
    const torch::Tensor y =
        torch::mm(rows, field_conv_->weight.reshape({fd, channels}).t()).to(torch::kDouble);
    const torch::Tensor weight =
        torch::from_blob(const_cast<int64_t*>(distinct->count.data()), {k, 1, 1}, torch::kLong)
            .to(torch::kDouble) /
        static_cast<double>(voxels * per_group);
    const torch::Tensor grouped = y.reshape({k, groups, per_group});
    const torch::Tensor mean = (weight * grouped).sum(torch::IntArrayRef{0, 2}, /*keepdim=*/true);
    const torch::Tensor variance =
        (weight * (grouped - mean).square()).sum(torch::IntArrayRef{0, 2}, true);
    const torch::Tensor normalized =
        ((grouped - mean) / torch::sqrt(variance + field_norm_->options.eps())).reshape({k, fd}) *
            field_norm_->weight.to(torch::kDouble) +
        field_norm_->bias.to(torch::kDouble);
    const torch::Tensor activated = F::gelu(normalized.to(torch::kFloat));  // [K, fd]
    // Pooling: the voxels of each distinct vector in each window.
    std::vector<float> holds(static_cast<size_t>(pool * pool * pool * k), 0.0f);
    size_t v = 0;
    for (int64_t zz = 0; zz < depth; ++zz) {
      for (int64_t yy = 0; yy < height; ++yy) {
        for (int64_t xx = 0; xx < width; ++xx, ++v) {
          for (const int64_t wz : z_windows.of_sample[static_cast<size_t>(zz)]) {
            for (const int64_t wy : y_windows.of_sample[static_cast<size_t>(yy)]) {
              for (const int64_t wx : x_windows.of_sample[static_cast<size_t>(xx)])
                holds[static_cast<size_t>(((wz * pool + wy) * pool + wx) * k + distinct->id[v])] +=
                    1.0f;
            }
          }
        }
      }
    }
    const torch::Tensor sums =
        torch::mm(torch::from_blob(holds.data(), {pool * pool * pool, k}), activated);
    tokens.push_back(
        (sums / torch::from_blob(window_voxels.data(), {pool * pool * pool, 1})).unsqueeze(0));
  }
  return torch::cat(tokens, 0);
}

VinOutputs VinModelImpl::forward(const VinInputs& in) {
  const int64_t batch = in.T_rig_cam.size(0), candidates = in.T_rig_cam.size(1);
  const int fd = options_.field_dim;
  const torch::Tensor pose = EncodePose(in.T_rig_cam);  // [B, Nq, 32]

  // Scene field -> 5^3 tokens with positional keys; candidate poses query them.
  const torch::Tensor tokens = FieldTokens(in.scene_field);  // [B, 125, fd]
  const torch::Tensor positions = position_proj_(position_fc2_(
      F::gelu(position_fc1_(FourierFeatures(in.token_positions, position_frequencies_)))));
  const torch::Tensor values = key_value_norm_(kv_proj_(tokens));
  const torch::Tensor keys = key_value_norm_(kv_proj_(tokens) + positions);
  const torch::Tensor queries = query_norm_(q_proj_(pose));  // [B, Nq, fd]
  // LibTorch's attention takes [sequence, batch, features].
  const torch::Tensor attended =
      std::get<0>(attention_(queries.transpose(0, 1), keys.transpose(0, 1), values.transpose(0, 1)))
          .transpose(0, 1);
  torch::Tensor global = queries + attended;
  global = global + mlp_fc2_(F::gelu(mlp_fc1_(mlp_norm_(global))));
  // Voxel-projection FiLM (eq. 36).
  const std::vector<torch::Tensor> film = film_(in.voxel_stats).chunk(2, -1);
  global = global * (1 + film[0]) + film[1];
  global = film_norm_(global.reshape({batch * candidates, fd})).reshape({batch, candidates, fd});

  // Semi-dense grid CNN.
  const int g = options_.semidense_grid;
  torch::Tensor grid = in.semidense_grid.reshape({batch * candidates, 3, g, g});
  grid = F::gelu(grid_conv2_(F::gelu(grid_conv1_(grid))));
  grid = grid_fc_(F::adaptive_avg_pool2d(grid, F::AdaptiveAvgPool2dFuncOptions(2)).flatten(1))
             .reshape({batch, candidates, -1});

  std::vector<torch::Tensor> head_inputs = {pose, global, in.semidense_stats, grid};
  if (options_.trajectory_encoder) {
    if (!in.T_rig_frames.defined() || in.T_rig_frames.size(0) != batch)
      throw ConfigError("VIN with the trajectory encoder: the inputs carry no rig poses");
    const torch::Tensor frames = EncodeTrajectory(in.T_rig_frames);  // [B, F, 32]
    const torch::Tensor context =
        std::get<0>(trajectory_attention_(
                        pose.transpose(0, 1), frames.transpose(0, 1), frames.transpose(0, 1)))
            .transpose(0, 1);
    head_inputs.push_back(trajectory_norm_(context.reshape({batch * candidates, -1}))
                              .reshape({batch, candidates, -1}));
  }
  if (options_.entity_features > 0) {
    if (!in.entity_features.defined() || in.entity_features.size(0) != batch ||
        in.entity_features.size(1) != candidates ||
        in.entity_features.size(2) != options_.entity_features)
      throw ConfigError("VIN entity model: the inputs carry no entity features of size " +
                        std::to_string(options_.entity_features));
    head_inputs.push_back(in.entity_features);
  }
  if (options_.view_ray_features > 0) {
    if (!in.view_rays.defined() || in.view_rays.size(0) != batch ||
        in.view_rays.size(1) != candidates || in.view_rays.size(2) != options_.view_ray_features)
      throw ConfigError(
          "VIN with the view-ray branch: the inputs carry no view-ray features of size " +
          std::to_string(options_.view_ray_features));
    head_inputs.push_back(in.view_rays);
  }
  if (options_.view_ray_map_channels > 0) {
    const int64_t n = options_.view_ray_grid;
    if (!in.view_ray_map.defined() || in.view_ray_map.dim() != 5 ||
        in.view_ray_map.size(0) != batch || in.view_ray_map.size(1) != candidates ||
        in.view_ray_map.size(2) != options_.view_ray_map_channels || in.view_ray_map.size(3) != n ||
        in.view_ray_map.size(4) != n)
      throw ConfigError("VIN with the view-ray map: the inputs carry no map of " +
                        std::to_string(options_.view_ray_map_channels) + " x " + std::to_string(n) +
                        " x " + std::to_string(n));
    torch::Tensor rays =
        in.view_ray_map.reshape({batch * candidates, options_.view_ray_map_channels, n, n});
    rays = F::gelu(ray_conv2_(F::gelu(ray_conv1_(rays))));
    head_inputs.push_back(
        ray_fc_(F::adaptive_avg_pool2d(rays, F::AdaptiveAvgPool2dFuncOptions(2)).flatten(1))
            .reshape({batch, candidates, -1}));
  }
  torch::Tensor hidden = torch::cat(head_inputs, -1);
  hidden = dropout_(F::gelu(head_fc1_(hidden)));
  hidden = dropout_(F::gelu(head_fc2_(hidden)));
  VinOutputs out;
  out.logits = coral_weight_(hidden) + coral_bias_;
  out.probabilities = CoralProbabilities(out.logits);
  out.expected = torch::sigmoid(out.logits).sum(-1);
  out.expected_normalized = out.expected / (options_.num_classes - 1);
  return out;
}

}  // namespace nbv::vin
