// SPDX-License-Identifier: Apache-2.0
#include "components/nodes/store_writer_node.h"

#include <algorithm>

#include "components/messages/conversions.h"
#include "dataset/labeled_sample.h"
#include "oracle/oracle_parameters.h"
#include "util/errors.h"

namespace nbv::components {

StoreWriterNode::StoreWriterNode(Runtime* runtime,
                                 const std::string& store_dir,
                                 const store::StoreOptions& options,
                                 const vin::FeatureOptions& features)
    : runtime_(runtime),
      store_dir_(store_dir),
      options_(options),
      features_(features),
      writer_(store_dir, options),
      topics_(runtime->participant()),
      datasets_(runtime, topics_.dataset),
      snippet_reader_(runtime->participant(), topics_.snippets, dds::WorkItemQos()),
      candidates_reader_(runtime->participant(), topics_.candidates, dds::WorkItemQos()),
      labels_reader_(runtime->participant(), topics_.oracle_labels, dds::WorkItemQos()),
      ack_writer_(runtime, topics_.store_acks, dds::WorkItemQos()),
      waitset_(runtime->MakeWaitSet()) {
  for (const dds_entity_t reader : {datasets_.reader(),
                                    snippet_reader_.get(),
                                    candidates_reader_.get(),
                                    labels_reader_.get()}) {
    waitset_.Attach(reader);
  }
  runtime_->Log(
      "info",
      "store " + store_dir + ": " + std::to_string(writer_.size()) + " samples already stored");
}

int StoreWriterNode::Run() {
  const std::string& signature = options_.signatures.at("labeler_config_sha256");
  // A store finalised before this start (a writer killed after finalising): it only has to tell
  // the sources still waiting for that, and they are still announcing their datasets.
  const auto reopened_deadline = std::chrono::steady_clock::now() + kReopenedWait;
  while (!runtime_->ShouldStop()) {
    waitset_.Wait(std::chrono::milliseconds(200));
    snippet_reader_.Take(
        [&](const nbv_msgs_msg_dds__Snippet_& msg) {
          work_.Set({msg.scene_id, msg.snippet_id}, FromMessage(msg));
        },
        [&](const nbv_msgs_msg_dds__Snippet_& msg) {
          work_.Erase({msg.scene_id, msg.snippet_id});
        });
    candidates_reader_.Take([&](const nbv_msgs_msg_dds__CandidateSet_& msg) {
      const SnippetKey key{msg.scene_id, msg.snippet_id};
      if (signature != msg.config_sha256) {
        Fail(key.first + "/" + std::to_string(key.second) +
             ": refused: candidates computed with labeler configuration " + msg.config_sha256 +
             ", the store's is " + signature);
        return;
      }
      work_.Set(key, FromMessage(msg));
    });
    labels_reader_.Take([&](const nbv_msgs_msg_dds__OracleLabels_& msg) {
      try {
        work_.Set({msg.scene_id, msg.snippet_id},
                  Labels{FromMessage(msg), CameraFromMessage(msg.camera)});
      } catch (const ConfigError& error) {  // a malformed message: refuse it, store nothing
        Fail(std::string(msg.scene_id) + "/" + std::to_string(msg.snippet_id) + ": " +
             error.what());
      }
    });
    datasets_.Take();
    // Two sources that announce one scene id would mix their samples: refused, loudly, before
    // more is stored (a restarted writer refuses again, so a launch ends with the reason).
    if (const std::string shared = datasets_.SharedSceneId(); !shared.empty())
      throw ConfigError("store " + store_dir_ + ": " + shared);
    work_.TakeComplete([&](const SnippetKey& key,
                           aria::Snippet& snippet,
                           oracle::CandidateSet& candidates,
                           Labels& labels) { Store(key, snippet, candidates, labels); });
    runtime_->Heartbeat("running", writer_.size(), errors_, last_error_);
    if (datasets_.AllComplete()) {
      const store::FinalizeSummary summary = writer_.Finalize();
      runtime_->Log("info",
                    "store " + store_dir_ + " finalised: " + std::to_string(summary.samples) +
                        " samples, " + std::to_string(summary.shards) + " shards");
      ReportFinalized();
      runtime_->Heartbeat("finished", summary.samples, errors_, last_error_, true);
      return 0;
    }
    if (writer_.finalized() && std::chrono::steady_clock::now() > reopened_deadline) {
      runtime_->Log("info",
                    "store " + store_dir_ + " was finalised before this start and no dataset " +
                        "source is waiting for it: exiting");
      runtime_->Heartbeat("finished", writer_.size(), errors_, last_error_, true);
      return 0;
    }
  }
  return 0;
}

void StoreWriterNode::Fail(const std::string& error) {
  ++errors_;
  last_error_ = error;
  runtime_->Log("error", error);
}

void StoreWriterNode::ReportFinalized() {
  for (const std::string& source : datasets_.sources()) {
    Outgoing<nbv_msgs_msg_dds__StoreAck_> report;
    report.msg.scene_id = report.storage.String(source);
    report.msg.snippet_id = -1;
    report.msg.stored = true;
    report.msg.finalized = true;
    report.msg.store = report.storage.String(store_dir_);
    ack_writer_.Publish(&report);
  }
  // The sources wait for this report before they leave (and take their dataset announcement
  // with them): stay until they have it.
  if (!ack_writer_.writer().WaitForAcks(std::chrono::seconds(10))) {
    runtime_->Log("warning", "the finalisation report was not acknowledged within 10 s");
  }
}

void StoreWriterNode::Store(const SnippetKey& key,
                            const aria::Snippet& snippet,
                            const oracle::CandidateSet& candidates,
                            Labels& labels) {
  const std::string mismatch = MeshMismatch(
      key, {{"snippet", snippet.mesh_sha256}, {"candidate set", candidates.mesh_sha256}});
  if (!mismatch.empty()) {  // parts of two scenes that share an id: store nothing
    Fail(mismatch);
    return;
  }
  try {
    AttachCandidates(candidates, &labels.labels);
  } catch (const ConfigError& error) {  // inconsistent messages: refuse loudly, store nothing
    Fail(error.what());
    return;
  }
  const bool stored = labels.labels.valid;
  if (stored) {  // durable on return; throws for a sample of another mesh than the scene's stored
    writer_.Add(
        dataset::MakeSample(snippet, labels.labels, labels.camera, options_.blocks, features_));
  }
  Outgoing<nbv_msgs_msg_dds__StoreAck_> ack;
  ack.msg.scene_id = ack.storage.String(key.first);
  ack.msg.snippet_id = key.second;
  ack.msg.stored = stored;
  ack.msg.store = ack.storage.String(store_dir_);
  ack_writer_.Publish(&ack);
  if (!stored) {
    runtime_->Log("warning",
                  key.first + "/" + std::to_string(key.second) +
                      " not stored: " + ToString(labels.labels.reason));
  }
}

ComponentInfo StoreWriterComponent() {
  class Writer : public Component {
   public:
    void RegisterParameters(ParameterSet* p) override {
      p->Add("store_dir", &store_dir_, "offline store directory (created or resumed)");
      store::RegisterParameters(&store_options_, p);
      oracle::RegisterParameters(&labeler_, p);  // registered for the signature the store records
      vin::RegisterParameters(&features_, p);    // of the vin_features block
      parameters_ = p;
    }
    int Run(Runtime* runtime) override {
      if (store_dir_.empty()) throw ConfigError("store_dir is required (--set store_dir=DIR)");
      if (std::find(store_options_.blocks.begin(), store_options_.blocks.end(), "depths") !=
          store_options_.blocks.end()) {
        throw ConfigError(
            "store.blocks = depths: candidate depth maps do not travel over DDS; record them "
            "with nbv_label --store-blocks depths");
      }

      store_options_.signatures["labeler_config_sha256"] =
          oracle::LabelerConfigSignature(*parameters_);
      return StoreWriterNode(runtime, store_dir_, store_options_, features_).Run();
    }

   private:
    std::string store_dir_;
    store::StoreOptions store_options_;
    oracle::LabelerOptions labeler_;
    vin::FeatureOptions features_;
    const ParameterSet* parameters_ = nullptr;
  };
  return {"store_writer",
          "Record labeled snippets into an offline store; acknowledge what is durable.",
          [] { return std::make_unique<Writer>(); }};
}

}  // namespace nbv::components
