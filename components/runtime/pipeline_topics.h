// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "components/dds/dds.h"

namespace nbv::components {

// The work-item topics of the labeling pipeline, created once per participant with their one QoS
// profile (components/dds/qos_profiles.h); each component makes readers and writers on the ones it
// uses.
struct PipelineTopics {
  explicit PipelineTopics(const dds::Participant& participant);

  dds::Topic scene_calibration, scene_mesh, dataset, snippets, candidates, oracle_labels,
      vin_scores, next_view, store_acks, episode_steps, focus;
};

}  // namespace nbv::components
