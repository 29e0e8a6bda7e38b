// SPDX-License-Identifier: Apache-2.0
// The VIN v3 forward pass written out plainly, operation by operation in double precision with
// Eigen and loops (no LibTorch module, no batching trick), on a tiny model with random weights: the
// network's logits must equal it. The correctness check beside the regression guard
// vin/models/default/fixture_scores.json, which is recorded from the network itself.
// clang-format off
// First: LibTorch brings glog, whose CHECK macro must be the one Catch's replaces, not the reverse.
#include "vin/net/vin_model.h"
// clang-format on

#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <string>
#include <vector>

namespace nbv::vin {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Every parameter of the model as a flat double vector, by name.
std::map<std::string, std::vector<double>> Parameters(VinModel& model) {
  std::map<std::string, std::vector<double>> out;
  for (const auto& named : model->named_parameters()) {
    const torch::Tensor t = named.value().detach().to(torch::kDouble).contiguous().reshape({-1});
    out[named.key()] = std::vector<double>(t.data_ptr<double>(), t.data_ptr<double>() + t.numel());
  }
  return out;
}

std::vector<double> Values(const torch::Tensor& tensor) {
  const torch::Tensor t = tensor.to(torch::kDouble).contiguous().reshape({-1});
  return std::vector<double>(t.data_ptr<double>(), t.data_ptr<double>() + t.numel());
}

struct Plain {
  std::map<std::string, std::vector<double>> p;

  MatrixXd Matrix(const std::string& name, int rows, int cols) const {
    const std::vector<double>& v = p.at(name);
    REQUIRE(v.size() == static_cast<size_t>(rows * cols));
    MatrixXd m(rows, cols);
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) m(r, c) = v[r * cols + c];
    return m;
  }
  VectorXd Vector(const std::string& name) const {
    const std::vector<double>& v = p.at(name);
    return Eigen::Map<const VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
  }
  // y = W x + b of a torch Linear named `name`.
  VectorXd Linear(const std::string& name, const VectorXd& x, bool bias = true) const {
    const VectorXd b = bias ? Vector(name + ".bias") : VectorXd();
    const MatrixXd w = Matrix(name + ".weight",
                              static_cast<int>(p.at(name + ".weight").size() / x.size()),
                              static_cast<int>(x.size()));
    return bias ? VectorXd(w * x + b) : VectorXd(w * x);
  }
  static double Gelu(double x) { return 0.5 * x * (1 + std::erf(x / std::sqrt(2.0))); }
  static VectorXd Gelu(VectorXd x) {
    for (Eigen::Index i = 0; i < x.size(); ++i) x[i] = Gelu(x[i]);
    return x;
  }
  VectorXd LayerNorm(const std::string& name, const VectorXd& x) const {
    const double mean = x.mean();
    const double variance = (x.array() - mean).square().mean();
    return ((x.array() - mean) / std::sqrt(variance + 1e-5))
               .matrix()
               .cwiseProduct(Vector(name + ".weight")) +
           Vector(name + ".bias");
  }
  // Fourier features [cos(W x), sin(W x)] / sqrt(2 F) with W of F x D.
  VectorXd Fourier(const std::string& name, const VectorXd& x) const {
    const int f = static_cast<int>(p.at(name).size() / x.size());
    const VectorXd projected = Matrix(name, f, static_cast<int>(x.size())) * x;
    VectorXd out(2 * f);
    for (int i = 0; i < f; ++i) {
      out[i] = std::cos(projected[i]) / std::sqrt(2.0 * f);
      out[f + i] = std::sin(projected[i]) / std::sqrt(2.0 * f);
    }
    return out;
  }
};

