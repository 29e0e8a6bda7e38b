// SPDX-License-Identifier: Apache-2.0
#include "vin/vin_model.h"

#include <catch2/catch.hpp>

#include <cmath>

namespace nbv::vin {
namespace {

VinInputs RandomInputs(int64_t batch, int64_t candidates) {
  VinInputs in;
  in.scene_field = torch::rand({batch, 6, 48, 48, 48});
  in.T_rig_cam = torch::eye(4).repeat({batch, candidates, 1, 1});
  in.T_rig_cam.index_put_({"...", torch::indexing::Slice(0, 3), 3}, torch::randn({batch, candidates, 3}));
  in.token_positions = torch::rand({batch, 125, 3}) * 2 - 1;
  in.semidense_stats = torch::rand({batch, candidates, 5});
  in.semidense_grid = torch::rand({batch, candidates, 3, 12, 12});
  in.voxel_stats = torch::rand({batch, candidates, 5});
  return in;
}

TEST_CASE("VIN v3: the paper's configuration has 74,104 trainable parameters", "[vin]") {
  VinModel model;
  CHECK(model->NumParameters() == 74104);
  VinModelOptions seven;
  seven.scene_channels = 7;  // with the 'unknown' channel added, as the original's code default
  CHECK(VinModel(seven)->NumParameters() == 74128);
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

TEST_CASE("CORAL: levels, marginals, and the loss of a uniform predictor is (K-1) ln 2", "[vin]") {
  const torch::Tensor labels = torch::tensor({0, 3, 14}, torch::kLong);
  const torch::Tensor levels = CoralLevels(labels, 15);
  CHECK(levels.sizes() == torch::IntArrayRef({3, 14}));
  CHECK(levels[0].sum().item<float>() == 0.0f);
  CHECK(levels[1].sum().item<float>() == 3.0f);
  CHECK(levels[2].sum().item<float>() == 14.0f);
  const torch::Tensor zero = torch::zeros({3, 14});
  CHECK(CoralLoss(zero, labels).item<double>() == Approx(14 * std::log(2.0)).epsilon(1e-6));
  // Monotone decreasing logits give non-negative marginals that sum to one.
  const torch::Tensor logits = torch::linspace(3, -3, 14).unsqueeze(0);
  const torch::Tensor p = CoralProbabilities(logits);
  CHECK(p.min().item<float>() >= 0.0f);
  CHECK(p.sum().item<float>() == Approx(1.0f));
}

TEST_CASE("VIN v3: gradients reach every parameter and a small fit lowers the loss", "[vin]") {
  torch::manual_seed(2);
  VinModelOptions options;
  options.head_dropout = 0.0;
  VinModel model(options);
  const VinInputs in = RandomInputs(2, 6);
  // Labels that the inputs explain: the ordinal bin of the semi-dense coverage.
  const torch::Tensor labels = (in.semidense_stats.select(-1, 0) * 15).floor().clamp(0, 14).to(torch::kLong);
  const torch::Tensor first = CoralLoss(model->forward(in).logits, labels);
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
    const torch::Tensor current = CoralLoss(model->forward(in).logits, labels);
    current.backward();
    optimizer.step();
    loss = current.item<double>();
  }
  CHECK(loss < 0.5 * first.item<double>());
}

}  // namespace
}  // namespace nbv::vin
