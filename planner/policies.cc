// SPDX-License-Identifier: Apache-2.0
#include "planner/policies.h"

#include "planner/episode.h"
#include "planner/metrics.h"
#include "planner/vin_policy.h"
#include "util/errors.h"
#include "util/parallel.h"
#include "util/random.h"
#include "vin/view_heuristics.h"

namespace nbv::planner {
namespace {

// Greedy with the exact answer: the RRI of R_{k-1} u P_q against the evaluation region, with P_q
// captured exactly as the step will capture it.
class OraclePolicy : public Policy {
 public:
  const std::string& name() const override { return name_; }
  PolicyChoice Choose(const PlannerState& state) override {
    const std::vector<oracle::CandidateRender> renders = state.world.Render(state.T_world_cams);
    const oracle::RriScorer& scorer = state.evaluator.scorer();
    const double before = scorer.before().chamfer();
    PolicyChoice choice;
    choice.scores.resize(renders.size());
    ParallelFor(renders.size(), state.world.oracle().num_threads, [&](size_t c) {
      const CapturedPoints inside =
          state.evaluator.region().Select(state.world.Capture(renders[c], state.capture_seed));
      choice.scores[c] = oracle::RelativeReconstructionImprovement(
          before, scorer.After(inside.points_world, &inside.faces).chamfer());
    });
    choice.index = ArgMax(choice.scores);
    return choice;
  }

 private:
  std::string name_ = "oracle";
};

// nbv_vin eval's coverage baseline: the unobserved space in the view cone (vin::CoverageHeuristic).
class CoveragePolicy : public Policy {
 public:
  explicit CoveragePolicy(const vin::FeatureOptions& features) : features_(features) {}
  const std::string& name() const override { return name_; }
  PolicyChoice Choose(const PlannerState& state) override {
    const vin::SceneField field = vin::ComputeSceneField(state.reconstruction, features_);
    PolicyChoice choice;
    for (const geometry::Rigid3d& T_world_cam : state.T_world_cams) {
      choice.scores.push_back(vin::CoverageHeuristic(field.channels.data(),
                                                     field.size,
                                                     field.half_extent_m,
                                                     field.T_world_voxel,
                                                     T_world_cam));
    }
    choice.index = ArgMax(choice.scores);
    return choice;
  }

 private:
  std::string name_ = "coverage";
  vin::FeatureOptions features_;
};

// nbv_vin eval's semi-dense emptiness baseline: the empty share of R's projection grid.
class SemidenseEmptinessPolicy : public Policy {
 public:
  explicit SemidenseEmptinessPolicy(const vin::FeatureOptions& features) : features_(features) {}
  const std::string& name() const override { return name_; }
  PolicyChoice Choose(const PlannerState& state) override {
    // The features' own projection statistics (the same P_max subset as the stored ones).
    const vin::SnippetFeatures features = vin::ComputeSnippetFeatures(
        state.reconstruction, state.T_world_cams, state.world.camera(), features_);
    PolicyChoice choice;
    for (const std::array<float, 5>& stats : features.semidense_stats)
      choice.scores.push_back(stats[1]);
    choice.index = ArgMax(choice.scores);
    return choice;
  }

 private:
  std::string name_ = "semidense_emptiness";
  vin::FeatureOptions features_;
};

class RandomPolicy : public Policy {
 public:
  const std::string& name() const override { return name_; }
  PolicyChoice Choose(const PlannerState& state) override {
    Rng rng(state.seed);
    PolicyChoice choice;
    for (size_t c = 0; c < state.T_world_cams.size(); ++c) choice.scores.push_back(rng.Uniform());
    choice.index = ArgMax(choice.scores);
    return choice;
  }

 private:
  std::string name_ = "random";
};

}  // namespace

int ArgMax(const std::vector<double>& scores) {
  int best = -1;
  for (size_t i = 0; i < scores.size(); ++i) {
    if (best < 0 || scores[i] > scores[best]) best = static_cast<int>(i);
  }
  return best;
}

int VinPick(int best_valid_index, const std::vector<double>& expected_score) {
  return best_valid_index >= 0 ? best_valid_index : ArgMax(expected_score);
}

const std::vector<std::string>& PolicyNames() {
  static const std::vector<std::string> kNames = {
      "oracle", "vin", "coverage", "semidense_emptiness", "random"};
  return kNames;
}

std::unique_ptr<Policy> MakePolicy(const std::string& name, const PolicyOptions& options) {
  if (name == "oracle") return std::make_unique<OraclePolicy>();
  if (name == "vin") return MakeVinPolicy(options);
  if (name == "coverage") return std::make_unique<CoveragePolicy>(options.features);
  if (name == "semidense_emptiness")
    return std::make_unique<SemidenseEmptinessPolicy>(options.features);
  if (name == "random") return std::make_unique<RandomPolicy>();
  std::string known;
  for (const std::string& n : PolicyNames()) known += (known.empty() ? "" : ", ") + n;
  throw ConfigError("unknown policy '" + name + "' (known: " + known + ")");
}

}  // namespace nbv::planner
