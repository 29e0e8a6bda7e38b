// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "store/store_reader.h"

namespace nbv::vin {

// A method's ranking of the snippets of one stage of their walks (paper XII.B).
struct StageResult {
  double spearman = 0;
  double best_pick_fraction = 0;
  size_t candidates = 0;
};

// One row of the evaluation table (paper IX): how a method ranks the candidates of a split.
struct MethodResult {
  std::string method;
  double spearman = 0;            // over all valid candidates of the split
  std::optional<double> top3;     // ordinal methods only (model, oracle)
  double best_pick_fraction = 0;  // mean of BestPickFraction over snippets that have one
  size_t candidates = 0;
  // Entity evaluation only: Spearman over the pairs whose candidate sees the entity (RRI_e != 0),
  // where most pairs (views that miss the entity, RRI_e = 0) do not swamp the ranking.
  std::optional<double> spearman_seen;
  // Evaluate only: the same by the snippet's position in its walk, first, middle and last third
  // (snippet index * 3 / the scene's snippet count in the store).
  std::vector<StageResult> by_stage;
};

// Compares on the same candidates: the trained model in run_dir (a run or an ensemble,
// TrainedModel; empty: skipped), a seeded random ranking, a coverage heuristic (mean `unknown`
// evidence of the voxels in the candidate's view cone), a semi-dense emptiness heuristic (the
// empty fraction of its projection grid), and the oracle itself. Throws ConfigError for a missing
// vin_features block or a run whose bins do not match its model.
std::vector<MethodResult> Evaluate(const store::StoreReader& reader,
                                   const std::string& split,
                                   const std::string& run_dir,
                                   uint64_t seed = 0);

// The method names of the entity evaluation's models (the rollout's policy names).
inline constexpr char kSceneModel[] = "vin";
inline constexpr char kEntityModel[] = "vin_entity";

// The same comparison on entity labels (docs/entities.md; a store with the vin_features and
// entities blocks): every (snippet, entity labeled kOk) is one ranking of its valid candidates
// (dataset::EntityTargetsOf) by RRI_e. Methods: the entity model in entity_run_dir ("vin_entity",
// empty: skipped), the scene-level model in scene_run_dir ("vin", whose scores do not depend on
// the entity; empty: skipped), the entity coverage heuristic (oracle::EntityCoverageScores of
// P_t), the scene coverage heuristic, random, and the oracle's RRI_e. Spearman over all (entity,
// candidate) pairs; the best-pick fraction over the rankings that have an improving candidate.
// Throws ConfigError for a store without either block, or a run of the other kind.
std::vector<MethodResult> EvaluateEntities(const store::StoreReader& reader,
                                           const std::string& split,
                                           const std::string& scene_run_dir,
                                           const std::string& entity_run_dir = "",
                                           uint64_t seed = 0);

std::string EvaluationJson(const std::vector<MethodResult>& results, const std::string& split);

}  // namespace nbv::vin
