// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <map>

#include "mapping/point_map.h"
#include "oracle/candidate_generator.h"
#include "oracle/candidate_rules.h"

namespace nbv::mapping {

// The point rules (candidates.pruning = points), in order, each answering a mesh rule's question
// from what the device has seen (docs/guidance.md):
//  1. kOutsideOccupancy: the paper's free-space rule, which needs no mesh: the centre lies inside
//     the snippet's occupancy bounds (with candidates.ensure_free_space);
//  2. kOutsideFloorCeiling: floor_margin_m above the floor and below the ceiling (along up);
//  3. kUnobservedSpace: in observed free space, or within path_margin_m of the rig's own path;
//  4. kTooCloseToPoints: no window point within min_clearance_m, no occupied leaf that close;
//  5. kPathCollision: the straight path from the rig passes no point closer than path_clearance_m
//     and crosses no occupied leaf;
//  6. kFacingSurface: no point in the view cone closer than min_view_distance_m.
// The map must outlive the rules.
oracle::CandidateRules PointRules(const PointMap& map,
                                  const Eigen::AlignedBox3d& occupancy_bounds,
                                  const oracle::CandidateOptions& candidates);

// Point pruning of a snippet of the recording, the one sequence every path runs
// (candidate_generator, nbv_label, nbv_guide): inserts the snippet into the map, then draws its
// shell and prunes it by PointRules(map, snippet.occupancy_bounds, options). Snippets come in
// time order.
oracle::CandidateSet GeneratePointPrunedCandidates(PointMap* map,
                                                   const aria::Snippet& snippet,
                                                   const oracle::CandidateOptions& options);

// Point pruning of one scene's recording and of the closed-loop episode states that branch off it,
// as candidate_generator runs it. The recording's snippets (episode_step 0), in time order, go
// into the recording's map (GeneratePointPrunedCandidates). An episode state R_k is pruned against
// a copy of the map the recording had before the episode's start, extended by R_k, and never
// enters the recording's map: no episode's captured points reach the recording or another
// episode, whatever order their states arrive in. That is what planner::Episode does with
// planner::WalkMapsBefore, so with every snippet before the starts replayed the DDS loop takes
// nbv_rollout's steps. With keep_walk_maps false, states are pruned against R_k alone (no copy of
// the map is kept per recorded snippet: for a live recording, which starts no episodes).
class RecordingPointPruning {
 public:
  RecordingPointPruning(const oracle::CandidateOptions& options, bool keep_walk_maps);
  // Throws ConfigError for a snippet PointMap::Insert refuses.
  oracle::CandidateSet Candidates(const aria::Snippet& snippet);
  // Whether an episode that started at recorded snippet `start` is pruned against the walk's map
  // (false: against R_k alone, also when its start never came, e.g. before a restart).
  bool HasWalkMap(int start) const { return before_.count(start) > 0; }

 private:
  oracle::CandidateOptions options_;
  bool keep_walk_maps_;
  PointMap recording_;
  std::map<int, PointMap> before_;  // per recorded snippet, the recording's map before it
};

}  // namespace nbv::mapping
