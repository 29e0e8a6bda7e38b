// SPDX-License-Identifier: Apache-2.0
#include "components/nodes/mesh_oracle_node.h"

#include <cmath>

#include "components/dds/qos_profiles.h"
#include "components/messages/conversions.h"
#include "util/allocator.h"
#include "util/errors.h"
#include "util/options_check.h"

namespace nbv::components {
namespace {

// Free memory mesh_oracle holds before it hands it back (ReturnFreeMemoryAbove): a labeling frees
// tens of MB of 0.1-4 MB buffers on several threads' arenas.
constexpr size_t kMaxFreeHeldBytes = size_t{48} << 20;

}  // namespace

MeshOracleNode::MeshOracleNode(Runtime* runtime,
                               const oracle::LabelerOptions& labeler,
                               const std::string& config_sha256,
                               double lease_s)
    : runtime_(runtime),
      labeler_options_(labeler),
      config_sha256_(config_sha256),
      lease_(static_cast<int64_t>(std::lround(lease_s * 1000))),
      pool_(UniqueWorkerId(runtime->name())),
      topics_(runtime->participant()),
      workers_topic_(runtime->participant(),
                     &nbv_msgs_msg_dds__WorkerLease__desc,
                     dds::kWorkersTopic,
                     dds::LeaseQos()),
      calibration_reader_(runtime->participant(), topics_.scene_calibration, dds::WorkItemQos()),
      mesh_reader_(runtime->participant(), topics_.scene_mesh, dds::WorkItemQos()),
      snippet_reader_(runtime->participant(), topics_.snippets, dds::WorkItemQos()),
      candidates_reader_(runtime->participant(), topics_.candidates, dds::WorkItemQos()),
      lease_reader_(runtime->participant(), workers_topic_, dds::LeaseQos()),
      labels_writer_(runtime, topics_.oracle_labels, dds::WorkItemQos()),
      lease_writer_(runtime, workers_topic_, dds::LeaseQos()),
      datasets_(runtime, topics_.dataset),
      waitset_(runtime->MakeWaitSet()) {
  for (const dds_entity_t reader : {calibration_reader_.get(),
                                    mesh_reader_.get(),
                                    snippet_reader_.get(),
                                    candidates_reader_.get(),
                                    lease_reader_.get(),
                                    datasets_.reader()}) {
    waitset_.Attach(reader);
  }
  runtime_->Log("info",
                "worker " + pool_.self() + ", lease " + std::to_string(lease_.count()) +
                    " ms, pool " + config_sha256_.substr(0, 12));
  renewer_ = std::thread([this] { RenewLeases(); });
}

MeshOracleNode::~MeshOracleNode() {
  leaving_ = true;
  renewer_.join();
  // Leaving cleanly: the others take over this worker's share at once, not after a lease.
  nbv_msgs_msg_dds__WorkerLease_ key{};
  key.worker = const_cast<char*>(pool_.self().c_str());
  lease_writer_.writer().Dispose(key);
}

void MeshOracleNode::RenewLeases() {
  const auto period = lease_ / 6;  // five renewals may be lost before the lease lapses
  while (!leaving_ && !runtime_->ShouldStop()) {
    Outgoing<nbv_msgs_msg_dds__WorkerLease_> out;
    out.msg.worker = out.storage.String(pool_.self());
    out.msg.pool = out.storage.String(config_sha256_);
    out.msg.lease_ms = static_cast<uint32_t>(lease_.count());
    out.msg.labeled = processed_;
    lease_writer_.Publish(&out);
    const auto until = std::chrono::steady_clock::now() + period;
    while (!leaving_ && !runtime_->ShouldStop() && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

void MeshOracleNode::TakeLeases() {
  const auto now = WorkerPool::Clock::now();
  lease_reader_.Take(
      [&](const nbv_msgs_msg_dds__WorkerLease_& msg) {
        if (config_sha256_ != msg.pool) return;  // another configuration: not our work
        pool_.Renew(msg.worker, std::chrono::milliseconds(msg.lease_ms), now);
      },
      [&](const nbv_msgs_msg_dds__WorkerLease_& msg) { pool_.Remove(msg.worker); });
  for (const std::string& worker : pool_.Expire(now)) {
    runtime_->Log(
        "warning",
        "the lease of worker " + worker + " lapsed: its snippets go to the remaining workers");
  }
}

int MeshOracleNode::Run() {
  // Before claiming anything, hear the other workers, so that a worker joining a running pool
  // does not label their snippets: settled once a renewal has come from every lease writer
  // discovered (not before kDiscovery, time to discover them on a quiet network), at the latest
  // after a third of a lease (two renewals). Waiting the third of a lease always cost a pipeline
  // 1 s before its first label (docs/pipeline.md).
  constexpr std::chrono::milliseconds kDiscovery(200);
  const auto started = WorkerPool::Clock::now();
  bool settled = false;
  size_t members = 1;
  while (!runtime_->ShouldStop()) {
    waitset_.Wait(std::chrono::milliseconds(200));
    TakeLeases();
    if (pool_.size() != members) {
      members = pool_.size();
      runtime_->Log("info", "workers sharing the snippets: " + std::to_string(members));
    }
    // A scene's mesh is disposed once all its snippets are stored (or its replay went away: a
    // replay that returns publishes it again), so memory follows the live scenes, not all seen.
    calibration_reader_.Take(
        [&](const nbv_msgs_msg_dds__SceneCalibration_& msg) {
          Scene& scene = scenes_[msg.scene_id];
          scene.rgb = CalibrationFromMessage(msg.rgb);
          scene.calibration_mesh_sha256 = msg.mesh_sha256;
          scene.entities = EntitiesFromMessage(msg);
          CompleteScene(&scene);
        },
        [&](const nbv_msgs_msg_dds__SceneCalibration_& msg) { scenes_.erase(msg.scene_id); });
    mesh_reader_.Take(
        [&](const nbv_msgs_msg_dds__SceneMesh_& msg) {
          Scene& scene = scenes_[msg.scene_id];
          scene.mesh = PreparedMeshFromMessage(msg, labeler_options_.mesh);
          scene.mesh_sha256 = msg.mesh_sha256;
          CompleteScene(&scene);
        },
        [&](const nbv_msgs_msg_dds__SceneMesh_& msg) { scenes_.erase(msg.scene_id); });
    // Every worker keeps every live snippet: it may own it later, when another worker's lease
    // lapses.
    snippet_reader_.Take(
        [&](const nbv_msgs_msg_dds__Snippet_& msg) {
          work_.Set(SnippetKey{msg.scene_id, msg.snippet_id}, FromMessage(msg));
        },
        [&](const nbv_msgs_msg_dds__Snippet_& msg) {
          const SnippetKey key{msg.scene_id, msg.snippet_id};
          work_.Erase(key);
          if (labeled_.erase(key) > 0) DisposeSnippet(&labels_writer_.writer(), key);
        });
    candidates_reader_.Take([&](const nbv_msgs_msg_dds__CandidateSet_& msg) {
      const SnippetKey key{msg.scene_id, msg.snippet_id};
      if (config_sha256_ != msg.config_sha256) {
        if (pool_.Owns(key)) {  // one worker reports it
          Fail(key.first + "/" + std::to_string(key.second) +
               ": refused: candidates computed with labeler configuration " + msg.config_sha256 +
               ", this worker's is " + config_sha256_);
        }
        return;
      }
      work_.Set(key, FromMessage(msg));
    });
    if (!settled) {
      const auto waited = WorkerPool::Clock::now() - started;
      settled = waited >= lease_ / 3 ||
                (waited >= kDiscovery &&
                 pool_.size() >= static_cast<size_t>(lease_reader_.MatchedWriters()));
    }
    if (settled) {
      work_.TakeComplete(
          [&](const SnippetKey& key, aria::Snippet& snippet, oracle::CandidateSet& candidates) {
            Scene& scene = scenes_.at(key.first);
            std::string mismatch =
                SceneMeshDisagreement(key, snippet.mesh_sha256, scene.calibration_mesh_sha256);
            if (mismatch.empty()) {
              mismatch = MeshMismatch(key,
                                      {{"snippet", snippet.mesh_sha256},
                                       {"candidate set", candidates.mesh_sha256},
                                       {"mesh", scene.labeler ? scene.mesh_sha256 : ""}});
            }
            if (!mismatch.empty()) {  // never label one scene's snippet on another's mesh
              Fail(mismatch);
              return;
            }
            Label(snippet, candidates, &scene);
            labeled_.insert(key);
            ReturnFreeMemoryAbove(kMaxFreeHeldBytes);
          },
          [&](const SnippetKey& key) {
            const auto scene = scenes_.find(key.first);
            return scene != scenes_.end() && scene->second.ready() && pool_.Owns(key);
          },
          [&] {
            TakeLeases();  // a worker that lapsed while this one labeled hands over its share now
            return runtime_->ShouldStop();
          });
    }
    if (datasets_.Finished(processed_, errors_, last_error_)) return 0;  // leftovers are moot
    runtime_->Heartbeat("running", processed_, errors_, last_error_);
  }
  return 0;
}

void MeshOracleNode::Fail(const std::string& error) {
  ++errors_;
  last_error_ = error;
  runtime_->Log("error", error);
}

void MeshOracleNode::CompleteScene(Scene* scene) {
  if (!scene->rgb || !scene->mesh || scene->labeler) return;
  scene->labeler = std::make_unique<oracle::OracleLabeler>(
      *scene->mesh, *scene->rgb, labeler_options_.oracle, scene->entities);
}

void MeshOracleNode::Label(const aria::Snippet& snippet,
                           const oracle::CandidateSet& candidates,
                           Scene* scene) {
  oracle::SnippetLabels labels;
  labels.scene_id = snippet.scene_id;
  labels.snippet_index = snippet.index;
  if (!scene->labeler) {  // a recording without a GT mesh: reported, so that the dataset completes
    labels.reason = oracle::LabelStatus::kNoGtMesh;
    if (!scene->reported_no_mesh) {
      runtime_->Log("warning",
                    "scene " + snippet.scene_id +
                        " has no GT mesh: its snippets cannot be labeled and are reported as "
                        "no_gt_mesh (vin_scorer scores them without one)");
      scene->reported_no_mesh = true;
    }
  } else if (candidates.shell.empty()) {  // the candidate generator failed on this snippet
    labels.reason = oracle::LabelStatus::kNoCandidatesGenerated;
  } else {
    labels = scene->labeler->Label(snippet, candidates);
  }
  if (!labels.valid) {
    ++errors_;
    last_error_ =
        snippet.scene_id + "/" + std::to_string(snippet.index) + ": " + ToString(labels.reason);
  }
  const geometry::CameraModel camera =
      scene->labeler ? scene->labeler->camera()
                     : oracle::CandidateCamera(*scene->rgb, labeler_options_.oracle.render);
  auto out = ToMessage(labels, camera);
  if (labels_writer_.Publish(out.get())) ++processed_;
}

ComponentInfo MeshOracleComponent() {
  class Oracle : public Component {
   public:
    void RegisterParameters(ParameterSet* p) override {
      oracle::RegisterParameters(&labeler_, p);
      p->Add("lease_s",
             &lease_s_,
             "seconds without a renewal after which the other workers take over this worker's "
             "share of the snippets (renewed 6 times per lease)");
      parameters_ = p;
    }
    int Run(Runtime* runtime) override {
      std::string error;
      if (!labeler_.Check(&error) ||
          !OptionsCheck("mesh_oracle", &error)
               .Require(
                   lease_s_ >= 0.3 && lease_s_ <= 600, "lease_s", "0.3 <= lease_s <= 600", lease_s_)
               .ok()) {
        throw ConfigError(error);
      }
      // Workers on several hosts are told apart in logs, headers and heartbeats.
      if (!runtime->HasConfiguredName()) runtime->SetName(HostQualifiedName(runtime->name()));
      KeepFreedBuffers();
      return MeshOracleNode(
                 runtime, labeler_, oracle::LabelerConfigSignature(*parameters_), lease_s_)
          .Run();
    }

   private:
    oracle::LabelerOptions labeler_;
    double lease_s_ = 3.0;
    const ParameterSet* parameters_ = nullptr;
  };
  return {"mesh_oracle", "Label candidate views with the oracle RRI from the GT mesh.", [] {
            return std::make_unique<Oracle>();
          }};
}

}  // namespace nbv::components
