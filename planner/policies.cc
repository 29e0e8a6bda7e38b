// SPDX-License-Identifier: Apache-2.0
#include "planner/policies.h"

#include "planner/episode.h"
#include "planner/focus.h"
#include "planner/reconstruction_metrics.h"
#include "planner/vin_policy.h"
#include "util/check.h"
#include "util/enum_names.h"
#include "util/errors.h"
#include "util/parallel.h"
#include "util/random.h"
#include "vin/features/view_heuristics.h"

namespace nbv::planner {
namespace {

// Greedy with the exact answer: the RRI of R_{k-1} u P_q against the evaluation region, with P_q
// captured exactly as the step will capture it. With a focus, eq. 51 instead:
// entity_weight * RRI_e + scene_weight * RRI (entities.* weights), RRI_e against the focus region.
class OraclePolicy : public Policy {
 public:
  const std::string& name() const override { return name_; }
  PolicyChoice Choose(const PlannerState& state) override {
    const std::vector<oracle::CandidateRender> renders = state.world.Render(state.T_world_cams);
    const oracle::RriScorer& scorer = state.evaluator.scorer();
    const double before = scorer.before().chamfer();
    const oracle::EntityOptions& weights = state.world.oracle().entities;
    const bool focus = state.focus_evaluator != nullptr;
    const bool scene_term = !focus || weights.scene_weight != 0;
    PolicyChoice choice;
    choice.scores.resize(renders.size());
    ParallelFor(renders.size(), state.world.oracle().num_threads, [&](size_t c) {
      const CapturedPoints captured = state.world.Capture(renders[c], state.capture_seed);
      double scene_rri = 0;
      if (scene_term) {
        const CapturedPoints inside = state.evaluator.region().Select(captured);
        scene_rri = oracle::RelativeReconstructionImprovement(
            before, scorer.After(inside.points_world, &inside.faces).chamfer());
      }
      if (!focus) {
        choice.scores[c] = scene_rri;
        return;
      }
      const CapturedPoints in_focus = state.focus_evaluator->region().Select(captured);
      const oracle::RriScorer& focus_scorer = state.focus_evaluator->scorer();
      const double entity_rri =
          in_focus.size() == 0
              ? 0.0
              : oracle::RelativeReconstructionImprovement(
                    focus_scorer.before().chamfer(),
                    focus_scorer.After(in_focus.points_world, &in_focus.faces).chamfer());
      choice.scores[c] = weights.entity_weight * entity_rri + weights.scene_weight * scene_rri;
    });
    choice.index = ArgMax(choice.scores);
    return choice;
  }

 private:
  std::string name_ = "oracle";
};

// The entity coverage baseline (oracle::EntityCoverageScores) of the focus against R_{k-1}.
class EntityCoveragePolicy : public Policy {
 public:
  const std::string& name() const override { return name_; }
  PolicyChoice Choose(const PlannerState& state) override {
    NBV_CHECK(state.focus != nullptr) << "entity_coverage needs a focus (nbv_rollout --focus)";
    const oracle::RenderOptions& render = state.world.oracle().render;
    PolicyChoice choice;
    choice.scores = oracle::EntityCoverageScores(state.focus->entity,
                                                 state.reconstruction.points_world,
                                                 state.T_world_cams,
                                                 state.world.camera(),
                                                 render.z_near_m,
                                                 render.z_far_m,
                                                 state.world.oracle().num_threads);
    choice.index = ArgMax(choice.scores);
    return choice;
  }

 private:
  std::string name_ = vin::kEntityCoverageBaseline;
};

// nbv_vin eval's coverage baseline: the unobserved space in the view cone (vin::CoverageHeuristic).
class CoveragePolicy : public Policy {
 public:
  explicit CoveragePolicy(const vin::FeatureOptions& features) : features_(features) {}
  const std::string& name() const override { return name_; }
  PolicyChoice Choose(const PlannerState& state) override {
    const vin::SceneField field = vin::ComputeSceneField(state.reconstruction, features_);
    PolicyChoice choice;
    choice.scores = vin::CoverageScores(field.channels.data(),
                                        field.size,
                                        field.half_extent_m,
                                        field.T_world_voxel,
                                        state.T_world_cams);
    choice.index = ArgMax(choice.scores);
    return choice;
  }

 private:
  std::string name_ = vin::kCoverageBaseline;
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
    choice.scores = vin::SemidenseEmptinessScores(features.semidense_stats);
    choice.index = ArgMax(choice.scores);
    return choice;
  }

 private:
  std::string name_ = vin::kSemidenseEmptinessBaseline;
  vin::FeatureOptions features_;
};

class RandomPolicy : public Policy {
 public:
  const std::string& name() const override { return name_; }
  PolicyChoice Choose(const PlannerState& state) override {
    Rng rng(state.seed);
    PolicyChoice choice;
    choice.scores = vin::RandomScores(state.T_world_cams.size(), &rng);
    choice.index = ArgMax(choice.scores);
    return choice;
  }

 private:
  std::string name_ = vin::kRandomBaseline;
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

namespace {

enum class PolicyKind {
  kOracle,
  kVin,
  kCoverage,
  kSemidenseEmptiness,
  kRandom,
  kEntityCoverage,
  kVinEntity
};

const EnumNames<PolicyKind>& PolicyKindNames() {
  static const EnumNames<PolicyKind> kNames(
      "policy",
      {{PolicyKind::kOracle, "oracle"},
       {PolicyKind::kVin, "vin"},
       {PolicyKind::kCoverage, vin::kCoverageBaseline},
       {PolicyKind::kSemidenseEmptiness, vin::kSemidenseEmptinessBaseline},
       {PolicyKind::kRandom, vin::kRandomBaseline},
       {PolicyKind::kEntityCoverage, vin::kEntityCoverageBaseline},
       {PolicyKind::kVinEntity, "vin_entity"}});
  return kNames;
}

}  // namespace

const std::vector<std::string>& PolicyNames() {
  static const std::vector<std::string> kNames = PolicyKindNames().Names();
  return kNames;
}

std::unique_ptr<Policy> MakePolicy(const std::string& name, const PolicyOptions& options) {
  switch (PolicyKindNames().Parse(name)) {
    case PolicyKind::kOracle:
      return std::make_unique<OraclePolicy>();
    case PolicyKind::kVin:
      return MakeVinPolicy(options, false);
    case PolicyKind::kCoverage:
      return std::make_unique<CoveragePolicy>(options.features);
    case PolicyKind::kSemidenseEmptiness:
      return std::make_unique<SemidenseEmptinessPolicy>(options.features);
    case PolicyKind::kRandom:
      return std::make_unique<RandomPolicy>();
    case PolicyKind::kEntityCoverage:
      return std::make_unique<EntityCoveragePolicy>();
    case PolicyKind::kVinEntity:
      return MakeVinPolicy(options, true);
  }
  NBV_CHECK(false) << "a policy kind without a constructor";
  return nullptr;
}

}  // namespace nbv::planner
