// SPDX-License-Identifier: Apache-2.0
#include "components/nodes/dataset_source.h"

#include <algorithm>
#include <cmath>
#include <thread>

#include "util/errors.h"
#include "util/options_check.h"

namespace nbv::components {

void RegisterParameters(DatasetSourceOptions* options, ParameterSet* parameters) {
  parameters->Add("max_in_flight",
                  &options->max_in_flight,
                  "snippets published and not yet acknowledged by the store");
  parameters->Add("rate_hz",
                  &options->rate_hz,
                  "at most this many snippets per second (0: as fast as downstream)");
  parameters->Add("keep_stored",
                  &options->keep_stored,
                  "keep stored snippets alive and stay until stopped (closed loop)");
}

bool DatasetSourceOptions::Check(std::string* error) const {
  return OptionsCheck("DatasetSourceOptions", error)
      .Require(max_in_flight >= 1, "max_in_flight", "max_in_flight >= 1", max_in_flight)
      .Require(std::isfinite(rate_hz) && rate_hz >= 0, "rate_hz", "finite, >= 0", rate_hz)
      .ok();
}

DatasetSource::DatasetSource(Runtime* runtime,
                             const PipelineTopics& topics,
                             const DatasetSourceOptions& options,
                             std::function<void(const SnippetKey&)> on_stored,
                             std::function<void(const std::string&)> on_scene_stored)
    : runtime_(runtime),
      options_(options),
      on_stored_(std::move(on_stored)),
      on_scene_stored_(std::move(on_scene_stored)),
      dataset_writer_(runtime, topics.dataset, dds::WorkItemQos()),
      ack_reader_(runtime->participant(), topics.store_acks, dds::WorkItemQos()),
      waitset_(runtime->MakeWaitSet()) {
  std::string error;
  if (!options_.Check(&error)) throw ConfigError(error);
  waitset_.Attach(ack_reader_.get());
}

void DatasetSource::Skip(const std::string& what) {
  runtime_->Log("error", "skipping scene " + what);
  skipped_.push_back(what);
  PublishDataset();
}

void DatasetSource::BeginScene(const std::string& scene_id, int snippets) {
  current_scene_ = scene_id;
  scenes_.push_back(scene_id);
  counts_.push_back(snippets);
  PublishDataset();
}

bool DatasetSource::WaitForRoom() {
  while (static_cast<int>(pending_.size()) >= options_.max_in_flight) {
    if (options_.live) {
      ProcessAcks(std::chrono::milliseconds(0));
      while (!publication_order_.empty() && pending_.count(publication_order_.front()) == 0)
        publication_order_.pop_front();
      if (static_cast<int>(pending_.size()) >= options_.max_in_flight)
        Drop(publication_order_.front());
      continue;
    }
    ProcessAcks(std::chrono::milliseconds(200));
    if (runtime_->ShouldStop()) return false;
  }
  return !runtime_->ShouldStop();
}

void DatasetSource::Drop(const SnippetKey& key) {
  if (pending_.erase(key) == 0) return;
  ++dropped_;
  Release(key);
}

void DatasetSource::Published(const SnippetKey& key) {
  pending_.insert(key);
  if (options_.live) publication_order_.push_back(key);
  ++unacknowledged_in_scene_[key.first];
  ProcessAcks(std::chrono::milliseconds(0));
  if (options_.rate_hz > 0)
    std::this_thread::sleep_for(std::chrono::duration<double>(1.0 / options_.rate_hz));
}

void DatasetSource::EndScene() {
  const std::string scene = current_scene_;
  current_scene_.clear();
  if (unacknowledged_in_scene_[scene] == 0 && !options_.keep_stored) on_scene_stored_(scene);
}

int DatasetSource::Finish() {
  all_published_ = true;
  PublishDataset();
  const auto linger_until = std::chrono::steady_clock::now() + kLiveLinger;
  while (!pending_.empty() && !runtime_->ShouldStop()) {
    ProcessAcks(std::chrono::milliseconds(200));
    if (options_.live && std::chrono::steady_clock::now() > linger_until) {
      for (const SnippetKey& key : std::set<SnippetKey>(pending_)) Drop(key);
    }
  }
  if (runtime_->ShouldStop()) return 0;
  complete_ = true;
  PublishDataset();
  runtime_->Log(
      "info",
      "dataset complete: " + std::to_string(acknowledged_) + " snippets stored or reported" +
          (dropped_ > 0 ? ", " + std::to_string(dropped_) + " dropped unacknowledged (live replay)"
                        : ""));
  runtime_->Heartbeat("finished", acknowledged_, skipped_.size(), "", true);
  // Stay until every store that acknowledged a snippet reports that it is finalised: the completed
  // dataset (transient-local) leaves with this writer, and a store writer that restarts before it
  // has finalised needs it again.
  auto all_finalized = [&] {
    return std::all_of(stores_.begin(), stores_.end(), [&](const std::string& store) {
      return finalized_stores_.count(store) > 0;
    });
  };
  auto last_log = std::chrono::steady_clock::now();
  while (!stores_.empty() && !all_finalized() && !runtime_->ShouldStop()) {
    ProcessAcks(std::chrono::milliseconds(200));
    if (std::chrono::steady_clock::now() - last_log > std::chrono::seconds(10)) {
      last_log = std::chrono::steady_clock::now();
      runtime_->Log("info", "waiting for the store to report that it is finalised");
    }
  }
  if (stores_.empty() && !dataset_writer_.writer().WaitForAcks(std::chrono::seconds(30))) {
    runtime_->Log("warning", "the completed dataset was not acknowledged within 30 s");
  }
  while (options_.keep_stored && !runtime_->ShouldStop())
    ProcessAcks(std::chrono::milliseconds(200));
  return 0;
}

void DatasetSource::ProcessAcks(std::chrono::milliseconds wait) {
  if (wait.count() > 0) waitset_.Wait(wait);
  ack_reader_.Take([&](const nbv_msgs_msg_dds__StoreAck_& ack) {
    if (ack.finalized) {
      if (ack.scene_id == runtime_->name()) finalized_stores_.insert(ack.store);
      return;
    }
    const SnippetKey key{ack.scene_id, ack.snippet_id};
    if (pending_.erase(key) == 0) return;
    stores_.insert(ack.store);
    ++acknowledged_;
    Release(key);
  });
  runtime_->Heartbeat("running", acknowledged_, skipped_.size(), "");
}

void DatasetSource::Release(const SnippetKey& key) {
  if (options_.keep_stored) return;
  on_stored_(key);  // stored: late joiners no longer need it
  // A scene's last parts go once all its snippets are published and acknowledged.
  if (--unacknowledged_in_scene_[key.first] == 0 && key.first != current_scene_)
    on_scene_stored_(key.first);
}

void DatasetSource::PublishDataset() {
  Outgoing<nbv_msgs_msg_dds__Dataset_> out;
  out.msg.source = out.storage.String(runtime_->name());
  out.storage.Strings(&out.msg.scene_ids, scenes_);
  out.storage.Set(&out.msg.snippets_per_scene, counts_);
  out.storage.Strings(&out.msg.skipped_scenes, skipped_);
  out.msg.complete = complete_;
  out.msg.all_published = all_published_;
  dataset_writer_.Publish(&out);
}

}  // namespace nbv::components
