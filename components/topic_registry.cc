// SPDX-License-Identifier: Apache-2.0
#include "components/topic_registry.h"

#include "components/dds/qos_profiles.h"
#include "nbv.h"

namespace nbv::components {
namespace {

using nlohmann::json;

json Header(const nbv_msg_Header& h) {
  return {{"source", h.source}, {"seq", h.seq}, {"stamp_ns", h.stamp_ns}};
}

template <typename Sequence>
json Values(const Sequence& s) {
  json values = json::array();
  for (uint32_t i = 0; i < s._length; ++i) values.push_back(s._buffer[i]);
  return values;
}

json ToJson(const nbv_msg_SceneMesh& m) {
  return {{"scene_id", m.scene_id},
          {"header", Header(m.header)},
          {"vertices", m.vertices._length / 3},
          {"faces", m.faces._length / 3},
          {"rgb",
           {{"label", m.rgb.label},
            {"model", m.rgb.model.model},
            {"width", m.rgb.model.width},
            {"height", m.rgb.model.height}}}};
}
json ToJson(const nbv_msg_Dataset& m) {
  json scenes = json::array();
  for (uint32_t i = 0; i < m.scene_ids._length; ++i)
    scenes.push_back({{m.scene_ids._buffer[i], m.snippets_per_scene._buffer[i]}});
  json skipped = json::array();
  for (uint32_t i = 0; i < m.skipped_scenes._length; ++i)
    skipped.push_back(m.skipped_scenes._buffer[i]);
  return {{"source", m.source},
          {"header", Header(m.header)},
          {"scenes", scenes},
          {"skipped", skipped},
          {"complete", m.complete}};
}
json ToJson(const nbv_msg_Snippet& m) {
  return {{"scene_id", m.scene_id},
          {"snippet_id", m.snippet_id},
          {"header", Header(m.header)},
          {"frames", m.timestamps_us._length},
          {"points", m.points_world._length / 3},
          {"first_timestamp_us", m.timestamps_us._length ? m.timestamps_us._buffer[0] : 0}};
}
json ToJson(const nbv_msg_CandidateSet& m) {
  int rejected = 0;
  for (uint32_t i = 0; i < m.shell_rejection._length; ++i)
    rejected += m.shell_rejection._buffer[i] != 0 ? 1 : 0;
  return {{"scene_id", m.scene_id},
          {"snippet_id", m.snippet_id},
          {"header", Header(m.header)},
          {"draws", m.shell_rejection._length},
          {"kept", m.kept._length},
          {"rejected", rejected},
          {"config_sha256", m.config_sha256}};
}
json ToJson(const nbv_msg_OracleLabels& m) {
  int best = -1;
  for (uint32_t i = 0; i < m.rri._length; ++i) {
    if (best < 0 || m.rri._buffer[i] > m.rri._buffer[best]) best = static_cast<int>(i);
  }
  return {{"scene_id", m.scene_id},
          {"snippet_id", m.snippet_id},
          {"header", Header(m.header)},
          {"valid", m.valid},
          {"reason", m.reason},
          {"candidates", m.rri._length},
          {"chamfer_before", m.accuracy_before + m.completeness_before},
          {"best_index", best},
          {"best_rri", best >= 0 ? m.rri._buffer[best] : 0.0},
          {"rri", Values(m.rri)},
          {"total_ms", m.timings_ms[4]}};
}
json ToJson(const nbv_msg_VinScores& m) {
  return {{"scene_id", m.scene_id},
          {"snippet_id", m.snippet_id},
          {"header", Header(m.header)},
          {"model_id", m.model_id},
          {"best_index", m.best_index},
          {"expected_score", Values(m.expected_score)},
          {"expected_rri", Values(m.expected_rri)}};
}
json ToJson(const nbv_msg_StoreAck& m) {
  return {{"scene_id", m.scene_id},
          {"snippet_id", m.snippet_id},
          {"header", Header(m.header)},
          {"stored", m.stored},
          {"store", m.store}};
}
json ToJson(const nbv_msg_EpisodeStep& m) {
  return {{"scene_id", m.scene_id},
          {"start_snippet", m.start_snippet},
          {"step", m.step},
          {"header", Header(m.header)},
          {"policy", m.policy},
          {"chosen_index", m.chosen_index},
          {"rri", m.rri},
          {"chamfer", m.chamfer},
          {"fscore", m.fscore},
          {"reconstruction_points", m.reconstruction_points},
          {"last", m.last},
          {"ended_early", m.ended_early}};
}
json ToJson(const nbv_msg_ComponentStatus& m) {
  return {{"name", m.name},
          {"header", Header(m.header)},
          {"state", m.state},
          {"processed", m.processed},
          {"errors", m.errors},
          {"last_error", m.last_error}};
}

template <typename T>
TopicInfo Make(const char* name,
               const dds_topic_descriptor_t* descriptor,
               const char* type,
               const char* key,
               const char* qos,
               dds::Qos (*profile)()) {
  TopicInfo info{name, type, key, qos, {}};
  info.subscribe = [name, descriptor, profile](const dds::Participant& participant,
                                               const std::function<void(const json&)>& on_sample,
                                               const std::function<bool()>& keep_going) {
    const dds::Topic topic(participant, descriptor, name, profile());
    dds::Reader<T> reader(participant, topic, profile());
    dds::WaitSet waitset(participant);
    waitset.Attach(reader.get());
    while (keep_going()) {
      waitset.Wait(std::chrono::milliseconds(100));
      reader.Take([&](const T& sample) { on_sample(ToJson(sample)); });
    }
  };
  return info;
}

}  // namespace

const std::vector<TopicInfo>& Topics() {
  static const char* kWorkItem =
      "reliable, transient-local, keep-last 1 per key (+ durability service 1)";
  static const std::vector<TopicInfo> kTopics = {
      Make<nbv_msg_SceneMesh>(dds::kSceneMeshTopic,
                              &nbv_msg_SceneMesh_desc,
                              "nbv::msg::SceneMesh",
                              "scene_id",
                              kWorkItem,
                              dds::WorkItemQos),
      Make<nbv_msg_Dataset>(dds::kDatasetTopic,
                            &nbv_msg_Dataset_desc,
                            "nbv::msg::Dataset",
                            "source",
                            kWorkItem,
                            dds::WorkItemQos),
      Make<nbv_msg_Snippet>(dds::kSnippetTopic,
                            &nbv_msg_Snippet_desc,
                            "nbv::msg::Snippet",
                            "scene_id, snippet_id",
                            kWorkItem,
                            dds::WorkItemQos),
      Make<nbv_msg_CandidateSet>(dds::kCandidatesTopic,
                                 &nbv_msg_CandidateSet_desc,
                                 "nbv::msg::CandidateSet",
                                 "scene_id, snippet_id",
                                 kWorkItem,
                                 dds::WorkItemQos),
      Make<nbv_msg_OracleLabels>(dds::kOracleLabelsTopic,
                                 &nbv_msg_OracleLabels_desc,
                                 "nbv::msg::OracleLabels",
                                 "scene_id, snippet_id",
                                 kWorkItem,
                                 dds::WorkItemQos),
      Make<nbv_msg_VinScores>(dds::kVinScoresTopic,
                              &nbv_msg_VinScores_desc,
                              "nbv::msg::VinScores",
                              "scene_id, snippet_id",
                              kWorkItem,
                              dds::WorkItemQos),
      Make<nbv_msg_StoreAck>(dds::kStoreAckTopic,
                             &nbv_msg_StoreAck_desc,
                             "nbv::msg::StoreAck",
                             "scene_id, snippet_id",
                             kWorkItem,
                             dds::WorkItemQos),
      Make<nbv_msg_EpisodeStep>(dds::kEpisodeStepsTopic,
                                &nbv_msg_EpisodeStep_desc,
                                "nbv::msg::EpisodeStep",
                                "scene_id, start_snippet, step",
                                kWorkItem,
                                dds::WorkItemQos),
      Make<nbv_msg_ComponentStatus>(dds::kStatusTopic,
                                    &nbv_msg_ComponentStatus_desc,
                                    "nbv::msg::ComponentStatus",
                                    "name",
                                    "best effort, volatile, keep-last 1",
                                    dds::StatusQos),
  };
  return kTopics;
}

const TopicInfo* FindTopic(const std::string& name) {
  std::string canonical = name;
  if (canonical.rfind("rt/", 0) != 0)
    canonical = "rt/" + (canonical.rfind("/", 0) == 0 ? canonical.substr(1) : canonical);
  for (const TopicInfo& topic : Topics()) {
    if (topic.name == canonical) return &topic;
  }
  return nullptr;
}

}  // namespace nbv::components
