// SPDX-License-Identifier: Apache-2.0
#include "vin/net/vin_model.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "geometry/rig_frames.h"
#include "vin/net/vin_inputs.h"
#include "vin/net/vin_run.h"
#include "vin/net/vin_scorer.h"
#include "vin/training/threshold_losses.h"  // the training loss, for the gradient test

namespace nbv::vin {
namespace {

VinInputs RandomInputs(int64_t batch, int64_t candidates) {
  VinInputs in;
  in.scene_field = torch::rand({batch, 6, 48, 48, 48});
  in.T_rig_cam = torch::eye(4).repeat({batch, candidates, 1, 1});
  in.T_rig_cam.index_put_({"...", torch::indexing::Slice(0, 3), 3},
                          torch::randn({batch, candidates, 3}));
  in.token_positions = torch::rand({batch, 125, 3}) * 2 - 1;
  in.semidense_stats = torch::rand({batch, candidates, 5});
  in.semidense_grid = torch::rand({batch, candidates, 3, 12, 12});
  in.voxel_stats = torch::rand({batch, candidates, 5});
  in.T_rig_frames = torch::eye(4).repeat({batch, 20, 1, 1});
  in.T_rig_frames.index_put_({"...", torch::indexing::Slice(0, 3), 3},
                             torch::randn({batch, 20, 3}));
  return in;
}

TEST_CASE("VIN inputs: token positions are centred on the voxel grid, in [-1, 1]^3", "[vin]") {
  // A levelled rig 1 m above a world origin, looking along +Y, the grid 3 m away on the left.
  Eigen::Matrix3d R;
  R.col(0) = -Eigen::Vector3d::UnitZ();
  R.col(1) = -Eigen::Vector3d::UnitX();
  R.col(2) = Eigen::Vector3d::UnitY();
  const geometry::Rigid3d T_world_rig(R, Eigen::Vector3d(0, 0, 1));
  SnippetFeatures features;
  features.field.size = 4;
  features.field.T_world_voxel =
      VoxelFrame(geometry::Rigid3d(R, Eigen::Vector3d(-3, 0, 1)), geometry::kWorldUp);
  features.field.channels.assign(kNumSceneChannels * 64, 0.0f);
  features.semidense_stats.resize(1);
  features.voxel_stats.resize(1);
  features.semidense_grids.assign(3 * 12 * 12, 0.0f);
  const VinInputs in = MakeInputs(
      features, 5, geometry::RotateYawCw90(T_world_rig), {T_world_rig, T_world_rig}, {T_world_rig});
  CHECK(in.T_rig_frames.sizes() == torch::IntArrayRef({1, 2, 4, 4}));
  REQUIRE(in.token_positions.sizes() == torch::IntArrayRef({1, 125, 3}));
  // The 5^3 pooled centres are symmetric about the grid centre: mean 0, at most 0.8 per axis, and
  // the grid's offset from the rig is the candidates' to know (T_rig_cam), not the tokens'.
  CHECK(in.token_positions.mean({1}).abs().max().item<float>() < 1e-6);
  CHECK(in.token_positions.abs().max().item<float>() < 0.8f + 1e-6f);
}

TEST_CASE("RunShape::CheckFeatures: the scorer refuses features other than the run's", "[vin]") {
  const RunShape shape = RunShape::Of(FeatureOptions{}, VinModelOptions{});
  CHECK_NOTHROW(shape.CheckFeatures(FeatureOptions{}, "RUN"));
  FeatureOptions grid;
  grid.grid_size = 32;
  CHECK_THROWS_WITH(shape.CheckFeatures(grid, "RUN"),
                    Catch::Contains("vin.grid_size = 32") && Catch::Contains("the run RUN") &&
                        Catch::Contains("trained with 48"));
  FeatureOptions extent;
  extent.half_extent_m = 3.0;
  CHECK_THROWS_WITH(shape.CheckFeatures(extent, "RUN"), Catch::Contains("vin.half_extent_m"));
  // The online scorer loads the committed run through it.
  CHECK_THROWS_WITH(VinScorer(DefaultModelDir(), grid), Catch::Contains("vin.grid_size = 32"));
}

TEST_CASE("VIN v3: the paper's configuration has 74,104 trainable parameters", "[vin]") {
  VinModel model;
  CHECK(model->NumParameters() == 74104);
  VinModelOptions seven;
  seven.scene_channels = 7;  // with the 'unknown' channel added, as the original's code default
  CHECK(VinModel(seven)->NumParameters() == 74128);
  VinModelOptions trajectory;
  trajectory.trajectory_encoder = true;  // the original's derived count with use_traj_encoder
  CHECK(VinModel(trajectory)->NumParameters() == 97274);
  VinModelOptions entity;  // the box channel (24 more field weights) and 7 more head inputs
  entity.scene_channels = 7;
  entity.entity_features = 7;
  CHECK(VinModel(entity)->NumParameters() == 74104 + 24 + 7 * 192);
}

TEST_CASE("VIN v3: an entity model reads its entity features and the box channel", "[vin]") {
  torch::manual_seed(5);
  VinModelOptions options;
  options.scene_channels = 7;
  options.entity_features = 7;
  VinModel model(options);
  model->eval();
  VinInputs in = RandomInputs(1, 5);
  in.scene_field =
      torch::cat({in.scene_field, torch::zeros_like(in.scene_field.slice(1, 0, 1))}, 1);
  in.entity_features = torch::rand({1, 5, 7});
  const torch::Tensor a = model->forward(in).logits;
  in.entity_features.index_put_({0, 2, 0}, 5.0);
  const torch::Tensor b = model->forward(in).logits;
  // Candidate 2 alone changes: the entity features are per candidate.
  CHECK(!torch::allclose(a[0][2], b[0][2]));
  CHECK(torch::allclose(a[0][0], b[0][0]));
  in.entity_features = torch::Tensor();
  CHECK_THROWS_WITH(model->forward(in), Catch::Contains("no entity features of size 7"));
}

TEST_CASE("VIN v3: the trajectory encoder makes scores depend on the snippet's rig poses",
          "[vin]") {
  torch::manual_seed(3);
  VinModelOptions options;
  options.trajectory_encoder = true;
  VinModel model(options);
  model->eval();
  VinInputs in = RandomInputs(1, 5);
  const torch::Tensor a = model->forward(in).logits;
  CHECK(a.sizes() == torch::IntArrayRef({1, 5, 14}));
  in.T_rig_frames.index_put_({"...", torch::indexing::Slice(0, 3), 3}, torch::randn({1, 20, 3}));
  CHECK(!torch::allclose(a, model->forward(in).logits));
  in.T_rig_frames = torch::Tensor();
  CHECK_THROWS_WITH(model->forward(in), Catch::Contains("no rig poses"));
  VinModel plain;  // without it the poses are not read
  plain->eval();
  CHECK_NOTHROW(plain->forward(in));
}

TEST_CASE("VIN v3: output shapes, marginals and expected scores", "[vin]") {
  torch::manual_seed(1);
  VinModel model;
  model->eval();
  const VinOutputs out = model->forward(RandomInputs(2, 7));
  CHECK(out.logits.sizes() == torch::IntArrayRef({2, 7, 14}));
  CHECK(out.probabilities.sizes() == torch::IntArrayRef({2, 7, 15}));
  CHECK(torch::allclose(out.probabilities.sum(-1), torch::ones({2, 7}), 1e-5, 1e-5));
  CHECK(out.expected_normalized.min().item<float>() >= 0.0f);
  CHECK(out.expected_normalized.max().item<float>() <= 1.0f);
}

// Inference evaluates the scene field's branch once per distinct voxel vector
// (VinModelImpl::FieldTokens); the modules run whenever gradients are recorded, and for fields
// with too many distinct vectors.
TEST_CASE("VIN v3: inference's per-distinct-vector field branch scores as the modules do, to 1e-5",
          "[vin]") {
  torch::manual_seed(5);
  VinModel model = LoadTrainedRun(DefaultModelDir()).model;  // trained norms, not 1 and 0
  model->eval();
  // Like a computed field: mostly empty, a few values repeated (in both batch elements, each with
  // its own statistics); a constant one, whose group variance is 0; a dense random one (the
  // modules' path); and a batch mixing the two paths.
  VinInputs sparse = RandomInputs(2, 9);
  sparse.scene_field = (torch::rand({2, 6, 48, 48, 48}) > 0.9).to(torch::kFloat) *
                       torch::randint(1, 4, {2, 6, 48, 48, 48}).to(torch::kFloat) * 0.25;
  VinInputs constant = RandomInputs(1, 3);
  constant.scene_field = torch::full({1, 6, 48, 48, 48}, 0.25f);
  VinInputs dense = RandomInputs(1, 7);
  VinInputs mixed = RandomInputs(2, 5);
  mixed.scene_field = torch::cat({sparse.scene_field.slice(0, 0, 1), dense.scene_field}, 0);
  for (const VinInputs* in : {&sparse, &constant, &dense, &mixed}) {
    const VinOutputs modules = model->forward(*in);
    const c10::InferenceMode inference;
    const VinOutputs grouped = model->forward(*in);
    CHECK((grouped.expected_normalized - modules.expected_normalized).abs().max().item<float>() <
          1e-5f);
    CHECK((grouped.probabilities - modules.probabilities).abs().max().item<float>() < 1e-5f);
  }
}

TEST_CASE("Monotone bin values start at the bin means, stay ordered and decode the expected RRI",
          "[vin]") {
  const double nan = std::nan("");
  MonotoneBinValues values(std::vector<double>{-0.1, 0.0, nan, 0.3});
  const torch::Tensor u = values->values();
  REQUIRE(u.size(0) == 4);
  CHECK(u[0].item<double>() == Approx(-0.1).margin(1e-6));
  CHECK(u[1].item<double>() == Approx(0.0).margin(1e-4));
  CHECK(u[3].item<double>() == Approx(0.3).margin(1e-3));
  CHECK(values->parameters().size() == 2);
  int64_t count = 0;
  for (const torch::Tensor& p : values->parameters()) count += p.numel();
  CHECK(count == 4);  // u_0 and K-1 deltas: kept out of the model's 74,104
  // Any parameter values keep the order (softplus deltas).
  {
    torch::NoGradGuard no_grad;
    for (torch::Tensor p : values->parameters()) p.uniform_(-5, 5);
  }
  const torch::Tensor shuffled = values->values();
  CHECK((shuffled.slice(0, 1) >= shuffled.slice(0, 0, 3)).all().item<bool>());
  const torch::Tensor one_hot = torch::tensor({{0.0f, 0.0f, 1.0f, 0.0f}});
  CHECK(values->ExpectedRri(one_hot).item<double>() == Approx(shuffled[2].item<double>()));
}

TEST_CASE("VIN v3: gradients reach every parameter and a small fit lowers the loss", "[vin]") {
  torch::manual_seed(2);
  VinModelOptions options;
  options.head_dropout = 0.0;
  VinModel model(options);
  const VinInputs in = RandomInputs(2, 6);
  // Labels that the inputs explain: the ordinal bin of the semi-dense coverage.
  const torch::Tensor labels =
      (in.semidense_stats.select(-1, 0) * 15).floor().clamp(0, 14).to(torch::kLong);
  const torch::Tensor first =
      ThresholdLossPerSample(model->forward(in).logits, labels, ThresholdLoss::kCoral).mean();
  first.backward();
  for (const auto& named : model->named_parameters()) {
    INFO(named.key());
    REQUIRE(named.value().grad().defined());
    CHECK(named.value().grad().abs().sum().item<double>() > 0.0);
  }
  torch::optim::AdamW optimizer(model->parameters(), torch::optim::AdamWOptions(1e-2));
  double loss = first.item<double>();
  for (int step = 0; step < 80; ++step) {
    optimizer.zero_grad();
    const torch::Tensor current =
        ThresholdLossPerSample(model->forward(in).logits, labels, ThresholdLoss::kCoral).mean();
    current.backward();
    optimizer.step();
    loss = current.item<double>();
  }
  CHECK(loss < 0.5 * first.item<double>());
}

// Eq. 51 on predictions, by hand.
TEST_CASE("WeightedScores: eq. 51 mixes the entity and scene predictions", "[vin][entities]") {
  CandidateScores entity, scene;
  entity.expected_score = {0.2f, 0.8f};
  entity.expected_rri = {0.1f, 0.4f};
  entity.valid = {true, true};
  entity.best_index = 1;
  scene.expected_score = {0.9f, 0.1f};
  scene.expected_rri = {0.5f, 0.05f};
  scene.valid = {true, true};
  const CandidateScores mixed = WeightedScores(entity, 1.0, &scene, 1.0);
  CHECK(mixed.expected_score[0] == Approx(0.55));
  CHECK(mixed.expected_score[1] == Approx(0.45));
  CHECK(mixed.expected_rri[0] == Approx(0.6));
  CHECK(mixed.expected_rri[1] == Approx(0.45));
  CHECK(mixed.best_index == 0);
  const CandidateScores alone = WeightedScores(entity, 2.0, nullptr, 0.0);
  CHECK(alone.expected_score == entity.expected_score);
  CHECK(alone.expected_rri[1] == Approx(0.8));
  CHECK(alone.best_index == 1);
  entity.valid[1] = false;
  CHECK(WeightedScores(entity, 1.0, nullptr, 0.0).best_index == 0);
  scene.expected_score.pop_back();
  CHECK_THROWS_WITH(WeightedScores(entity, 1.0, &scene, 1.0), Catch::Contains("same 2"));
}

}  // namespace
}  // namespace nbv::vin
