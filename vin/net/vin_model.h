// SPDX-License-Identifier: Apache-2.0
#pragma once

// LibTorch is included here on purpose: only the VIN model, its trainer and their tests include
// this header (keep it out of widely included headers).
#include <torch/torch.h>

#include <string>
#include <vector>

#include "util/enum_names.h"

namespace nbv::vin {

// VIN v3 configuration (paper VII and the original's R2026-01-27 run; defaults give the paper's
// 74,104 trainable parameters with 6 scene channels).
struct VinModelOptions {
  int scene_channels = 6;  // F_in
  int field_dim = 24;      // F_field
  int field_groups = 6;    // GroupNorm groups of the field projection (largest divisor of 24 <= 7)
  int pose_fourier = 32;   // LFF frequencies of the pose encoder (64 features)
  int pose_hidden = 128;
  int pose_dim = 32;  // E_q
  int pool_grid = 5;  // G_pool: 125 voxel tokens
  int attention_heads = 4;
  int position_fourier = 12;  // LFF of token positions (24 features) -> 16 -> 12 -> field_dim
  int semidense_grid = 12;    // G_sem
  int grid_channels = 8;
  int grid_dim = 16;
  int head_hidden = 192;
  double head_dropout = 0.031317082333434144;  // paper Table 9 (the original code: 0.0713)
  int num_classes = 15;                        // K; CORAL has K - 1 thresholds
  // The original's optional trajectory context (use_traj_encoder; its best W&B run had it on): a
  // second pose encoder over the snippet's rig poses, attended by each candidate's pose encoding
  // (4 heads), GroupNorm(4), appended to the head input; 97,274 parameters with it.
  bool trajectory_encoder = false;
  // An entity model (docs/entities.md): this many per-candidate entity features (the inputs'
  // entity_features) are appended to the head's input, and the scene field carries the entity's
  // box as one more channel (scene_channels 7). 0: the scene model.
  int entity_features = 0;
  // The view-ray branch (issue 31, docs/vin.md): this many per-candidate view-ray features
  // (ViewRayFeatures::kCount, the inputs' view_rays, from view_ray_grid^2 rays through the scene
  // field) are appended to the head's input. 0: the paper's v3 inputs only.
  int view_ray_features = 0;
  int view_ray_grid = 16;
  // The view-ray map (issue 31): the same rays as an image of this many channels
  // (ViewRayMap::kCount, the inputs' view_ray_map), encoded per candidate by a small CNN as the
  // semi-dense grid is (grid_channels, grid_dim) and appended to the head's input. 0: none.
  int view_ray_map_channels = 0;

  bool Check(std::string* error) const;
};

// The process-wide CPU setup of LibTorch work (inference and training), called once before any:
//  - LibTorch's intra-op threads, with the BLAS underneath single-threaded: LibTorch already
//    splits work over its threads, and OpenBLAS (docs/dependencies.md) starting its own threads
//    inside each of them oversubscribes the cores (on 2 cores the network then takes 2.5x longer);
//  - glibc's allocator keeps freed tensor buffers (KeepFreedBuffers, util/allocator.h) instead of
//    returning them to the kernel after every forward pass. With the default dynamic thresholds, a
//    process whose heap has grown (a larger scene loaded) unmapped and re-faulted the buffers on
//    every call: the network took 73 ms instead of 13 ms per snippet on the four-room bench scene.
void ConfigureCpuRuntime(int num_threads);

// Inputs for B snippets with Nq candidates each (parameter-free features from vin_features.h).
struct VinInputs {
  torch::Tensor scene_field;      // [B, F_in, V, V, V]
  torch::Tensor T_rig_cam;        // [B, Nq, 4, 4] candidate poses in the reference rig frame
  torch::Tensor token_positions;  // [B, G^3, 3] pooled voxel centres - grid centre, rig axes, / h
  torch::Tensor semidense_stats;  // [B, Nq, 5]
  torch::Tensor semidense_grid;   // [B, Nq, 3, G_sem, G_sem]
  torch::Tensor voxel_stats;      // [B, Nq, 5]
  torch::Tensor T_rig_frames;     // [B, F, 4, 4] the snippet's rig poses in the reference frame
  torch::Tensor entity_features;  // [B, Nq, entity_features]: an entity model's only
  torch::Tensor view_rays;        // [B, Nq, view_ray_features]: with the view-ray branch only
  torch::Tensor view_ray_map;     // [B, Nq, view_ray_map_channels, G_ray, G_ray]: with the map only
};

struct VinOutputs {
  torch::Tensor logits;               // [B, Nq, K-1] CORAL threshold logits
  torch::Tensor probabilities;        // [B, Nq, K] class marginals (sum to 1)
  torch::Tensor expected;             // [B, Nq] sum_k sigmoid(logit_k), in [0, K-1]
  torch::Tensor expected_normalized;  // expected / (K-1): the ranking score
};

// CORAL algebra (Cao et al. 2020; paper VIII-A).
// Levels t_k = 1[y > k], k = 0..K-2, as float [.., K-1].
torch::Tensor CoralLevels(const torch::Tensor& labels, int num_classes);
// Class marginals from threshold logits: pi_0 = 1 - s_0, pi_k = s_{k-1} - s_k, pi_{K-1} = s_{K-2},
// clamped at 0 and renormalised.
torch::Tensor CoralProbabilities(const torch::Tensor& logits);

// Monotone representative values of the K bins (eq. 45): u_k = u_0 + sum_{j<=k} softplus(delta_j),
// initialised from the bin means (empty bins continue their neighbours). They decode the expected
// RRI r = sum_k pi_k u_k (eq. 43); they learn only through the auxiliary regression loss. Kept
// outside VinModel, as in the original, so that the model has the paper's 74,104 parameters.
class MonotoneBinValuesImpl : public torch::nn::Module {
 public:
  explicit MonotoneBinValuesImpl(const std::vector<double>& bin_means);
  torch::Tensor values() const;                                         // [K], non-decreasing
  torch::Tensor ExpectedRri(const torch::Tensor& probabilities) const;  // [..., K] -> [...]

