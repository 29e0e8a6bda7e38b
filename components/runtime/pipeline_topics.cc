// SPDX-License-Identifier: Apache-2.0
#include "components/runtime/pipeline_topics.h"

#include "components/dds/qos_profiles.h"
#include "nbv.h"

namespace nbv::components {

PipelineTopics::PipelineTopics(const dds::Participant& p)
    : scene_calibration(p,
                        &nbv_msgs_msg_dds__SceneCalibration__desc,
                        dds::kSceneCalibrationTopic,
                        dds::WorkItemQos()),
      scene_mesh(p, &nbv_msgs_msg_dds__SceneMesh__desc, dds::kSceneMeshTopic, dds::WorkItemQos()),
      dataset(p, &nbv_msgs_msg_dds__Dataset__desc, dds::kDatasetTopic, dds::WorkItemQos()),
      snippets(p, &nbv_msgs_msg_dds__Snippet__desc, dds::kSnippetTopic, dds::WorkItemQos()),
      candidates(
          p, &nbv_msgs_msg_dds__CandidateSet__desc, dds::kCandidatesTopic, dds::WorkItemQos()),
      oracle_labels(
          p, &nbv_msgs_msg_dds__OracleLabels__desc, dds::kOracleLabelsTopic, dds::WorkItemQos()),
      vin_scores(p, &nbv_msgs_msg_dds__VinScores__desc, dds::kVinScoresTopic, dds::WorkItemQos()),
      next_view(p, &nbv_msgs_msg_dds__NextView__desc, dds::kNextViewTopic, dds::WorkItemQos()),
      store_acks(p, &nbv_msgs_msg_dds__StoreAck__desc, dds::kStoreAckTopic, dds::WorkItemQos()),
      episode_steps(
          p, &nbv_msgs_msg_dds__EpisodeStep__desc, dds::kEpisodeStepsTopic, dds::WorkItemQos()),
      focus(p, &nbv_msgs_msg_dds__Focus__desc, dds::kFocusTopic, dds::WorkItemQos()) {}

}  // namespace nbv::components
