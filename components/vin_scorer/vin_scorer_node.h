// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <map>
#include <optional>
#include <string>

#include "aria/snippetizer.h"
#include "components/runtime/pipeline_topics.h"
#include "components/runtime/runtime.h"
#include "components/runtime/snippet_join.h"
#include "oracle/candidate_generator.h"
#include "oracle/depth_renderer.h"
#include "vin/net/vin_scorer.h"

namespace nbv::components {

// vin_scorer: scores every snippet's candidates with a trained VIN v3 model (vin::VinScorer) and
// publishes the predictions on nbv/vin_scores, for any subscriber that picks the next view, and
// the recommendation a person can follow on nbv/next_view (guidance::Recommend, the call nbv_guide
// makes; one per snippet, invalid with its reason when there is none). Reads only the scene
// calibrations, snippets and candidates: no GT mesh is needed. While a scene has a focus
// (nbv/focus), its snippets are scored for the focus's entity with the entity model (eq. 51 with
// the scene model mixed in when the focus has a scene weight), and the scores say so.
class VinScorerNode {
 public:
  VinScorerNode(Runtime* runtime,
                const std::string& model_dir,
                const std::string& entity_model_dir,
                const vin::FeatureOptions& features,
                const oracle::RenderOptions& render);
  int Run();

 private:
  void Publish(const SnippetKey& key,
               const aria::Snippet& snippet,
               const oracle::CandidateSet& set,
               const geometry::CameraModel& camera);

  Runtime* runtime_;
  oracle::RenderOptions render_;
  vin::VinScorer scorer_;
  // Loaded at the first focus: a second model in the process changes where the scene model's
  // tensors are allocated, and with it the last bits of its scores.
  std::string entity_model_dir_;
  vin::FeatureOptions features_;
  std::optional<vin::VinScorer> entity_scorer_;
  PipelineTopics topics_;
  dds::Reader<nbv_msgs_msg_dds__Focus_> focus_reader_;
  std::map<std::string, aria::EntityFocus> focus_;  // by scene
  dds::Reader<nbv_msgs_msg_dds__SceneCalibration_> calibration_reader_;
  dds::Reader<nbv_msgs_msg_dds__Snippet_> snippet_reader_;
  dds::Reader<nbv_msgs_msg_dds__CandidateSet_> candidates_reader_;
  Publisher<nbv_msgs_msg_dds__VinScores_> scores_writer_;
  Publisher<nbv_msgs_msg_dds__NextView_> next_view_writer_;
  dds::WaitSet waitset_;
  std::map<std::string, geometry::CameraModel> cameras_;
  SnippetJoin<aria::Snippet, oracle::CandidateSet> work_;
  std::map<SnippetKey, int64_t> published_ns_;  // each waiting snippet's publication (its header)
  uint64_t processed_ = 0;
};

ComponentInfo VinScorerComponent();

}  // namespace nbv::components
