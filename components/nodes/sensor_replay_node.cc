// SPDX-License-Identifier: Apache-2.0
#include "components/nodes/sensor_replay_node.h"

#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <thread>

#include "aria/entities.h"
#include "aria/scene.h"
#include "components/messages/conversions.h"
#include "geometry/ply_io.h"
#include "util/csv_reader.h"
#include "util/errors.h"
#include "util/index_range.h"

namespace nbv::components {

const EnumNames<ReplayPace>& ReplayPaceNames() {
  static const EnumNames<ReplayPace> names(
      "replay pace", {{ReplayPace::kFast, "fast"}, {ReplayPace::kRealtime, "realtime"}});
  return names;
}

namespace {

SensorReplayOptions Checked(SensorReplayOptions options) {
  if (!(std::isfinite(options.speed) && options.speed > 0))
    throw ConfigError("sensor_replay: speed = " + std::to_string(options.speed) +
                      "; violated: finite, > 0");
  options.source.live = options.pace == ReplayPace::kRealtime;
  return options;
}

}  // namespace

SensorReplayNode::SensorReplayNode(Runtime* runtime, const SensorReplayOptions& options)
    : runtime_(runtime),
      options_(Checked(options)),
      topics_(runtime->participant()),
      calibration_writer_(runtime, topics_.scene_calibration, dds::WorkItemQos()),
      mesh_writer_(runtime, topics_.scene_mesh, dds::WorkItemQos()),
      snippet_writer_(runtime, topics_.snippets, dds::WorkItemQos()),
      source_(
          runtime,
          topics_,
          options_.source,
          [this](const SnippetKey& key) { DisposeSnippet(&snippet_writer_.writer(), key); },
          [this](const std::string& scene_id) { DisposeScene(scene_id); }) {}

int SensorReplayNode::Run() {
  const std::vector<std::string> dirs = SplitList(options_.scene_dirs);
  const std::vector<std::string> meshes = SplitList(options_.mesh_paths);
  if (!meshes.empty() && meshes.size() != dirs.size())
    throw ConfigError("mesh_paths lists " + std::to_string(meshes.size()) + " meshes for " +
                      std::to_string(dirs.size()) + " scene_dirs: one per scene, or none");
  const IndexRange range = options_.snippet_range.empty()
                               ? IndexRange{}
                               : ParseIndexRange(options_.snippet_range, "snippet_range");
  // A second scene of an id would share the first's mesh key and store keys: reported, skipped.
  const std::map<size_t, std::string> duplicates = aria::DuplicateSceneIds(dirs);
  for (size_t i = 0; i < dirs.size(); ++i) {
    if (const auto duplicate = duplicates.find(i); duplicate != duplicates.end()) {
      source_.Skip(duplicate->second);
      continue;
    }
    ReplayScene(dirs[i], meshes.empty() ? "" : meshes[i], range);
    if (runtime_->ShouldStop()) return 0;
  }
  return source_.Finish();
}

void SensorReplayNode::ReplayScene(const std::string& dir,
                                   const std::string& mesh_path,
                                   const IndexRange& range) {
  std::unique_ptr<aria::AriaScene> scene;
  std::unique_ptr<aria::Snippetizer> snippetizer;
  std::optional<geometry::TriangleMesh> mesh;
  geometry::CameraCalibration rgb;
  std::vector<aria::Entity> entities;
  try {
    aria::SceneLoadOptions load = options_.scene;
    if (!mesh_path.empty()) load.mesh_path = mesh_path;
    scene = std::make_unique<aria::AriaScene>(aria::LoadAriaScene(dir, load));
    rgb = scene->RgbCamera();
    if (scene->mesh_path) {
      mesh = geometry::ReadPly(*scene->mesh_path, nullptr, load.world_bound_m);
      if (mesh->num_faces() == 0) throw ParseError(*scene->mesh_path, "the GT mesh has no faces");
    }
    snippetizer = std::make_unique<aria::Snippetizer>(*scene, options_.snippets);
    entities = aria::ReadEntities(dir, load.world_bound_m);
  } catch (const std::exception& error) {
    source_.Skip(dir + ": " + error.what());
    return;
  }
  const int end = range.end < 0 ? snippetizer->num_snippets()
                                : std::min(range.end, snippetizer->num_snippets());
  const int first = std::min(range.first, end);
  const std::string mesh_sha256 = mesh ? geometry::ContentSha256(*mesh) : "";
  if (!calibration_writer_.Publish(ToMessage(scene->scene_id, rgb, mesh_sha256, entities).get()))
    return;
  if (mesh) {
    if (!mesh_writer_.Publish(ToMessage(scene->scene_id, *mesh, mesh_sha256).get())) return;
    scenes_with_mesh_.insert(scene->scene_id);
  }
  source_.BeginScene(scene->scene_id, end - first);
  runtime_->Log("info",
                "scene " + scene->scene_id + ": " + std::to_string(end - first) + " of " +
                    std::to_string(snippetizer->num_snippets()) + " snippets" +
                    (mesh ? "" : ", no GT mesh (calibration and snippets only)"));
  const auto scene_start = std::chrono::steady_clock::now();
  const int64_t recording_start_us =
      scene->trajectory.poses.empty() ? 0 : scene->trajectory.poses.front().timestamp_us;
  for (int i = first; i < end; ++i) {
    if (!source_.WaitForRoom()) return;
    aria::Snippet snippet = snippetizer->Make(i);
    if (options_.pace == ReplayPace::kRealtime) {
      const auto due =
          scene_start +
          std::chrono::duration_cast<std::chrono::steady_clock::duration>(
              std::chrono::duration<double>((snippet.timestamps_us.back() - recording_start_us) *
                                            1e-6 / options_.speed));
      // In short sleeps, so that a stop request is honoured at once.
      while (!runtime_->ShouldStop() && std::chrono::steady_clock::now() < due) {
        std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(
            std::chrono::milliseconds(50), due - std::chrono::steady_clock::now()));
      }
      if (runtime_->ShouldStop()) return;
    }
    snippet.mesh_sha256 = mesh_sha256;
    auto message = ToMessage(snippet);
    if (!snippet_writer_.Publish(message.get())) return;
    source_.Published({scene->scene_id, i});
  }
  source_.EndScene();
}

