// SPDX-License-Identifier: Apache-2.0
#include "vin/training/vin_evaluation.h"

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "aria/snippet.h"
#include "dataset/labeled_sample.h"
#include "dataset/train_bins.h"
#include "oracle/entity_labels.h"
#include "oracle/rri_binning.h"
#include "util/atomic_file.h"
#include "util/errors.h"
#include "util/random.h"
#include "vin/features/ranking_metrics.h"
#include "vin/features/view_heuristics.h"
#include "vin/net/trained_model.h"
#include "vin/training/vin_training.h"

namespace nbv::vin {
namespace {

// Every method's scores of the same rankings (a snippet's candidates, or an entity's), pooled, and
// each ranking's best-pick fraction.
struct Rankings {
  std::map<std::string, std::vector<double>> scores, picks;
  std::vector<double> truth;

  void Add(const std::map<std::string, std::vector<double>>& ranking,
           const std::vector<double>& ranking_truth) {
    truth.insert(truth.end(), ranking_truth.begin(), ranking_truth.end());
    for (const auto& [method, values] : ranking) {
      scores[method].insert(scores[method].end(), values.begin(), values.end());
      if (const auto fraction = BestPickFraction(values, ranking_truth))
        picks[method].push_back(*fraction);
    }
  }
  // Spearman over all pairs and the mean best-pick fraction; nullopt for a method never scored.
  std::optional<MethodResult> Result(const std::string& method) const {
    if (scores.count(method) == 0) return std::nullopt;
    MethodResult result;
    result.method = method;
    result.spearman = Spearman(scores.at(method), truth);
    const auto p = picks.find(method);
    double total = 0;
    if (p != picks.end()) {
      for (const double fraction : p->second) total += fraction;
    }
    result.best_pick_fraction =
        p == picks.end() || p->second.empty() ? NAN : total / p->second.size();
    result.candidates = truth.size();
    return result;
  }
};

// The model's expected scores of the valid candidates (`mask`).
std::vector<double> ModelScores(TrainedModel& model,
                                const VinExample& example,
                                const torch::Tensor& mask,
                                Prediction* outputs) {
  *outputs = model.Predict(example.inputs);
  const torch::Tensor expected =
      outputs->expected_normalized.reshape({-1}).index({mask}).to(torch::kDouble).contiguous();
  return {expected.data_ptr<double>(), expected.data_ptr<double>() + expected.numel()};
}

}  // namespace

std::vector<MethodResult> Evaluate(const store::StoreReader& reader,
                                   const std::string& split,
                                   const std::string& run_dir,
                                   uint64_t seed) {
  std::vector<size_t> positions = reader.Split(split);
  if (positions.empty()) throw ConfigError(reader.directory() + ": split '" + split + "' is empty");
  std::optional<TrainedModel> model;
  // Without a run the heuristics read the features at the store's own grid.
  RunShape shape = StoreRunShape(reader, positions.front(), VinModelOptions{});
  if (!run_dir.empty()) {
    model.emplace(run_dir);
    shape = model->shape();
  }
  const oracle::RriBinner labels_binner =
      model ? model->bins() : oracle::RriBinner::Fit({0.0, 1.0}, 15);
  Rankings rankings;
  std::array<Rankings, 3> stages;          // first, middle and last third of each walk
  std::map<std::string, int> walk_length;  // per scene, its last recorded snippet index + 1
  for (const store::IndexRecord& record : reader.records()) {
    if (record.snippet_id >= 0 && record.snippet_id < aria::kEpisodeIndexStride) {
      int& length = walk_length[record.scene_id];
      length = std::max(length, record.snippet_id + 1);
    }
  }
  std::vector<float> probabilities;
  std::vector<int> labels;
  Rng rng(seed);
  torch::NoGradGuard no_grad;
  for (const size_t position : positions) {
    const store::LoadedSample sample = reader.Load(position);
    const VinExample example = LoadExample(reader, sample, labels_binner, shape);
    const torch::Tensor mask = example.valid.reshape({-1}).contiguous();
    const torch::Tensor rri = example.rri.reshape({-1}).index({mask}).to(torch::kDouble);
    if (rri.numel() == 0) continue;
    std::vector<double> snippet_rri(rri.data_ptr<double>(), rri.data_ptr<double>() + rri.numel());
    std::map<std::string, std::vector<double>> snippet_scores;
    snippet_scores["oracle"] = snippet_rri;
    snippet_scores[kRandomBaseline] = RandomScores(snippet_rri.size(), &rng);
    const torch::Tensor stats =
        example.inputs.semidense_stats.reshape({-1, ProjectionStats::kCount})
            .index({mask})
            .contiguous();
    std::vector<std::array<float, ProjectionStats::kCount>> valid_stats(stats.size(0));
    std::copy_n(stats.data_ptr<float>(), stats.numel(), valid_stats.front().data());
    snippet_scores[kSemidenseEmptinessBaseline] = SemidenseEmptinessScores(valid_stats);
    const torch::Tensor field = example.inputs.scene_field[0].contiguous();
    std::vector<geometry::Rigid3d> valid_cams;
    const bool* valid = mask.data_ptr<bool>();
    for (int64_t c = 0; c < mask.numel(); ++c) {
      if (valid[c]) valid_cams.push_back(example.T_world_cams.at(static_cast<size_t>(c)));
    }
    snippet_scores[kCoverageBaseline] = CoverageScores(field.data_ptr<float>(),
                                                       static_cast<int>(field.size(1)),
                                                       shape.half_extent_m,
                                                       example.T_world_voxel,
                                                       valid_cams);
    if (model) {
      Prediction out;
      snippet_scores["model"] = ModelScores(*model, example, mask, &out);
      const torch::Tensor p =
          out.probabilities.reshape({-1, labels_binner.num_classes}).index({mask}).contiguous();
      probabilities.insert(
          probabilities.end(), p.data_ptr<float>(), p.data_ptr<float>() + p.numel());
    }
    const torch::Tensor y = example.labels.reshape({-1}).index({mask});
    for (int64_t c = 0; c < y.numel(); ++c)
      labels.push_back(static_cast<int>(y[c].item<int64_t>()));
    rankings.Add(snippet_scores, snippet_rri);
    const store::IndexRecord& record = reader.records()[position];
    if (const auto length = walk_length.find(record.scene_id);
        length != walk_length.end() && record.snippet_id < aria::kEpisodeIndexStride) {
      const int64_t stage = 3 * static_cast<int64_t>(record.snippet_id) / length->second;
      stages[static_cast<size_t>(std::clamp<int64_t>(stage, 0, 2))].Add(snippet_scores,
                                                                        snippet_rri);
    }
  }
  const std::vector<double>& rris = rankings.truth;
  std::vector<MethodResult> results;
  for (const std::string method :
       {"model", kRandomBaseline, kCoverageBaseline, kSemidenseEmptinessBaseline, "oracle"}) {
    std::optional<MethodResult> scored = rankings.Result(method);
    if (!scored) continue;
    MethodResult& result = *scored;
    for (const Rankings& stage : stages) {
      const std::optional<MethodResult> in_stage = stage.Result(method);
      if (in_stage) {
        result.by_stage.push_back(
            {in_stage->spearman, in_stage->best_pick_fraction, in_stage->candidates});
      } else {
        result.by_stage.push_back({NAN, NAN, 0});
      }
    }
    // Top-3 bin accuracy (eq. 49) for the methods that predict bins: the model's class
    // probabilities, and the oracle's own bin (its exact RRI binned, as one-hot probabilities).
    if (method == "model")
      result.top3 = TopKAccuracy(probabilities, labels, labels_binner.num_classes, 3);
    if (method == "oracle" && model) {
      std::vector<float> own(labels.size() * labels_binner.num_classes, 0.0f);
      for (size_t i = 0; i < rris.size(); ++i)
        own[i * labels_binner.num_classes + static_cast<size_t>(labels_binner.Label(rris[i]))] =
            1.0f;
      result.top3 = TopKAccuracy(own, labels, labels_binner.num_classes, 3);
    }
    results.push_back(result);
  }
  return results;
}

std::vector<MethodResult> EvaluateEntities(const store::StoreReader& reader,
                                           const std::string& split,
                                           const std::string& scene_run_dir,
                                           const std::string& entity_run_dir,
                                           uint64_t seed) {
  std::vector<size_t> positions = reader.Split(split);
  if (positions.empty()) throw ConfigError(reader.directory() + ": split '" + split + "' is empty");
  const std::vector<std::string>& blocks = reader.blocks();
  if (std::find(blocks.begin(), blocks.end(), "entities") == blocks.end())
    throw ConfigError(reader.directory() +
                      ": no entities block (nbv_label --store-blocks vin_features,entities "
                      "with entities.* set)");
  std::optional<TrainedModel> scene_run, entity_run;
  RunShape shape = StoreRunShape(reader, positions.front(), VinModelOptions{});
  if (!scene_run_dir.empty()) {
    scene_run.emplace(scene_run_dir);
    if (scene_run->shape().entity_model())
      throw ConfigError(scene_run_dir + " is an entity model (give it as the entity model)");
    shape = scene_run->shape();
  }
  if (!entity_run_dir.empty()) {
    entity_run.emplace(entity_run_dir);
    if (!entity_run->shape().entity_model())
      throw ConfigError(entity_run_dir +
                        " is a scene model, not an entity model (its config.json "
                        "shape has no entity_features)");
  }
  const oracle::RriBinner labels_binner =
      scene_run ? scene_run->bins() : oracle::RriBinner::Fit({0.0, 1.0}, 15);
  const oracle::RenderOptions render;
  Rankings rankings;
  std::vector<float> entity_probabilities;  // the entity model's, for its top-3 on its own bins
  std::vector<int> entity_labels;
  Rng rng(seed);
  torch::NoGradGuard no_grad;
  for (const size_t position : positions) {
    const store::LoadedSample sample = reader.Load(position);
    const VinExample example = LoadExample(reader, sample, labels_binner, shape);
    const dataset::LabeledSnippet labeled = dataset::ReadLabeledSample(sample);
    const std::vector<dataset::EntityTargets> targets = dataset::EntityTargetsOf(labeled);
    if (targets.empty()) continue;
    std::vector<double> scene_scores;
    if (scene_run) {
      Prediction out;
      scene_scores = ModelScores(*scene_run, example, example.valid.reshape({-1}), &out);
    }
    const bool* scene_valid = example.valid.data_ptr<bool>();
    const torch::Tensor field = example.inputs.scene_field[0].contiguous();
    for (const dataset::EntityTargets& target : targets) {
      // The entity's targets; the scene-level scores are of the scene-valid candidates, a
      // superset (a candidate valid for the scene is valid for every entity).
      std::vector<double> entity_rri, scene_model;
      std::vector<geometry::Rigid3d> cams;
      size_t scene_index = 0;
      for (size_t c = 0; c < target.rri.size(); ++c) {
        if (target.valid[c]) {
          entity_rri.push_back(target.rri[c]);
          cams.push_back(example.T_world_cams.at(c));
          if (scene_run) scene_model.push_back(scene_scores.at(scene_index));
        }
        if (scene_valid[c]) ++scene_index;
      }
      if (entity_rri.empty()) continue;
      std::map<std::string, std::vector<double>> ranking;
      ranking["oracle"] = entity_rri;
      ranking[kRandomBaseline] = RandomScores(entity_rri.size(), &rng);
      ranking[kCoverageBaseline] = CoverageScores(field.data_ptr<float>(),
                                                  static_cast<int>(field.size(1)),
                                                  shape.half_extent_m,
                                                  example.T_world_voxel,
                                                  cams);
      ranking[kEntityCoverageBaseline] =
          oracle::EntityCoverageScores(labeled.labels.entities[target.entity].entity,
                                       labeled.snippet.points_world,
                                       cams,
                                       labeled.camera,
                                       render.z_near_m,
                                       render.z_far_m,
                                       1);
      if (scene_run) ranking[kSceneModel] = scene_model;
      if (entity_run) {
        const VinExample conditioned = LoadExample(reader,
                                                   sample,
                                                   entity_run->bins(),
                                                   entity_run->shape(),
                                                   nullptr,
                                                   static_cast<int>(target.entity));
        const torch::Tensor mask = conditioned.valid.reshape({-1}).contiguous();
        Prediction out;
        ranking[kEntityModel] = ModelScores(*entity_run, conditioned, mask, &out);
        const torch::Tensor p = out.probabilities.reshape({-1, entity_run->bins().num_classes})
                                    .index({mask})
                                    .contiguous();
        entity_probabilities.insert(
            entity_probabilities.end(), p.data_ptr<float>(), p.data_ptr<float>() + p.numel());
        for (const double r : entity_rri) entity_labels.push_back(entity_run->bins().Label(r));
      }
      rankings.Add(ranking, entity_rri);
    }
  }
  const std::vector<double>& rris = rankings.truth;
  if (rris.empty()) throw ConfigError(reader.directory() + ": no entity labels in split " + split);
  std::vector<MethodResult> results;
  for (const std::string& method : {std::string(kEntityModel),
                                    std::string(kSceneModel),
                                    std::string(kRandomBaseline),
                                    std::string(kCoverageBaseline),
                                    std::string(kEntityCoverageBaseline),
                                    std::string("oracle")}) {
    std::optional<MethodResult> result = rankings.Result(method);
    if (!result) continue;
    std::vector<double> seen_scores, seen_rris;
    for (size_t i = 0; i < rris.size(); ++i) {
      if (rris[i] == 0.0) continue;
      seen_scores.push_back(rankings.scores.at(method)[i]);
      seen_rris.push_back(rris[i]);
    }
    result->spearman_seen = Spearman(seen_scores, seen_rris);
    if (method == kEntityModel)
      result->top3 =
          TopKAccuracy(entity_probabilities, entity_labels, entity_run->bins().num_classes, 3);
    results.push_back(*result);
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
    if (r.spearman_seen) table.back()["spearman_seen"] = *r.spearman_seen;
    if (!r.by_stage.empty()) {
      nlohmann::json stages = nlohmann::json::array();
      const char* names[] = {"first third", "middle third", "last third"};
      for (size_t s = 0; s < r.by_stage.size(); ++s) {
        const StageResult& stage = r.by_stage[s];
        stages.push_back({{"stage", names[s]},
                          {"spearman", stage.spearman},
                          {"best_pick_fraction", stage.best_pick_fraction},
                          {"candidates", stage.candidates}});
      }
      table.back()["by_stage"] = stages;
    }
  }
  return nlohmann::json{{"split", split}, {"methods", table}}.dump(2);
}

}  // namespace nbv::vin
