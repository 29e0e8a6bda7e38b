// SPDX-License-Identifier: Apache-2.0
#pragma once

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

}  // namespace nbv::mapping
