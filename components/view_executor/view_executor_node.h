// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "components/runtime/pipeline_topics.h"
#include "components/runtime/runtime.h"
#include "components/runtime/snippet_join.h"
#include "oracle/oracle_parameters.h"
#include "planner/episode.h"
#include "planner/episode_journal.h"
#include "planner/focus.h"

namespace nbv::components {

struct ViewExecutorOptions {
  oracle::LabelerOptions labeler;   // the camera, renderer and mesh preparation of the captures
  planner::EpisodeOptions episode;  // steps K, capture mode, metrics
  std::string state_dir;            // the step journal lives here (required)
  std::string out_dir;              // episodes.jsonl when every episode is done (optional)
  // With store_writer (and mesh_oracle) running: announce the episode states as a dataset of this
  // node's own on nbv/dataset, complete once every state it published is acknowledged by the
  // store, so that store_writer records every step before it finalises.
  bool record_to_store = false;
};

// view_executor: the simulated capture of the closed loop (docs/closed_loop.md). Every snippet of a
// recording starts an episode; for the episode's current state it takes the VIN's pick from
// nbv/vin_scores among the candidates on nbv/candidates, captures it against the scene mesh,
// publishes the step on nbv/episode_steps and the next state as a snippet on nbv/snippets, so that
// candidate_generator -> vin_scorer -> view_executor run as a closed loop of processes. Each step
// is journaled (fsync) before it is published; a restart replays the journal and goes on. While a
// scene has a focus (nbv/focus), vin_scorer's scores and so the picks follow the focus's entity,
// and an episode that starts then measures the entity's region beside the scene (policy
// vin_entity, its focus in episodes.jsonl; a restart takes the focus then latched). Exits
// (0) when the replay has published every snippet and every episode is done, after writing
// out_dir/episodes.jsonl (the bytes nbv_rollout --policies vin writes for the same episodes).
class ViewExecutorNode {
 public:
  // labeler_sha256: LabelerConfigSignature (candidate sets of another are refused);
  // planner_parameters: the planner.* parameters as text. Both key the journal.
  ViewExecutorNode(Runtime* runtime,
                   const ViewExecutorOptions& options,
                   const std::string& labeler_sha256,
                   const std::string& planner_parameters);
  int Run();

 private:
  // Prepared once, when both the scene's calibration and its mesh have arrived.
  struct Scene {
    std::optional<geometry::CameraCalibration> rgb;
    std::unique_ptr<geometry::TriangleMesh> mesh;
    std::unique_ptr<planner::EpisodeWorld> world;
  };
  void CompleteScene(Scene* scene);
  struct Scores {
    int best_index = -1;
    std::vector<double> expected_score;
  };

  void StartEpisode(const aria::Snippet& start);
  // The episode whose current state has this key, or nullptr (a stale or repeated state).
  planner::Episode* CurrentEpisode(const SnippetKey& state);
  void Step(planner::Episode& episode,
            const SnippetKey& state,
            const oracle::CandidateSet& candidates,
            const Scores& scores);
  void PublishStep(const planner::Episode& episode);
  void PublishState(const planner::Episode& episode);
  bool Done() const;
  void WriteResults() const;
  void PublishDataset(bool complete);

  Runtime* runtime_;
  ViewExecutorOptions options_;
  std::string config_sha256_;
  planner::EpisodeJournal journal_;
  PipelineTopics topics_;
  dds::Reader<nbv_msgs_msg_dds__SceneCalibration_> calibration_reader_;
  dds::Reader<nbv_msgs_msg_dds__SceneMesh_> mesh_reader_;
  dds::Reader<nbv_msgs_msg_dds__Dataset_> dataset_reader_;
  dds::Reader<nbv_msgs_msg_dds__Snippet_> snippet_reader_;
  dds::Reader<nbv_msgs_msg_dds__CandidateSet_> candidates_reader_;
  dds::Reader<nbv_msgs_msg_dds__VinScores_> scores_reader_;
  dds::Reader<nbv_msgs_msg_dds__Focus_> focus_reader_;
  Publisher<nbv_msgs_msg_dds__Snippet_> snippet_writer_;
  Publisher<nbv_msgs_msg_dds__EpisodeStep_> step_writer_;
  Publisher<nbv_msgs_msg_dds__Dataset_> dataset_writer_;
  dds::Reader<nbv_msgs_msg_dds__StoreAck_> ack_reader_;
  std::set<SnippetKey> unacknowledged_;  // published states the store has not acknowledged
  dds::WaitSet waitset_;
  std::map<std::string, Scene> scenes_;
  std::vector<std::string> scene_order_;            // as the dataset announces them
  std::map<std::string, int> announced_;            // snippets per scene
  std::map<std::string, bool> all_published_;       // per dataset source
  SnippetJoin<aria::Snippet> waiting_starts_;       // starts whose mesh has not arrived
  std::map<std::string, aria::EntityFocus> focus_;  // by scene, as nbv/focus has it now
  // The focus each focused episode measures (declared first: episodes_ refer to them).
  std::map<SnippetKey, std::unique_ptr<planner::Focus>> episode_focus_;
  std::map<SnippetKey, std::unique_ptr<planner::Episode>> episodes_;  // by start snippet
  SnippetJoin<oracle::CandidateSet, Scores> choices_;
  uint64_t steps_ = 0, errors_ = 0;
  std::string last_error_;
};

ComponentInfo ViewExecutorComponent();

}  // namespace nbv::components
