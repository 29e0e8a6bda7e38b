// SPDX-License-Identifier: Apache-2.0
#include "planner/vin_policy.h"

#include "planner/episode.h"
#include "planner/focus.h"
#include "util/check.h"
#include "util/errors.h"
#include "vin/net/vin_scorer.h"

namespace nbv::planner {
namespace {

std::string RunDir(const PolicyOptions& options, bool entity) {
  if (entity)
    return options.vin_entity_run_dir.empty() ? vin::DefaultEntityModelDir()
                                              : options.vin_entity_run_dir;
  return options.vin_run_dir.empty() ? vin::DefaultModelDir() : options.vin_run_dir;
}

// `vin` scores with a scene model; `vin_entity` with an entity model, for the episode's focus.
class VinPolicy : public Policy {
 public:
  VinPolicy(const PolicyOptions& options, bool entity)
      : name_(entity ? "vin_entity" : "vin"), scorer_(RunDir(options, entity), options.features) {
    if (scorer_.entity_model() != entity) {
      throw ConfigError(RunDir(options, entity) + (entity
                                                       ? " is a scene model: vin_entity needs an "
                                                         "entity model (nbv_vin train --set "
                                                         "target=entity)"
                                                       : " is an entity model: vin needs a "
                                                         "scene model"));
    }
    vin::ConfigureCpuRuntime(options.features.num_threads);  // as vin_scorer does
  }
  const std::string& name() const override { return name_; }
  PolicyChoice Choose(const PlannerState& state) override {
    NBV_CHECK(!scorer_.entity_model() || state.focus != nullptr)
        << "vin_entity needs a focus (nbv_rollout --focus)";
    const vin::CandidateScores scores =
        scorer_.Score(state.reconstruction,
                      state.candidates.T_world_reference,
                      state.T_world_cams,
                      state.world.camera(),
                      scorer_.entity_model() ? &state.focus->entity : nullptr);
    PolicyChoice choice;
    choice.scores.assign(scores.expected_score.begin(), scores.expected_score.end());
    choice.index = VinPick(scores.best_index, choice.scores);
    return choice;
  }

 private:
  std::string name_;
  vin::VinScorer scorer_;
};

}  // namespace

std::unique_ptr<Policy> MakeVinPolicy(const PolicyOptions& options, bool entity) {
  return std::make_unique<VinPolicy>(options, entity);
}

void AddVinScores(const PolicyOptions& options,
                  const aria::Snippet& snippet,
                  const oracle::CandidateSet& candidates,
                  const geometry::CameraModel& camera,
                  viz::ViewerData* data) {
  vin::VinScorer scorer(options.vin_run_dir.empty() ? vin::DefaultModelDir() : options.vin_run_dir,
                        options.features);
  const vin::CandidateScores scores =
      scorer.Score(snippet, candidates.T_world_reference, candidates.KeptPoses(), camera);
  data->vin_model = scorer.model_id();
  const size_t classes = scores.expected_score.empty()
                             ? 0
                             : scores.probabilities.size() / scores.expected_score.size();
  for (viz::ViewerCandidate& c : data->candidates) {
    if (!c.kept) continue;
    const auto k = static_cast<size_t>(c.kept_index);
    NBV_CHECK(k < scores.expected_score.size())
        << "VIN scores for " << scores.expected_score.size() << " candidates, kept index " << k;
    c.vin_expected_score = scores.expected_score[k];
    c.vin_rri = scores.expected_rri[k];
    c.vin_probabilities.assign(scores.probabilities.begin() + k * classes,
                               scores.probabilities.begin() + (k + 1) * classes);
    if (static_cast<int>(k) == scores.best_index) data->vin_pick = c.shell_index;
  }
}

}  // namespace nbv::planner
