// SPDX-License-Identifier: Apache-2.0
#include "components/pipeline_topics.h"

#include "components/dds/qos_profiles.h"
#include "nbv.h"

namespace nbv::components {

PipelineTopics::PipelineTopics(const dds::Participant& p)
    : scene_mesh(p, &nbv_msg_SceneMesh_desc, dds::kSceneMeshTopic, dds::WorkItemQos()),
      dataset(p, &nbv_msg_Dataset_desc, dds::kDatasetTopic, dds::WorkItemQos()),
      snippets(p, &nbv_msg_Snippet_desc, dds::kSnippetTopic, dds::WorkItemQos()),
      candidates(p, &nbv_msg_CandidateSet_desc, dds::kCandidatesTopic, dds::WorkItemQos()),
      oracle_labels(p, &nbv_msg_OracleLabels_desc, dds::kOracleLabelsTopic, dds::WorkItemQos()),
      vin_scores(p, &nbv_msg_VinScores_desc, dds::kVinScoresTopic, dds::WorkItemQos()),
      store_acks(p, &nbv_msg_StoreAck_desc, dds::kStoreAckTopic, dds::WorkItemQos()),
      episode_steps(p, &nbv_msg_EpisodeStep_desc, dds::kEpisodeStepsTopic, dds::WorkItemQos()) {}

}  // namespace nbv::components
