// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "aria/snippetizer.h"
#include "geometry/camera_model.h"
#include "geometry/rigid3d.h"
#include "oracle/candidate_generator.h"
#include "vin/features/vin_features.h"

namespace nbv::planner {

class EpisodeWorld;
class ReconstructionEvaluator;
struct Focus;

// What a policy sees when it picks the view of step k (1-based).
struct PlannerState {
  // R_{k-1} as a snippet: every point so far with its per-point fields, and the episode's last
  // frames_per_snippet rig poses (the start snippet's, then one per step taken).
  const aria::Snippet& reconstruction;
  const oracle::CandidateSet& candidates;
  const std::vector<geometry::Rigid3d>& T_world_cams;  // the kept candidates, in draw order
  const EpisodeWorld& world;                           // renderer, capture and camera
  const ReconstructionEvaluator& evaluator;            // R_{k-1} against the evaluation region
  int step = 1;
  uint64_t seed = 0;          // this episode and step's seed, for policies that draw
  uint64_t capture_seed = 0;  // the seed the step's capture uses (EpisodeWorld::Capture)
  // With a focus: the entity, and R_{k-1} against its region (both nullptr without one).
  const Focus* focus = nullptr;
  const ReconstructionEvaluator* focus_evaluator = nullptr;
};

struct PolicyChoice {
  int index = -1;              // into T_world_cams; -1 only when there is none
  std::vector<double> scores;  // the policy's score of every candidate (higher is better)
};

// One way of choosing the next view. Choose() must be deterministic for a state (its seed
// included) and give the same choice for any thread count. Adding a policy is one class, one
// entry in the policy name table and one case in MakePolicy (policies.cc).
class Policy {
 public:
  virtual ~Policy() = default;
  virtual const std::string& name() const = 0;
  virtual PolicyChoice Choose(const PlannerState& state) = 0;
};

// The first candidate of highest score (draw order breaks ties), or -1 for no candidate.
int ArgMax(const std::vector<double>& scores);

// The VIN policy's pick from the scorer's output: its best valid candidate, else (none valid) the
// highest expected score. One rule for the vin policy and view_executor (which reads
// nbv/vin_scores).
int VinPick(int best_valid_index, const std::vector<double>& expected_score);

// What the policies need beyond the state.
struct PolicyOptions {
  std::string vin_run_dir;  // empty: the committed default model (vin::DefaultModelDir())
  // vin_entity's entity model; empty: the committed one (vin::DefaultEntityModelDir()).
  std::string vin_entity_run_dir;
  vin::FeatureOptions features;  // features of the vin, coverage and semidense_emptiness policies
};

// The names MakePolicy knows: oracle, vin, coverage, semidense_emptiness, random, and
// entity_coverage and vin_entity (for episodes with a focus).
const std::vector<std::string>& PolicyNames();
// Throws ConfigError for an unknown name, and for a VIN run that cannot score with these features
// (so bad input fails before any episode starts).
std::unique_ptr<Policy> MakePolicy(const std::string& name, const PolicyOptions& options);

}  // namespace nbv::planner
