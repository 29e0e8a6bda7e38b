// SPDX-License-Identifier: Apache-2.0
#include "components/sensor_replay_node.h"

#include <chrono>
#include <thread>

#include "aria/scene.h"
#include "components/conversions.h"
#include "geometry/ply_io.h"
#include "util/csv_reader.h"
#include "util/errors.h"
#include "util/index_range.h"

namespace nbv::components {

SensorReplayNode::SensorReplayNode(Runtime* runtime, const SensorReplayOptions& options)
    : runtime_(runtime),
      options_(options),
      topics_(runtime->participant()),
      mesh_writer_(runtime, topics_.scene_mesh, dds::WorkItemQos()),
      dataset_writer_(runtime, topics_.dataset, dds::WorkItemQos()),
      snippet_writer_(runtime, topics_.snippets, dds::WorkItemQos()),
      ack_reader_(runtime->participant(), topics_.store_acks, dds::WorkItemQos()),
      waitset_(runtime->MakeWaitSet()) {
  waitset_.Attach(ack_reader_.get());
}

int SensorReplayNode::Run() {
  const std::vector<std::string> dirs = SplitList(options_.scene_dirs);
  const IndexRange range = options_.snippet_range.empty()
                               ? IndexRange{}
                               : ParseIndexRange(options_.snippet_range, "snippet_range");
  // A second scene of an id would share the first's mesh key and store keys: reported, skipped.
  const std::map<size_t, std::string> duplicates = aria::DuplicateSceneIds(dirs);
  for (size_t i = 0; i < dirs.size(); ++i) {
    const std::string& dir = dirs[i];
    if (const auto duplicate = duplicates.find(i); duplicate != duplicates.end()) {
      runtime_->Log("error", "skipping scene " + duplicate->second);
      skipped_.push_back(duplicate->second);
      PublishDataset();
      continue;
    }
    ReplayScene(dir, range);
    if (runtime_->ShouldStop()) return 0;
  }
  all_published_ = true;
  PublishDataset();
  while (!pending_.empty() && !runtime_->ShouldStop()) ProcessAcks(std::chrono::milliseconds(200));
  if (runtime_->ShouldStop()) return 0;
  complete_ = true;
  PublishDataset();
  runtime_->Log(
      "info",
      "dataset complete: " + std::to_string(acknowledged_) + " snippets stored or reported");
  runtime_->Heartbeat("finished", acknowledged_, skipped_.size(), "", true);
  // Stay until the store has the completed dataset (transient-local data leaves with its writer).
  if (!dataset_writer_.writer().WaitForAcks(std::chrono::seconds(30))) {
    runtime_->Log("warning", "the completed dataset was not acknowledged within 30 s");
  }
  while (options_.keep_stored && !runtime_->ShouldStop())
    ProcessAcks(std::chrono::milliseconds(200));
  return 0;
}

void SensorReplayNode::ReplayScene(const std::string& dir, const IndexRange& range) {
  std::unique_ptr<aria::AriaScene> scene;
  std::unique_ptr<aria::Snippetizer> snippetizer;
  geometry::TriangleMesh mesh;
  try {
    scene = std::make_unique<aria::AriaScene>(aria::LoadAriaScene(dir));
    if (!scene->mesh_path) throw ParseError(dir, "no GT mesh (scene_ply_<id>.ply, or mesh_path)");
    mesh = geometry::ReadPly(*scene->mesh_path);
    if (mesh.num_faces() == 0) throw ParseError(*scene->mesh_path, "the GT mesh has no faces");
    snippetizer = std::make_unique<aria::Snippetizer>(*scene, options_.snippets);
  } catch (const std::exception& error) {
    runtime_->Log("error", "skipping scene " + dir + ": " + error.what());
    skipped_.push_back(dir + ": " + error.what());
    PublishDataset();
    return;
  }
  const int end = range.end < 0 ? snippetizer->num_snippets()
                                : std::min(range.end, snippetizer->num_snippets());
  const int first = std::min(range.first, end);
  auto mesh_message = ToMessage(scene->scene_id, mesh, scene->RgbCamera());
  if (!mesh_writer_.Publish(mesh_message.get())) return;
  current_scene_ = scene->scene_id;
  scenes_.push_back(scene->scene_id);
  counts_.push_back(end - first);
  PublishDataset();
  runtime_->Log("info",
                "scene " + scene->scene_id + ": " + std::to_string(end - first) + " of " +
                    std::to_string(snippetizer->num_snippets()) + " snippets");
  const auto period = options_.rate_hz > 0 ? std::chrono::duration<double>(1.0 / options_.rate_hz)
                                           : std::chrono::duration<double>(0);
  for (int i = first; i < end; ++i) {
    while (static_cast<int>(pending_.size()) >= options_.max_in_flight) {
      ProcessAcks(std::chrono::milliseconds(200));
      if (runtime_->ShouldStop()) return;
    }
    auto message = ToMessage(snippetizer->Make(i));
    if (!snippet_writer_.Publish(message.get())) return;
    pending_.insert({scene->scene_id, i});
    ++unacknowledged_in_scene_[scene->scene_id];
    ProcessAcks(std::chrono::milliseconds(0));
    if (period.count() > 0) std::this_thread::sleep_for(period);
  }
  current_scene_.clear();
  if (unacknowledged_in_scene_[scene->scene_id] == 0 && !options_.keep_stored)
    DisposeMesh(scene->scene_id);
}

void SensorReplayNode::DisposeMesh(const std::string& scene_id) {
  nbv_msg_SceneMesh key_sample{};
  key_sample.scene_id = const_cast<char*>(scene_id.c_str());
  mesh_writer_.writer().Dispose(key_sample);
}

void SensorReplayNode::ProcessAcks(std::chrono::milliseconds wait) {
  if (wait.count() > 0) waitset_.Wait(wait);
  ack_reader_.Take([&](const nbv_msg_StoreAck& ack) {
    const SnippetKey key{ack.scene_id, ack.snippet_id};
    if (pending_.erase(key) == 0) return;
    ++acknowledged_;
    if (options_.keep_stored) return;
    DisposeSnippet(&snippet_writer_.writer(), key);  // stored: late joiners no longer need it
    // A scene's mesh goes once all its snippets are published and acknowledged.
    if (--unacknowledged_in_scene_[key.first] == 0 && key.first != current_scene_)
      DisposeMesh(key.first);
  });
  runtime_->Heartbeat("running", acknowledged_, skipped_.size(), "");
}

void SensorReplayNode::PublishDataset() {
  Outgoing<nbv_msg_Dataset> out;
  out.msg.source = out.storage.String(runtime_->name());
  out.storage.Strings(&out.msg.scene_ids, scenes_);
  out.storage.Set(&out.msg.snippets_per_scene, counts_);
  out.storage.Strings(&out.msg.skipped_scenes, skipped_);
  out.msg.complete = complete_;
  out.msg.all_published = all_published_;
  dataset_writer_.Publish(&out);
}

ComponentInfo SensorReplayComponent() {
  class Replay : public Component {
   public:
    void RegisterParameters(ParameterSet* p) override {
      p->Add("scene_dirs", &options_.scene_dirs, "comma-separated scene directories");
      p->Add("max_in_flight",
             &options_.max_in_flight,
             "snippets published and not yet acknowledged by the store");
      p->Add("rate_hz",
             &options_.rate_hz,
             "at most this many snippets per second (0: as fast as downstream)");
      p->Add("keep_stored",
             &options_.keep_stored,
             "keep stored snippets and meshes alive and stay until stopped (closed loop)");
      p->Add("snippet_range",
             &options_.snippet_range,
             "snippets of each scene to publish, A:B (half-open), A: or :B (empty: all)");
      aria::RegisterParameters("snippets", &options_.snippets, p);
    }
    int Run(Runtime* runtime) override { return SensorReplayNode(runtime, options_).Run(); }

   private:
    SensorReplayOptions options_;
  };
  return {"sensor_replay", "Publish Aria scenes' meshes and 2 s snippets for labeling.", [] {
            return std::make_unique<Replay>();
          }};
}

}  // namespace nbv::components