TEST_CASE("VIN v3: the network's logits equal a plain re-implementation of its forward pass",
          "[vin]") {
  torch::manual_seed(11);
  VinModelOptions o;
  o.field_dim = 8;
  o.field_groups = 2;
  o.pose_fourier = 4;
  o.pose_hidden = 8;
  o.pose_dim = 8;
  o.pool_grid = 2;
  o.attention_heads = 2;
  o.position_fourier = 3;
  o.semidense_grid = 6;
  o.grid_channels = 2;
  o.grid_dim = 4;
  o.head_hidden = 8;
  o.num_classes = 5;
  VinModel model(o);
  model->eval();
  // Random norms and biases too, not their 1 and 0 starts.
  {
    torch::NoGradGuard no_grad;
    for (auto& parameter : model->parameters()) parameter.copy_(torch::randn_like(parameter) * 0.5);
  }
  const int V = 4, C = 6, Nq = 2, G = o.pool_grid, fd = o.field_dim, S = o.semidense_grid;
  VinInputs in;
  in.scene_field = torch::rand({1, C, V, V, V});
  in.T_rig_cam = torch::eye(4).repeat({1, Nq, 1, 1});
  // Any numbers: the network reads the rotation's entries, orthonormal or not.
  in.T_rig_cam.index_put_({"...", torch::indexing::Slice(0, 3), torch::indexing::Slice(0, 3)},
                          torch::randn({1, Nq, 3, 3}));
  in.T_rig_cam.index_put_({"...", torch::indexing::Slice(0, 3), 3}, torch::randn({1, Nq, 3}));
  in.token_positions = torch::rand({1, G * G * G, 3}) * 2 - 1;
  in.semidense_stats = torch::rand({1, Nq, 5});
  in.semidense_grid = torch::rand({1, Nq, 3, S, S});
  in.voxel_stats = torch::rand({1, Nq, 5});
  torch::Tensor logits;
  {
    torch::NoGradGuard no_grad;
    // Gradients off: the inference path vin_scorer runs (the per-distinct-vector field branch).
    logits = model->forward(in).logits;
  }
  const std::vector<double> network = Values(logits);

  Plain net{Parameters(model)};
  const std::vector<double> field = Values(in.scene_field), T = Values(in.T_rig_cam),
                            positions = Values(in.token_positions),
                            stats = Values(in.semidense_stats), grid = Values(in.semidense_grid),
                            voxel_stats = Values(in.voxel_stats);
  const int voxels = V * V * V;
  // Field: 1x1x1 convolution, GroupNorm over each group's channels and all voxels, GELU, then the
  // G^3 average-pooled tokens (V = 2G: each token averages a 2x2x2 block), ordered z, y, x.
  const MatrixXd conv = net.Matrix("field_conv.weight", fd, C);
  MatrixXd y(fd, voxels);
  for (int v = 0; v < voxels; ++v) {
    VectorXd x(C);
    for (int c = 0; c < C; ++c) x[c] = field[c * voxels + v];
    y.col(v) = conv * x;
  }
  const int per_group = fd / o.field_groups;
  for (int g = 0; g < o.field_groups; ++g) {
    const auto block = y.middleRows(g * per_group, per_group);
    const double mean = block.mean();
    const double variance = (block.array() - mean).square().mean();
    y.middleRows(g * per_group, per_group) =
        ((block.array() - mean) / std::sqrt(variance + 1e-5)).matrix();
  }
  const VectorXd gamma = net.Vector("field_norm.weight"), beta = net.Vector("field_norm.bias");
  for (int c = 0; c < fd; ++c)
    for (int v = 0; v < voxels; ++v) y(c, v) = Plain::Gelu(y(c, v) * gamma[c] + beta[c]);
  std::vector<VectorXd> tokens;
  for (int tz = 0; tz < G; ++tz)
    for (int ty = 0; ty < G; ++ty)
      for (int tx = 0; tx < G; ++tx) {
        VectorXd sum = VectorXd::Zero(fd);
        for (int dz = 0; dz < V / G; ++dz)
          for (int dy = 0; dy < V / G; ++dy)
            for (int dx = 0; dx < V / G; ++dx) {
              const int z = tz * V / G + dz, yy = ty * V / G + dy, x = tx * V / G + dx;
              sum += y.col((z * V + yy) * V + x);
            }
        tokens.push_back(sum / std::pow(V / G, 3));
      }
  // Keys and values: projected tokens (keys with their positional encodings), layer-normed.
  std::vector<VectorXd> keys, values;
  for (size_t t = 0; t < tokens.size(); ++t) {
    const VectorXd position = Eigen::Map<const VectorXd>(&positions[3 * t], 3);
    const VectorXd encoded =
        net.Linear("position_proj",
                   net.Linear("position_fc2",
                              Plain::Gelu(net.Linear(
                                  "position_fc1", net.Fourier("position_frequencies", position)))));
    const VectorXd projected = net.Linear("kv_proj", tokens[t]);
    values.push_back(net.LayerNorm("key_value_norm", projected));
    keys.push_back(net.LayerNorm("key_value_norm", projected + encoded));
  }
  const MatrixXd in_proj = net.Matrix("attention.in_proj_weight", 3 * fd, fd);
  const VectorXd in_bias = net.Vector("attention.in_proj_bias");
  const int heads = o.attention_heads, dh = fd / heads;
  std::vector<double> plain;
  for (int q = 0; q < Nq; ++q) {
    // Pose: [t s_t, rows 0-1 of R s_r] -> Fourier features -> MLP.
    const double* M = &T[16 * q];
    const VectorXd log_scales = net.Vector("pose_log_scales");
    const double st = std::exp(log_scales[0]) + 1e-6, sr = std::exp(log_scales[1]) + 1e-6;
    VectorXd pose_in(9);
    pose_in << M[3] * st, M[7] * st, M[11] * st, M[0] * sr, M[1] * sr, M[2] * sr, M[4] * sr,
        M[5] * sr, M[6] * sr;
    const VectorXd pose = net.Linear(
        "pose_fc2", Plain::Gelu(net.Linear("pose_fc1", net.Fourier("pose_frequencies", pose_in))));
    const VectorXd query = net.LayerNorm("query_norm", net.Linear("q_proj", pose));
    // Multi-head attention of the query over the tokens.
    const VectorXd Q = in_proj.topRows(fd) * query + in_bias.head(fd);
    VectorXd attended(fd);
    for (int h = 0; h < heads; ++h) {
      std::vector<double> weights;
      double max_score = -INFINITY;
      for (size_t t = 0; t < tokens.size(); ++t) {
        const VectorXd K = in_proj.middleRows(fd, fd) * keys[t] + in_bias.segment(fd, fd);
        weights.push_back(Q.segment(h * dh, dh).dot(K.segment(h * dh, dh)) / std::sqrt(dh));
        max_score = std::max(max_score, weights.back());
      }
      double total = 0;
      for (double& w : weights) total += (w = std::exp(w - max_score));
      VectorXd head = VectorXd::Zero(dh);
      for (size_t t = 0; t < tokens.size(); ++t) {
        const VectorXd Vt = in_proj.bottomRows(fd) * values[t] + in_bias.tail(fd);
        head += weights[t] / total * Vt.segment(h * dh, dh);
      }
      attended.segment(h * dh, dh) = head;
    }
    VectorXd global = query + net.Linear("attention.out_proj", attended);
    global += net.Linear("mlp_fc2",
                         Plain::Gelu(net.Linear("mlp_fc1", net.LayerNorm("mlp_norm", global))));
    // FiLM from the voxel projection statistics, then GroupNorm(4) over the features.
    const VectorXd film = net.Linear("film", Eigen::Map<const VectorXd>(&voxel_stats[5 * q], 5));
    global = global.cwiseProduct(VectorXd::Ones(fd) + film.head(fd)) + film.tail(fd);
    const int per = fd / 4;
    for (int g = 0; g < 4; ++g) {
      const VectorXd part = global.segment(g * per, per);
      const double mean = part.mean(), variance = (part.array() - mean).square().mean();
      global.segment(g * per, per) = ((part.array() - mean) / std::sqrt(variance + 1e-5)).matrix();
    }
    global = global.cwiseProduct(net.Vector("film_norm.weight")) + net.Vector("film_norm.bias");
    // Semi-dense grid: 3x3 convolution (padding 1), GELU, 3x3 convolution, GELU, 2x2 average
    // pooling (adaptive: overlapping windows when the side is odd), linear.
    const int gc = o.grid_channels;
    const std::vector<double>& w1 = net.p.at("grid_conv1.weight");
    const std::vector<double>& b1 = net.p.at("grid_conv1.bias");
    const std::vector<double>& w2 = net.p.at("grid_conv2.weight");
    const std::vector<double>& b2 = net.p.at("grid_conv2.bias");
    std::vector<double> a(gc * S * S), b(gc * (S - 2) * (S - 2));
    for (int oc = 0; oc < gc; ++oc)
      for (int r = 0; r < S; ++r)
        for (int c = 0; c < S; ++c) {
          double sum = b1[oc];
          for (int ic = 0; ic < 3; ++ic)
            for (int kr = 0; kr < 3; ++kr)
              for (int kc = 0; kc < 3; ++kc) {
                const int rr = r + kr - 1, cc = c + kc - 1;
                if (rr < 0 || rr >= S || cc < 0 || cc >= S) continue;
                sum +=
                    w1[((oc * 3 + ic) * 3 + kr) * 3 + kc] * grid[((q * 3 + ic) * S + rr) * S + cc];
              }
          a[(oc * S + r) * S + c] = Plain::Gelu(sum);
        }
    const int S2 = S - 2;
    for (int oc = 0; oc < gc; ++oc)
      for (int r = 0; r < S2; ++r)
        for (int c = 0; c < S2; ++c) {
          double sum = b2[oc];
          for (int ic = 0; ic < gc; ++ic)
            for (int kr = 0; kr < 3; ++kr)
              for (int kc = 0; kc < 3; ++kc)
                sum += w2[((oc * gc + ic) * 3 + kr) * 3 + kc] * a[(ic * S + r + kr) * S + c + kc];
          b[(oc * S2 + r) * S2 + c] = Plain::Gelu(sum);
        }
    VectorXd pooled(4 * gc);
    for (int oc = 0; oc < gc; ++oc)
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j) {
          const int r0 = i * S2 / 2, r1 = ((i + 1) * S2 + 1) / 2, c0 = j * S2 / 2,
                    c1 = ((j + 1) * S2 + 1) / 2;
          double sum = 0;
          for (int r = r0; r < r1; ++r)
            for (int c = c0; c < c1; ++c) sum += b[(oc * S2 + r) * S2 + c];
          pooled[(oc * 2 + i) * 2 + j] = sum / ((r1 - r0) * (c1 - c0));
        }
    const VectorXd grid_features = net.Linear("grid_fc", pooled);
    // Head: [pose, global, semi-dense statistics, grid] -> MLP -> CORAL logits.
    VectorXd head_in(pose.size() + fd + 5 + grid_features.size());
    head_in << pose, global, Eigen::Map<const VectorXd>(&stats[5 * q], 5), grid_features;
    const VectorXd hidden =
        Plain::Gelu(net.Linear("head_fc2", Plain::Gelu(net.Linear("head_fc1", head_in))));
    const double projected = net.Linear("coral_weight", hidden, /*bias=*/false)[0];
    const VectorXd bias = net.Vector("coral_bias");
    for (int k = 0; k + 1 < o.num_classes; ++k) plain.push_back(projected + bias[k]);
  }
  REQUIRE(network.size() == plain.size());
  for (size_t i = 0; i < plain.size(); ++i) CHECK(network[i] == Approx(plain[i]).margin(1e-4));
}

}  // namespace
}  // namespace nbv::vin
