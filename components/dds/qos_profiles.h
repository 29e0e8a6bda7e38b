// SPDX-License-Identifier: Apache-2.0
#pragma once

#include "components/dds/dds.h"

namespace nbv::dds {

// The one set of topic names and QoS profiles of the pipeline. Writers and readers use the same
// profile (Cyclone's reader and writer defaults differ, so implicit QoS would be a bug). The
// topic table in docs/pipeline.md and `nbv_topic list` (components/runtime/topic_registry.cc) list
// the same.

// ROS 2 naming: topic /nbv/x is DDS topic rt/nbv/x.
inline constexpr char kSceneCalibrationTopic[] = "rt/nbv/scene_calibration";
inline constexpr char kSceneMeshTopic[] = "rt/nbv/scene_mesh";
inline constexpr char kDatasetTopic[] = "rt/nbv/dataset";
inline constexpr char kSnippetTopic[] = "rt/nbv/snippets";
inline constexpr char kCandidatesTopic[] = "rt/nbv/candidates";
inline constexpr char kOracleLabelsTopic[] = "rt/nbv/oracle_labels";
inline constexpr char kVinScoresTopic[] = "rt/nbv/vin_scores";
inline constexpr char kNextViewTopic[] = "rt/nbv/next_view";
inline constexpr char kStoreAckTopic[] = "rt/nbv/store_acks";
inline constexpr char kEpisodeStepsTopic[] = "rt/nbv/episode_steps";
inline constexpr char kFocusTopic[] = "rt/nbv/focus";
inline constexpr char kWorkersTopic[] = "rt/nbv/workers";
inline constexpr char kStatusTopic[] = "rt/nbv/status";

// Work items and their results (meshes, dataset, snippets, candidates, labels, scores, acks), and
// the latched per-scene focus:
//  - RELIABLE, max_blocking_time 10 s: nothing is dropped; a full history blocks the writer
//    (back-pressure) instead of losing samples;
//  - TRANSIENT_LOCAL with a durability service of the same depth: a component that starts (or
//    restarts) late still receives every instance that is alive (Cyclone gives late joiners only
//    durability_service.history samples, default 1);
//  - KEEP_LAST 1 per instance (each key is one snippet or one scene, written once): history is
//    bounded by the number of live instances, which sensor_replay bounds by disposing what the
//    store acknowledged;
//  - no resource limits on instances, so the in-flight bound is the only one.
Qos WorkItemQos();

// Worker leases: only the latest renewal of each worker matters, and it must arrive (a lost
// renewal would make a live worker look dead); RELIABLE, VOLATILE, KEEP_LAST 1.
Qos LeaseQos();

// Heartbeats: the latest status of each component is enough; BEST_EFFORT, VOLATILE, KEEP_LAST 1.
Qos StatusQos();

}  // namespace nbv::dds
