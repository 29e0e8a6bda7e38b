// SPDX-License-Identifier: Apache-2.0
// sensor_replay: reads Aria scenes and publishes each scene's mesh and its snippets, keeping at most
// max_in_flight snippets unacknowledged by the store (back-pressure), disposing each snippet once
// stored, and announcing the dataset (complete once every snippet is acknowledged).
#include <chrono>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "aria/scene.h"
#include "components/conversions.h"
#include "components/pipeline_topics.h"
#include "components/runtime.h"
#include "components/snippet_key.h"
#include "geometry/ply_io.h"

namespace nbv::components {
namespace {

struct ReplayOptions {
  std::string scene_dirs;   // comma-separated scene directories
  int max_in_flight = 8;    // snippets published but not yet acknowledged by the store
  double rate_hz = 0.0;     // at most this many snippets per second; 0: as fast as downstream keeps up
  aria::SnippetOptions snippets;
};

class SensorReplay {
 public:
  SensorReplay(Runtime* runtime, const ReplayOptions& options)
      : runtime_(runtime),
        options_(options),
        topics_(runtime->participant()),
        mesh_writer_(runtime->participant(), topics_.scene_mesh, dds::WorkItemQos()),
        dataset_writer_(runtime->participant(), topics_.dataset, dds::WorkItemQos()),
        snippet_writer_(runtime->participant(), topics_.snippets, dds::WorkItemQos()),
        ack_reader_(runtime->participant(), topics_.store_acks, dds::WorkItemQos()),
        waitset_(runtime->participant()) {
    waitset_.Attach(ack_reader_.get());
  }

  int Run() {
    std::stringstream list(options_.scene_dirs);
    for (std::string dir; std::getline(list, dir, ',');) {
      if (!dir.empty()) ReplayScene(dir);
      if (runtime_->ShouldStop()) return 0;
    }
    while (!pending_.empty() && !runtime_->ShouldStop()) ProcessAcks(std::chrono::milliseconds(200));
    if (runtime_->ShouldStop()) return 0;
    complete_ = true;
    PublishDataset();
    runtime_->Log("info", "dataset complete: " + std::to_string(acknowledged_) + " snippets stored or reported");
    runtime_->Heartbeat("finished", acknowledged_, skipped_.size(), "", true);
    // Stay until the store has the completed dataset (transient-local data leaves with its writer).
    dataset_writer_.WaitForAcks(std::chrono::seconds(30));
    return 0;
  }

 private:
  void ReplayScene(const std::string& dir) {
    std::unique_ptr<aria::AriaScene> scene;
    std::unique_ptr<aria::Snippetizer> snippetizer;
    geometry::TriangleMesh mesh;
    try {
      scene = std::make_unique<aria::AriaScene>(aria::LoadAriaScene(dir));
      if (!scene->mesh_path) throw std::runtime_error("no GT mesh (scene_ply_<id>.ply)");
      mesh = geometry::ReadPly(*scene->mesh_path);
      snippetizer = std::make_unique<aria::Snippetizer>(*scene, options_.snippets);
    } catch (const std::exception& error) {
      runtime_->Log("error", "skipping scene " + dir + ": " + error.what());
      skipped_.push_back(dir + ": " + error.what());
      PublishDataset();
      return;
    }
    const geometry::CameraCalibration* rgb = &scene->cameras.front();
    for (const auto& camera : scene->cameras) {
      if (camera.label == "camera-rgb") rgb = &camera;
    }
    auto mesh_message = ToMessage(scene->scene_id, mesh, *rgb);
    FillHeader(&mesh_message->msg.header, &mesh_message->storage, runtime_->name(), runtime_->NextSeq());
    mesh_writer_.Write(mesh_message->msg);
    current_scene_ = scene->scene_id;
    scenes_.push_back(scene->scene_id);
    counts_.push_back(snippetizer->num_snippets());
    PublishDataset();
    runtime_->Log("info", "scene " + scene->scene_id + ": " + std::to_string(snippetizer->num_snippets()) + " snippets");
    const auto period = options_.rate_hz > 0 ? std::chrono::duration<double>(1.0 / options_.rate_hz) : std::chrono::duration<double>(0);
    for (int i = 0; i < snippetizer->num_snippets(); ++i) {
      while (static_cast<int>(pending_.size()) >= options_.max_in_flight) {
        ProcessAcks(std::chrono::milliseconds(200));
        if (runtime_->ShouldStop()) return;
      }
      auto message = ToMessage(snippetizer->Make(i));
      FillHeader(&message->msg.header, &message->storage, runtime_->name(), runtime_->NextSeq());
      snippet_writer_.Write(message->msg, [&] { runtime_->Log("warning", "snippet writer blocked (back-pressure), retrying"); });
      pending_.insert({scene->scene_id, i});
      ++unacknowledged_in_scene_[scene->scene_id];
      ProcessAcks(std::chrono::milliseconds(0));
      if (period.count() > 0) std::this_thread::sleep_for(period);
    }
    current_scene_.clear();
    if (unacknowledged_in_scene_[scene->scene_id] == 0) DisposeMesh(scene->scene_id);
  }

