// SPDX-License-Identifier: Apache-2.0
#include "components/runtime/topic_registry.h"

#include "components/dds/qos_profiles.h"
#include "nbv.h"

namespace nbv::components {
namespace {

using nlohmann::json;

json Header(const nbv_msgs_msg_dds__Header_& h) {
  return {{"source", h.source}, {"seq", h.seq}, {"stamp_ns", h.stamp_ns}};
}

template <typename Sequence>
json Values(const Sequence& s) {
  json values = json::array();
  for (uint32_t i = 0; i < s._length; ++i) values.push_back(s._buffer[i]);
  return values;
}

json ToJson(const nbv_msgs_msg_dds__SceneCalibration_& m) {
  return {{"scene_id", m.scene_id},
          {"header", Header(m.header)},
          {"rgb",
           {{"label", m.rgb.label},
            {"model", m.rgb.model.model},
            {"width", m.rgb.model.width},
            {"height", m.rgb.model.height}}},
          {"mesh_sha256", m.mesh_sha256}};
}
json ToJson(const nbv_msgs_msg_dds__SceneMesh_& m) {
  return {{"scene_id", m.scene_id},
          {"header", Header(m.header)},
          {"vertices", m.vertices._length / 3},
          {"faces", m.faces._length / 3},
          {"mesh_sha256", m.mesh_sha256}};
}
json ToJson(const nbv_msgs_msg_dds__Dataset_& m) {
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
json ToJson(const nbv_msgs_msg_dds__Snippet_& m) {
  return {{"scene_id", m.scene_id},
          {"snippet_id", m.snippet_id},
          {"header", Header(m.header)},
          {"frames", m.timestamps_us._length},
          {"points", m.points_world._length / 3},
          {"first_timestamp_us", m.timestamps_us._length ? m.timestamps_us._buffer[0] : 0}};
}
json ToJson(const nbv_msgs_msg_dds__CandidateSet_& m) {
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
json ToJson(const nbv_msgs_msg_dds__OracleLabels_& m) {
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
json ToJson(const nbv_msgs_msg_dds__VinScores_& m) {
  return {{"scene_id", m.scene_id},
          {"snippet_id", m.snippet_id},
          {"header", Header(m.header)},
          {"model_id", m.model_id},
          {"best_index", m.best_index},
          {"focused", m.focused},
          {"focus_entity_uid", m.focus_entity_uid},
          {"expected_score", Values(m.expected_score)},
          {"expected_rri", Values(m.expected_rri)}};
}
json ToJson(const nbv_msgs_msg_dds__Focus_& m) {
  return {{"scene_id", m.scene_id},
          {"header", Header(m.header)},
          {"entity_uid", Values(m.entity_uid)},
          {"entity_t_world_object", Values(m.entity_t_world_object)},
          {"entity_box", Values(m.entity_box)},
          {"entity_weight", m.entity_weight},
          {"scene_weight", m.scene_weight}};
}
json ToJson(const nbv_msgs_msg_dds__ViewOption_& o) {
  return {{"shell_index", o.shell_index},
          {"kept_index", o.kept_index},
          {"expected_score", o.expected_score},
          {"expected_rri", o.expected_rri},
          {"yaw_left_deg", o.yaw_left_deg},
          {"pitch_up_deg", o.pitch_up_deg},
          {"forward_m", o.forward_m},
          {"left_m", o.left_m},
          {"up_m", o.up_m}};
}
json ToJson(const nbv_msgs_msg_dds__NextView_& m) {
  json out{{"scene_id", m.scene_id},
           {"snippet_id", m.snippet_id},
           {"header", Header(m.header)},
           {"timestamp_us", m.timestamp_us},
           {"valid", m.valid},
           {"reason", m.reason},
           {"candidates_kept", m.candidates_kept},
           {"model_id", m.model_id},
           {"latency_ms", m.latency_ms}};
  if (m.valid) out["best"] = ToJson(m.best);
  return out;
}
json ToJson(const nbv_msgs_msg_dds__StoreAck_& m) {
  return {{"scene_id", m.scene_id},
          {"snippet_id", m.snippet_id},
          {"header", Header(m.header)},
          {"stored", m.stored},
          {"store", m.store},
          {"finalized", m.finalized}};
}
json ToJson(const nbv_msgs_msg_dds__EpisodeStep_& m) {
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
json ToJson(const nbv_msgs_msg_dds__WorkerLease_& m) {
  return {{"worker", m.worker},
          {"header", Header(m.header)},
          {"pool", m.pool},
          {"lease_ms", m.lease_ms},
          {"labeled", m.labeled}};
}
json ToJson(const nbv_msgs_msg_dds__ComponentStatus_& m) {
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
               const char* key,
               const char* qos,
               dds::Qos (*profile)()) {
  TopicInfo info{name, descriptor->m_typename, key, qos, {}};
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
      Make<nbv_msgs_msg_dds__SceneCalibration_>(dds::kSceneCalibrationTopic,
                                                &nbv_msgs_msg_dds__SceneCalibration__desc,
                                                "scene_id",
                                                kWorkItem,
                                                dds::WorkItemQos),
      Make<nbv_msgs_msg_dds__SceneMesh_>(dds::kSceneMeshTopic,
                                         &nbv_msgs_msg_dds__SceneMesh__desc,
                                         "scene_id",
                                         kWorkItem,
                                         dds::WorkItemQos),
      Make<nbv_msgs_msg_dds__Dataset_>(dds::kDatasetTopic,
                                       &nbv_msgs_msg_dds__Dataset__desc,
                                       "source",
                                       kWorkItem,
                                       dds::WorkItemQos),
      Make<nbv_msgs_msg_dds__Snippet_>(dds::kSnippetTopic,
                                       &nbv_msgs_msg_dds__Snippet__desc,
                                       "scene_id, snippet_id",
                                       kWorkItem,
                                       dds::WorkItemQos),
      Make<nbv_msgs_msg_dds__CandidateSet_>(dds::kCandidatesTopic,
                                            &nbv_msgs_msg_dds__CandidateSet__desc,
                                            "scene_id, snippet_id",
                                            kWorkItem,
                                            dds::WorkItemQos),
      Make<nbv_msgs_msg_dds__OracleLabels_>(dds::kOracleLabelsTopic,
                                            &nbv_msgs_msg_dds__OracleLabels__desc,
                                            "scene_id, snippet_id",
                                            kWorkItem,
                                            dds::WorkItemQos),
      Make<nbv_msgs_msg_dds__VinScores_>(dds::kVinScoresTopic,
                                         &nbv_msgs_msg_dds__VinScores__desc,
                                         "scene_id, snippet_id",
                                         kWorkItem,
                                         dds::WorkItemQos),
      Make<nbv_msgs_msg_dds__NextView_>(dds::kNextViewTopic,
                                        &nbv_msgs_msg_dds__NextView__desc,
                                        "scene_id, snippet_id",
                                        kWorkItem,
                                        dds::WorkItemQos),
      Make<nbv_msgs_msg_dds__StoreAck_>(dds::kStoreAckTopic,
                                        &nbv_msgs_msg_dds__StoreAck__desc,
                                        "scene_id, snippet_id",
                                        kWorkItem,
                                        dds::WorkItemQos),
      Make<nbv_msgs_msg_dds__EpisodeStep_>(dds::kEpisodeStepsTopic,
                                           &nbv_msgs_msg_dds__EpisodeStep__desc,
                                           "scene_id, start_snippet, step",
                                           kWorkItem,
                                           dds::WorkItemQos),
      Make<nbv_msgs_msg_dds__Focus_>(dds::kFocusTopic,
                                     &nbv_msgs_msg_dds__Focus__desc,
                                     "scene_id",
                                     kWorkItem,
                                     dds::WorkItemQos),
      Make<nbv_msgs_msg_dds__WorkerLease_>(dds::kWorkersTopic,
                                           &nbv_msgs_msg_dds__WorkerLease__desc,
                                           "worker",
                                           "reliable, volatile, keep-last 1",
                                           dds::LeaseQos),
      Make<nbv_msgs_msg_dds__ComponentStatus_>(dds::kStatusTopic,
                                               &nbv_msgs_msg_dds__ComponentStatus__desc,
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