void SensorReplayNode::DisposeScene(const std::string& scene_id) {
  if (scenes_with_mesh_.erase(scene_id) > 0) {
    nbv_msgs_msg_dds__SceneMesh_ mesh_key{};
    mesh_key.scene_id = const_cast<char*>(scene_id.c_str());
    mesh_writer_.writer().Dispose(mesh_key);
  }
  nbv_msgs_msg_dds__SceneCalibration_ calibration_key{};
  calibration_key.scene_id = const_cast<char*>(scene_id.c_str());
  calibration_writer_.writer().Dispose(calibration_key);
}

ComponentInfo SensorReplayComponent() {
  class Replay : public Component {
   public:
    void RegisterParameters(ParameterSet* p) override {
      p->Add("scene_dirs",
             &options_.scene_dirs,
             "comma-separated scene directories: ASE, MPS or ATEK shards (shards-0000.tar)");
      p->Add("mesh_paths",
             &options_.mesh_paths,
             "comma-separated GT meshes, one per scene (empty: each scene's scene_ply_<id>.ply "
             "when it has one; a scene without a mesh publishes calibration and snippets only)");
      components::RegisterParameters(&options_.source, p);
      p->AddEnum(
          "pace",
          &options_.pace,
          ReplayPaceNames(),
          "fast: as fast as the store keeps up; realtime: each snippet when its last frame's "
          "time has come, never waiting for a store (a device)");
      p->Add("speed", &options_.speed, "realtime pace: recording seconds per wall second");
      p->Add("snippet_range",
             &options_.snippet_range,
             "snippets of each scene to publish, A:B (half-open), A: or :B (empty: all)");
      aria::RegisterParameters("snippets", &options_.snippets, p);
      aria::RegisterParameters(&options_.scene, p);
    }
    int Run(Runtime* runtime) override { return SensorReplayNode(runtime, options_).Run(); }

   private:
    SensorReplayOptions options_;
  };
  return {"sensor_replay",
          "Publish Aria scenes' calibrations, GT meshes (when they have one) and 2 s snippets.",
          [] { return std::make_unique<Replay>(); }};
}

}  // namespace nbv::components
