// SPDX-License-Identifier: Apache-2.0
#include "vin/vin_evaluation.h"

#include <Eigen/Core>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "oracle/rri_binning.h"
#include "util/atomic_file.h"
#include "util/errors.h"
#include "util/random.h"
#include "vin/metrics.h"
#include "vin/vin_training.h"

namespace nbv::vin {
namespace {

constexpr double kViewHalfAngleDeg = 50.0;  // about the 120 px pinhole's half field of view
constexpr double kViewRangeM = 4.0;

// Mean `unknown` evidence of the scene-field voxels in the candidate's view cone (every 2nd voxel).
double CoverageHeuristic(const torch::Tensor& field,
                         double half_extent_m,
                         const torch::Tensor& T_world_voxel34,
                         const torch::Tensor& T_world_cam34) {
  const auto voxel = T_world_voxel34.accessor<double, 2>();
  const auto cam = T_world_cam34.accessor<double, 2>();
  const int n = static_cast<int>(field.size(1));
  const torch::Tensor unknown_channel = field[3].contiguous();
  const auto unknown = unknown_channel.accessor<float, 3>();
  const double h = half_extent_m, cell = 2.0 * h / n,
               min_cos = std::cos(kViewHalfAngleDeg * M_PI / 180.0);
  const Eigen::Vector3d centre(cam[0][3], cam[1][3], cam[2][3]),
      axis(cam[0][2], cam[1][2], cam[2][2]);
  double sum = 0;
  int count = 0;
  for (int z = 0; z < n; z += 2) {
    for (int y = 0; y < n; y += 2) {
      for (int x = 0; x < n; x += 2) {
        const Eigen::Vector3d v(-h + (x + 0.5) * cell, (y + 0.5) * cell, -h + (z + 0.5) * cell);
        Eigen::Vector3d w;
        for (int r = 0; r < 3; ++r)
          w[r] = voxel[r][0] * v.x() + voxel[r][1] * v.y() + voxel[r][2] * v.z() + voxel[r][3];
        const Eigen::Vector3d ray = w - centre;
        const double length = ray.norm();
        if (length > kViewRangeM || length < 1e-6 || ray.dot(axis) < min_cos * length) continue;
        sum += unknown[z][y][x];
        ++count;
      }
    }
  }
  return count > 0 ? sum / count : 0.0;
}

}  // namespace

std::vector<MethodResult> Evaluate(const store::StoreReader& reader,
                                   const std::string& split,
                                   const std::string& run_dir,
                                   uint64_t seed) {
  std::vector<size_t> positions = reader.Split(split);
  if (positions.empty()) throw ConfigError(reader.directory() + ": split '" + split + "' is empty");
  std::optional<oracle::RriBinner> binner;
  VinModel model{nullptr};
  // Without a run the heuristics read the features at the store's own grid.
  RunShape shape = RunShape::Of(FeatureOptions{}, VinModelOptions{});
  shape.grid_size =
      static_cast<int>(reader.Load(positions.front()).Array("vin_scene_field").shape.at(1));
  if (!run_dir.empty()) {
    TrainedRun run = LoadTrainedRun(run_dir);
    model = run.model;
    binner = std::move(run.bins);
    shape = run.shape;
  }
  const oracle::RriBinner labels_binner = binner ? *binner : oracle::RriBinner::Fit({0.0, 1.0}, 15);
  std::map<std::string, std::vector<double>> scores;
  std::map<std::string, std::vector<double>> picks;
  std::vector<double> rris;
  std::vector<float> probabilities;
  std::vector<int> labels;
  Rng rng(seed);
  torch::NoGradGuard no_grad;
  for (const size_t position : positions) {
    const store::LoadedSample sample = reader.Load(position);
    const VinExample example = LoadExample(reader, sample, labels_binner, shape);
    const torch::Tensor mask = example.valid.reshape({-1});
    const torch::Tensor rri = example.rri.reshape({-1}).index({mask}).to(torch::kDouble);
    if (rri.numel() == 0) continue;
    std::vector<double> snippet_rri(rri.data_ptr<double>(), rri.data_ptr<double>() + rri.numel());
    rris.insert(rris.end(), snippet_rri.begin(), snippet_rri.end());
    std::map<std::string, std::vector<double>> snippet_scores;
    snippet_scores["oracle"] = snippet_rri;
    for (size_t c = 0; c < snippet_rri.size(); ++c)
      snippet_scores["random"].push_back(rng.Uniform());
    const torch::Tensor stats = example.inputs.semidense_stats.reshape({-1, 5}).index({mask});
    const torch::Tensor field = example.inputs.scene_field[0];
    const NpyArray voxel_array = sample.Array("vin_T_world_voxel"),
                   cams_array = sample.Array("candidates_T_world_cam");
    const torch::Tensor voxel =
        torch::from_blob(const_cast<char*>(voxel_array.data.data()), {3, 4}, torch::kDouble)
            .clone();
    const torch::Tensor cams =
        torch::from_blob(
            const_cast<char*>(cams_array.data.data()), {cams_array.shape[0], 3, 4}, torch::kDouble)
            .clone()
            .index({mask});
    for (int64_t c = 0; c < stats.size(0); ++c) {
      snippet_scores["semidense_emptiness"].push_back(stats[c][1].item<double>());
      snippet_scores["coverage"].push_back(
          CoverageHeuristic(field, shape.half_extent_m, voxel, cams[c]));
    }
    if (model) {
      const VinOutputs out = model->forward(example.inputs);
      const torch::Tensor expected =
          out.expected_normalized.reshape({-1}).index({mask}).to(torch::kDouble).contiguous();
      snippet_scores["model"].assign(expected.data_ptr<double>(),
                                     expected.data_ptr<double>() + expected.numel());
      const torch::Tensor p =
          out.probabilities.reshape({-1, binner->num_classes}).index({mask}).contiguous();
      probabilities.insert(
          probabilities.end(), p.data_ptr<float>(), p.data_ptr<float>() + p.numel());
      const torch::Tensor y = example.labels.reshape({-1}).index({mask});
      for (int64_t c = 0; c < y.numel(); ++c)
        labels.push_back(static_cast<int>(y[c].item<int64_t>()));
    }
    for (const auto& [method, values] : snippet_scores) {
      scores[method].insert(scores[method].end(), values.begin(), values.end());
      if (const auto fraction = BestPickFraction(values, snippet_rri))
        picks[method].push_back(*fraction);
    }
  }
  std::vector<MethodResult> results;
  for (const std::string method :
       {"model", "random", "coverage", "semidense_emptiness", "oracle"}) {
    if (scores.count(method) == 0) continue;
    MethodResult result;
    result.method = method;
    result.spearman = Spearman(scores[method], rris);
    double total = 0;
    for (const double p : picks[method]) total += p;
    result.best_pick_fraction = picks[method].empty() ? NAN : total / picks[method].size();
    result.candidates = rris.size();
    if (method == "model")
      result.top3 = TopKAccuracy(probabilities, labels, binner->num_classes, 3);
    if (method == "oracle" && binner) result.top3 = 1.0;
    results.push_back(result);
  }
  return results;
}

std::string EvaluationJson(const std::vector<MethodResult>& results, const std::string& split) {
  nlohmann::json table = nlohmann::json::array();
  for (const MethodResult& r : results) {
    table.push_back({{"method", r.method},
                     {"spearman", r.spearman},
                     {"top3_accuracy", r.top3 ? nlohmann::json(*r.top3) : nlohmann::json(nullptr)},
                     {"best_pick_fraction", r.best_pick_fraction},
                     {"candidates", r.candidates}});
  }
  return nlohmann::json{{"split", split}, {"methods", table}}.dump(2);
}

}  // namespace nbv::vin