 private:
  torch::Tensor u0_, deltas_;
};
TORCH_MODULE(MonotoneBinValues);

// The VIN v3 candidate scorer.
class VinModelImpl : public torch::nn::Module {
 public:
  explicit VinModelImpl(const VinModelOptions& options = {});
  VinOutputs forward(const VinInputs& inputs);
  // Number of trainable parameters (74,104 with the defaults).
  int64_t NumParameters() const;
  const VinModelOptions& options() const { return options_; }

 private:
  torch::Tensor EncodePose(const torch::Tensor& T_rig_cam);
  torch::Tensor EncodeTrajectory(const torch::Tensor& T_rig_frames);
  // [B, F_in, V, V, V] -> [B, G_pool^3, F_field]: 1x1x1 convolution, GroupNorm, GELU, average pool.
  torch::Tensor FieldTokens(const torch::Tensor& scene_field);
  torch::Tensor FieldTokensOfModules(const torch::Tensor& scene_field);

  VinModelOptions options_;
  // Pose encoder: [t s_t, r6d(R) s_r] -> learnable Fourier features -> MLP.
  torch::Tensor pose_log_scales_, pose_frequencies_;
  torch::nn::Linear pose_fc1_{nullptr}, pose_fc2_{nullptr};
  // Scene field projection.
  torch::nn::Conv3d field_conv_{nullptr};
  torch::nn::GroupNorm field_norm_{nullptr};
  // Pose-conditioned global pooling.
  torch::nn::Linear kv_proj_{nullptr}, q_proj_{nullptr};
  torch::Tensor position_frequencies_;
  torch::nn::Linear position_fc1_{nullptr}, position_fc2_{nullptr}, position_proj_{nullptr};
  torch::nn::MultiheadAttention attention_{nullptr};
  torch::nn::LayerNorm query_norm_{nullptr}, key_value_norm_{nullptr}, mlp_norm_{nullptr};
  torch::nn::Linear mlp_fc1_{nullptr}, mlp_fc2_{nullptr};
  // Voxel-projection FiLM.
  torch::nn::Linear film_{nullptr};
  torch::nn::GroupNorm film_norm_{nullptr};
  // Semi-dense grid CNN.
  torch::nn::Conv2d grid_conv1_{nullptr}, grid_conv2_{nullptr};
  torch::nn::Linear grid_fc_{nullptr};
  // View-ray map CNN (options.view_ray_map_channels).
  torch::nn::Conv2d ray_conv1_{nullptr}, ray_conv2_{nullptr};
  torch::nn::Linear ray_fc_{nullptr};
  // Head and CORAL layer.
  torch::nn::Linear head_fc1_{nullptr}, head_fc2_{nullptr}, coral_weight_{nullptr};
  torch::Tensor coral_bias_;
  torch::nn::Dropout dropout_{nullptr};
  // Trajectory context (options.trajectory_encoder): its own pose encoder, attention and norm.
  torch::Tensor trajectory_log_scales_, trajectory_frequencies_;
  torch::nn::Linear trajectory_fc1_{nullptr}, trajectory_fc2_{nullptr};
  torch::nn::MultiheadAttention trajectory_attention_{nullptr};
  torch::nn::GroupNorm trajectory_norm_{nullptr};
};
TORCH_MODULE(VinModel);

}  // namespace nbv::vin
