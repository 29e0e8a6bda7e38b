// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <memory>

#include "planner/policies.h"
#include "viz/viewer_page.h"

namespace nbv::planner {

// The VIN policy: the argmax of the trained scorer's expected score over the valid candidates
// (all candidates when none is valid), with inputs built from R_{k-1} and the episode's last poses
// by the feature code vin_scorer runs. With `entity`, the vin_entity policy: the same with an
// entity model (options.vin_entity_run_dir) scoring for the episode's focus. Its own file keeps
// LibTorch out of the other policies. Throws ConfigError for a run of the other kind.
std::unique_ptr<Policy> MakeVinPolicy(const PolicyOptions& options, bool entity);

// Scores a snippet's kept candidates (candidates.kept) with the VIN run of `options` and adds the
// scores, the model id and the VIN's pick to the viewer's data (docs/viewer.md). Here for the same
// reason: LibTorch stays in this file.
void AddVinScores(const PolicyOptions& options,
                  const aria::Snippet& snippet,
                  const oracle::CandidateSet& candidates,
                  const geometry::CameraModel& camera,
                  viz::ViewerData* data);

}  // namespace nbv::planner
