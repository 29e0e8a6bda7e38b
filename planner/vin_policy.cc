// SPDX-License-Identifier: Apache-2.0
#include "planner/vin_policy.h"

#include "planner/episode.h"
#include "vin/vin_scorer.h"

namespace nbv::planner {
namespace {

class VinPolicy : public Policy {
 public:
  explicit VinPolicy(const PolicyOptions& options)
      : scorer_(options.vin_run_dir.empty() ? vin::DefaultModelDir() : options.vin_run_dir,
                options.features) {
    vin::ConfigureCpuRuntime(options.features.num_threads);  // as vin_scorer does
  }
  const std::string& name() const override { return name_; }
  PolicyChoice Choose(const PlannerState& state) override {
    const vin::CandidateScores scores = scorer_.Score(state.reconstruction,
                                                      state.candidates.T_world_reference,
                                                      state.T_world_cams,
                                                      state.world.camera());
    PolicyChoice choice;
    choice.scores.assign(scores.expected_score.begin(), scores.expected_score.end());
    choice.index = VinPick(scores.best_index, choice.scores);
    return choice;
  }

 private:
  std::string name_ = "vin";
  vin::VinScorer scorer_;
};

}  // namespace

std::unique_ptr<Policy> MakeVinPolicy(const PolicyOptions& options) {
  return std::make_unique<VinPolicy>(options);
}

}  // namespace nbv::planner
