// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "oracle/oracle_parameters.h"
#include "planner/episode.h"
#include "planner/policies.h"
#include "util/parameters.h"

namespace nbv::planner {

// The parameters of the planner's tools (nbv_rollout, nbv_view), declared once: the labeler's
// (oracle, mesh, snippets), planner.* and the VIN features (vin.*). Not copyable: `parameters`
// points into the options.
struct ToolParameters {
  oracle::LabelerOptions labeler;
  EpisodeOptions episode;
  PolicyOptions policy;
  ParameterSet parameters;

  ToolParameters();
  ToolParameters(const ToolParameters&) = delete;
  ToolParameters& operator=(const ToolParameters&) = delete;

  // --threads: num_threads and vin.num_threads, when threads > 0.
  void SetThreads(int threads);
  // Check() of every options struct; throws ConfigError naming the field.
  void Check() const;
};

}  // namespace nbv::planner
