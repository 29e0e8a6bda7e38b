// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

#include "planner/episode.h"
#include "viz/viewer_page.h"

namespace nbv::planner {

// The browser viewer's rollouts and scores (docs/viewer.md).

// The episodes of an nbv_rollout episodes.jsonl, one per (scene, start, policy) in the order they
// first appear, with each step's view and metrics as recorded (no wall times). Throws ParseError
// naming the file, line and field for a line that is not such a record, a non-finite value or
// steps out of order.
std::vector<EpisodeResult> ReadEpisodesJsonl(const std::string& path);

// Replays a recorded episode from `start` (the same scene, options and seed as the run: then
// every capture is the recorded one) and returns the reconstruction R_K; fills in what
// episodes.jsonl does not hold, each step's way back (StepRecord::way_back). Throws ConfigError
// when a replayed step's Chamfer distance differs from the record by more than 1e-6 relative
// (other options than the run's, or another start).
aria::Snippet ReplayEpisode(const EpisodeWorld& world,
                            const aria::Snippet& start,
                            EpisodeResult* recorded);

// A policy's episode as the viewer draws it: the recorded steps with the points each added, taken
// from `reconstruction` (R_K, whose points grow in step order) and thinned to at most
// max_points_per_step.
viz::ViewerEpisode ViewerEpisodeOf(const EpisodeResult& episode,
                                   const aria::Snippet& reconstruction,
                                   size_t max_points_per_step = 2500);

}  // namespace nbv::planner