  void DisposeMesh(const std::string& scene_id) {
    nbv_msg_SceneMesh key_sample{};
    key_sample.scene_id = const_cast<char*>(scene_id.c_str());
    mesh_writer_.Dispose(key_sample);
  }

  void ProcessAcks(std::chrono::milliseconds wait) {
    if (wait.count() > 0) waitset_.Wait(wait);
    ack_reader_.Take([&](const nbv_msg_StoreAck& ack) {
      const SnippetKey key{ack.scene_id, ack.snippet_id};
      if (pending_.erase(key) == 0) return;
      ++acknowledged_;
      DisposeSnippet(&snippet_writer_, key);  // stored: late joiners no longer need it
      // A scene's mesh goes once all its snippets are published and acknowledged.
      if (--unacknowledged_in_scene_[key.first] == 0 && key.first != current_scene_) DisposeMesh(key.first);
    });
    runtime_->Heartbeat("running", acknowledged_, skipped_.size(), "");
  }

  void PublishDataset() {
    Outgoing<nbv_msg_Dataset> out;
    out.msg.source = out.storage.String(runtime_->name());
    FillHeader(&out.msg.header, &out.storage, runtime_->name(), runtime_->NextSeq());
    out.storage.Strings(&out.msg.scene_ids, scenes_);
    out.storage.Set(&out.msg.snippets_per_scene, counts_);
    out.storage.Strings(&out.msg.skipped_scenes, skipped_);
    out.msg.complete = complete_;
    dataset_writer_.Write(out.msg);
  }

  Runtime* runtime_;
  ReplayOptions options_;
  PipelineTopics topics_;
  dds::Writer<nbv_msg_SceneMesh> mesh_writer_;
  dds::Writer<nbv_msg_Dataset> dataset_writer_;
  dds::Writer<nbv_msg_Snippet> snippet_writer_;
  dds::Reader<nbv_msg_StoreAck> ack_reader_;
  dds::WaitSet waitset_;
  std::set<SnippetKey> pending_;
  std::map<std::string, int> unacknowledged_in_scene_;
  std::string current_scene_;  // the scene being published (its mesh stays)
  std::vector<std::string> scenes_, skipped_;
  std::vector<int32_t> counts_;
  uint64_t acknowledged_ = 0;
  bool complete_ = false;
};

}  // namespace
}  // namespace nbv::components

int main(int argc, char** argv) {
  using namespace nbv::components;
  ReplayOptions options;
  return RunComponentMain(
      argc, argv, "sensor_replay", "Publish Aria scenes' meshes and 2 s snippets for labeling.",
      [&](nbv::ParameterSet* p) {
        p->Add("scene_dirs", &options.scene_dirs, "comma-separated scene directories");
        p->Add("max_in_flight", &options.max_in_flight, "snippets published and not yet acknowledged by the store");
        p->Add("rate_hz", &options.rate_hz, "at most this many snippets per second (0: as fast as downstream)");
        nbv::aria::RegisterParameters("snippets", &options.snippets, p);
      },
      [&](Runtime* runtime) { return SensorReplay(runtime, options).Run(); });
}
