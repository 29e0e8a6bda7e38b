// SPDX-License-Identifier: Apache-2.0
// store_writer: joins each snippet with its candidates and labels, writes the sample through
// store::StoreWriter, and acknowledges it only once it is durable. Finalises the store when the
// replay reports the dataset complete (every snippet acknowledged). Restarting resumes the store.
#include <map>
#include <memory>
#include <set>

#include "components/conversions.h"
#include "components/pipeline_topics.h"
#include "components/runtime.h"
#include "components/snippet_key.h"
#include "oracle/oracle_parameters.h"
#include "store/sample.h"
#include "store/store_writer.h"
#include "util/errors.h"

namespace nbv::components {
namespace {

class StoreWriterNode {
 public:
  StoreWriterNode(Runtime* runtime, const std::string& store_dir, const store::StoreOptions& options)
      : runtime_(runtime),
        store_dir_(store_dir),
        writer_(store_dir, options),
        topics_(runtime->participant()),
        dataset_reader_(runtime->participant(), topics_.dataset, dds::WorkItemQos()),
        snippet_reader_(runtime->participant(), topics_.snippets, dds::WorkItemQos()),
        candidates_reader_(runtime->participant(), topics_.candidates, dds::WorkItemQos()),
        labels_reader_(runtime->participant(), topics_.oracle_labels, dds::WorkItemQos()),
        ack_writer_(runtime->participant(), topics_.store_acks, dds::WorkItemQos()),
        waitset_(runtime->participant()) {
    for (const dds_entity_t reader : {dataset_reader_.get(), snippet_reader_.get(), candidates_reader_.get(),
                                      labels_reader_.get()}) {
      waitset_.Attach(reader);
    }
    runtime_->Log("info", "store " + store_dir + ": " + std::to_string(writer_.size()) + " samples already stored");
  }

  int Run() {
    while (!runtime_->ShouldStop()) {
      waitset_.Wait(std::chrono::milliseconds(200));
      dataset_reader_.Take([&](const nbv_msg_Dataset& msg) { dataset_complete_ = msg.complete; });
      snippet_reader_.Take([&](const nbv_msg_Snippet& msg) {
        work_[{msg.scene_id, msg.snippet_id}].snippet = std::make_unique<aria::Snippet>(FromMessage(msg));
      }, [&](const nbv_msg_Snippet& msg) { work_.erase({msg.scene_id, msg.snippet_id}); });
      candidates_reader_.Take([&](const nbv_msg_CandidateSet& msg) {
        work_[{msg.scene_id, msg.snippet_id}].candidates = std::make_unique<oracle::CandidateSet>(FromMessage(msg));
      });
      labels_reader_.Take([&](const nbv_msg_OracleLabels& msg) {
        Work& work = work_[{msg.scene_id, msg.snippet_id}];
        work.camera = std::make_unique<geometry::CameraModel>(CameraFromMessage(msg.camera));
        work.labels = std::make_unique<oracle::SnippetLabels>(FromMessage(msg));
      });
      for (auto it = work_.begin(); it != work_.end();) {
        Work& work = it->second;
        if (!work.snippet || !work.candidates || !work.labels) {
          ++it;
          continue;
        }
        Store(it->first, work);
        it = work_.erase(it);
      }
      runtime_->Heartbeat("running", writer_.size(), 0, "");
      if (dataset_complete_) {
        const store::FinalizeSummary summary = writer_.Finalize();
        runtime_->Log("info", "store " + store_dir_ + " finalised: " + std::to_string(summary.samples) + " samples, " +
                                  std::to_string(summary.shards) + " shards");
        runtime_->Heartbeat("finished", summary.samples, 0, "", true);
        return 0;
      }
    }
    return 0;
  }

 private:
  struct Work {
    std::unique_ptr<aria::Snippet> snippet;
    std::unique_ptr<oracle::CandidateSet> candidates;
    std::unique_ptr<oracle::SnippetLabels> labels;  // without candidates until both have arrived
    std::unique_ptr<geometry::CameraModel> camera;
  };

  void Store(const SnippetKey& key, Work& work) {
    oracle::SnippetLabels& labels = *work.labels;
    AttachCandidates(*work.candidates, &labels);
    const bool stored = labels.valid;
    if (stored) writer_.Add(store::MakeSample(*work.snippet, labels, *work.camera, {}));  // durable on return
    Outgoing<nbv_msg_StoreAck> ack;
    ack.msg.scene_id = ack.storage.String(key.first);
    ack.msg.snippet_id = key.second;
    FillHeader(&ack.msg.header, &ack.storage, runtime_->name(), runtime_->NextSeq());
    ack.msg.stored = stored;
    ack.msg.store = ack.storage.String(store_dir_);
    ack_writer_.Write(ack.msg);
    if (!stored) runtime_->Log("warning", key.first + "/" + std::to_string(key.second) + " not stored: " + labels.reason);
  }

  Runtime* runtime_;
  std::string store_dir_;
  store::StoreWriter writer_;
  PipelineTopics topics_;
  dds::Reader<nbv_msg_Dataset> dataset_reader_;
  dds::Reader<nbv_msg_Snippet> snippet_reader_;
  dds::Reader<nbv_msg_CandidateSet> candidates_reader_;
  dds::Reader<nbv_msg_OracleLabels> labels_reader_;
  dds::Writer<nbv_msg_StoreAck> ack_writer_;
  dds::WaitSet waitset_;
  std::map<SnippetKey, Work> work_;
  bool dataset_complete_ = false;
};

}  // namespace
}  // namespace nbv::components

int main(int argc, char** argv) {
  using namespace nbv::components;
  nbv::oracle::LabelerOptions labeler;  // registered for the signature the store records
  nbv::store::StoreOptions store_options;
  std::string store_dir;
  nbv::ParameterSet* registered = nullptr;
  return RunComponentMain(
      argc, argv, "store_writer", "Record labeled snippets into an offline store; acknowledge what is durable.",
      [&](nbv::ParameterSet* p) {
        p->Add("store_dir", &store_dir, "offline store directory (created or resumed)");
        nbv::store::RegisterParameters(&store_options, p);
        nbv::oracle::RegisterParameters(&labeler, p);
        registered = p;
      },
      [&](Runtime* runtime) {
        if (store_dir.empty()) throw nbv::ConfigError("store_dir is required (--set store_dir=DIR)");
        store_options.signatures["labeler_config_sha256"] = nbv::oracle::LabelerConfigSignature(*registered);
        return StoreWriterNode(runtime, store_dir, store_options).Run();
      });
}
