// SPDX-License-Identifier: Apache-2.0
#include "components/nodes/store_replay_node.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "components/messages/conversions.h"
#include "dataset/labeled_sample.h"
#include "store/store_reader.h"
#include "util/errors.h"

namespace nbv::components {

StoreReplayNode::StoreReplayNode(Runtime* runtime, const StoreReplayOptions& options)
    : runtime_(runtime),
      options_(options),
      topics_(runtime->participant()),
      snippet_writer_(runtime, topics_.snippets, dds::WorkItemQos()),
      candidates_writer_(runtime, topics_.candidates, dds::WorkItemQos()),
      labels_writer_(runtime, topics_.oracle_labels, dds::WorkItemQos()),
      source_(
          runtime,
          topics_,
          options.source,
          [this](const SnippetKey& key) {
            DisposeSnippet(&snippet_writer_.writer(), key);
            DisposeSnippet(&candidates_writer_.writer(), key);
            DisposeSnippet(&labels_writer_.writer(), key);
          },
          [](const std::string&) {}) {}

int StoreReplayNode::Run() {
  const store::StoreReader reader(options_.store_dir);
  const nlohmann::json& signatures = reader.manifest().at("options").at("signatures");
  const std::string config_sha256 = signatures.value("labeler_config_sha256", "");
  std::vector<size_t> positions;
  if (options_.split.empty()) {
    for (size_t i = 0; i < reader.records().size(); ++i) positions.push_back(i);
  } else {
    positions = reader.Split(options_.split);
  }
  // Scenes in order of first appearance, each with its samples in index order.
  std::vector<std::pair<std::string, std::vector<size_t>>> scenes;
  for (const size_t position : positions) {
    const std::string& scene_id = reader.records()[position].scene_id;
    auto it = std::find_if(
        scenes.begin(), scenes.end(), [&](const auto& scene) { return scene.first == scene_id; });
    if (it == scenes.end()) it = scenes.insert(scenes.end(), {scene_id, {}});
    it->second.push_back(position);
  }
  runtime_->Log("info",
                "store " + options_.store_dir + ": replaying " + std::to_string(positions.size()) +
                    " samples of " + std::to_string(scenes.size()) + " scenes");
  for (const auto& [scene_id, samples] : scenes) {
    source_.BeginScene(scene_id, static_cast<int>(samples.size()));
    for (const size_t position : samples) {
      if (!source_.WaitForRoom()) return 0;
      const dataset::LabeledSnippet sample = dataset::ReadLabeledSample(reader.Load(position));
      const SnippetKey key{sample.snippet.scene_id, sample.snippet.index};
      auto snippet = ToMessage(sample.snippet);
      auto candidates =
          ToMessage(key.first, key.second, sample.labels.candidate_set, config_sha256);
      auto labels = ToMessage(sample.labels, sample.camera);
      if (!snippet_writer_.Publish(snippet.get()) ||
          !candidates_writer_.Publish(candidates.get()) || !labels_writer_.Publish(labels.get())) {
        return 0;  // stopped while blocked
      }
      source_.Published(key);
    }
    source_.EndScene();
  }
  return source_.Finish();
}

ComponentInfo StoreReplayComponent() {
  class Replay : public Component {
   public:
    void RegisterParameters(ParameterSet* p) override {
      p->Add("store_dir", &options_.store_dir, "finalised store directory to replay");
      p->Add("split", &options_.split, "replay only this split: train, val or test (empty: all)");
      components::RegisterParameters(&options_.source, p);
    }
    int Run(Runtime* runtime) override {
      if (options_.store_dir.empty())
        throw ConfigError("store_dir is required (--set store_dir=DIR)");
      if (!options_.split.empty() && options_.split != "train" && options_.split != "val" &&
          options_.split != "test") {
        throw ConfigError("split = '" + options_.split + "': expected train, val, test or empty");
      }
      return StoreReplayNode(runtime, options_).Run();
    }

   private:
    StoreReplayOptions options_;
  };
  return {"store_replay",
          "Publish a finished store's snippets, candidate sets and labels (the counterpart of "
          "store_writer).",
          [] { return std::make_unique<Replay>(); }};
}

}  // namespace nbv::components
