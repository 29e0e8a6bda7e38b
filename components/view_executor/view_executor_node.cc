// SPDX-License-Identifier: Apache-2.0
#include "components/view_executor/view_executor_node.h"

#include <filesystem>

#include "components/messages/conversions.h"
#include "planner/policies.h"
#include "planner/rollout_report.h"
#include "util/atomic_file.h"
#include "util/errors.h"
#include "util/random.h"
#include "util/sha256.h"

namespace nbv::components {
namespace {

// The steps the journal holds are valid only for the configuration that made them.
std::string JournalPath(const std::string& state_dir, const std::string& signature) {
  if (state_dir.empty()) throw ConfigError("view_executor: state_dir is required");
  std::filesystem::create_directories(state_dir);
  return state_dir + "/view_executor_" + signature.substr(0, 16) + ".jsonl";
}

// Planner types meet the IDL here, in the one component that sees them.
std::unique_ptr<Outgoing<nbv_msgs_msg_dds__EpisodeStep_>> ToMessage(
    const planner::EpisodeResult& episode, const planner::StepRecord& s, bool last) {
  auto out = std::make_unique<Outgoing<nbv_msgs_msg_dds__EpisodeStep_>>();
  nbv_msgs_msg_dds__EpisodeStep_& m = out->msg;
  m.scene_id = out->storage.String(episode.scene_id);
  m.start_snippet = episode.start_snippet;
  m.step = s.step;
  m.policy = out->storage.String(episode.policy);
  m.candidates = s.candidates;
  m.chosen_index = s.chosen_index;
  m.chosen_shell_index = s.shell_index;
  PoseTo7(s.T_world_cam, m.t_world_cam);
  PoseTo7(s.T_world_rig, m.t_world_rig);
  m.rri = s.rri;
  m.added_points = s.added_points;
  m.reconstruction_points = s.reconstruction_points;
  m.points_in_region = s.metrics.num_points;
  m.accuracy = s.metrics.accuracy;
  m.completeness = s.metrics.completeness;
  m.chamfer = s.metrics.chamfer;
  m.precision = s.metrics.precision;
  m.recall = s.metrics.recall;
  m.fscore = s.metrics.fscore;
  m.path_length_m = s.path_length_m;
  m.last = last;
  m.ended_early = out->storage.String(last ? episode.ended_early : "");
  return out;
}

}  // namespace

ViewExecutorNode::ViewExecutorNode(Runtime* runtime,
                                   const ViewExecutorOptions& options,
                                   const std::string& labeler_sha256,
                                   const std::string& planner_parameters)
    : runtime_(runtime),
      options_(options),
      config_sha256_(labeler_sha256),
      journal_(JournalPath(options.state_dir, Sha256Hex(labeler_sha256 + planner_parameters))),
      topics_(runtime->participant()),
      calibration_reader_(runtime->participant(), topics_.scene_calibration, dds::WorkItemQos()),
      mesh_reader_(runtime->participant(), topics_.scene_mesh, dds::WorkItemQos()),
      dataset_reader_(runtime->participant(), topics_.dataset, dds::WorkItemQos()),
      snippet_reader_(runtime->participant(), topics_.snippets, dds::WorkItemQos()),
      candidates_reader_(runtime->participant(), topics_.candidates, dds::WorkItemQos()),
      scores_reader_(runtime->participant(), topics_.vin_scores, dds::WorkItemQos()),
      focus_reader_(runtime->participant(), topics_.focus, dds::WorkItemQos()),
      snippet_writer_(runtime, topics_.snippets, dds::WorkItemQos()),
      step_writer_(runtime, topics_.episode_steps, dds::WorkItemQos()),
      dataset_writer_(runtime, topics_.dataset, dds::WorkItemQos()),
      ack_reader_(runtime->participant(), topics_.store_acks, dds::WorkItemQos()),
      waitset_(runtime->MakeWaitSet()) {
  std::string error;
  if (!options.episode.Check(&error) || !options.labeler.Check(&error)) throw ConfigError(error);
  for (const dds_entity_t reader : {calibration_reader_.get(),
                                    mesh_reader_.get(),
                                    dataset_reader_.get(),
                                    snippet_reader_.get(),
                                    candidates_reader_.get(),
                                    scores_reader_.get(),
                                    focus_reader_.get(),
                                    ack_reader_.get()}) {
    waitset_.Attach(reader);
  }
  runtime_->Log("info", "journal " + journal_.path());
  // Announced before the replay can complete, so store_writer waits for the episodes too.
  if (options_.record_to_store) PublishDataset(false);
}

void ViewExecutorNode::CompleteScene(Scene* scene) {
  if (!scene->rgb || !scene->mesh || scene->world) return;
  scene->world = std::make_unique<planner::EpisodeWorld>(
      *scene->mesh, *scene->rgb, options_.labeler.oracle, options_.episode);
}

int ViewExecutorNode::Run() {
  while (!runtime_->ShouldStop()) {
    waitset_.Wait(std::chrono::milliseconds(200));
    calibration_reader_.Take([&](const nbv_msgs_msg_dds__SceneCalibration_& msg) {
      Scene& scene = scenes_[msg.scene_id];
      if (scene.rgb) return;  // a scene is prepared once
      scene.rgb = CalibrationFromMessage(msg.rgb);
      CompleteScene(&scene);
    });
    mesh_reader_.Take([&](const nbv_msgs_msg_dds__SceneMesh_& msg) {
      Scene& scene = scenes_[msg.scene_id];
      if (scene.mesh) return;
      scene.mesh = PreparedMeshFromMessage(msg, options_.labeler.mesh);
      CompleteScene(&scene);
    });
    dataset_reader_.Take([&](const nbv_msgs_msg_dds__Dataset_& msg) {
      if (std::string(msg.source) == runtime_->name()) return;  // its own announcement
      all_published_[msg.source] = msg.all_published;
      for (uint32_t i = 0; i < msg.scene_ids._length; ++i) {
        const std::string scene_id = msg.scene_ids._buffer[i];
        if (announced_.count(scene_id) == 0) scene_order_.push_back(scene_id);
        announced_[scene_id] = msg.snippets_per_scene._buffer[i];
      }
    });
    focus_reader_.Take(
        [&](const nbv_msgs_msg_dds__Focus_& msg) {
          try {
            focus_.insert_or_assign(msg.scene_id, FocusFromMessage(msg));
          } catch (const ConfigError& error) {
            runtime_->Log("warning", std::string("focus refused: ") + error.what());
          }
        },
        [&](const nbv_msgs_msg_dds__Focus_& msg) { focus_.erase(msg.scene_id); });
    snippet_reader_.Take([&](const nbv_msgs_msg_dds__Snippet_& msg) {
      // Episode states are this component's own output; recorded snippets start episodes.
      if (msg.episode_step == 0 && episodes_.count({msg.scene_id, msg.snippet_id}) == 0)
        waiting_starts_.Set({msg.scene_id, msg.snippet_id}, FromMessage(msg));
    });
    candidates_reader_.Take([&](const nbv_msgs_msg_dds__CandidateSet_& msg) {
      if (std::string(msg.config_sha256) != config_sha256_) {
        ++errors_;
        last_error_ = std::string(msg.scene_id) + "/" + std::to_string(msg.snippet_id) +
                      ": candidates of another labeler configuration";
        runtime_->Log("error", last_error_);
        return;
      }
      choices_.Set({msg.scene_id, msg.snippet_id}, FromMessage(msg));
    });
    scores_reader_.Take([&](const nbv_msgs_msg_dds__VinScores_& msg) {
      Scores scores;
      scores.best_index = msg.best_index;
      scores.expected_score.assign(msg.expected_score._buffer,
                                   msg.expected_score._buffer + msg.expected_score._length);
      choices_.Set({msg.scene_id, msg.snippet_id}, std::move(scores));
    });
    waiting_starts_.TakeComplete(
        [&](const SnippetKey&, aria::Snippet& start) { StartEpisode(start); },
        [&](const SnippetKey& key) {
          const auto scene = scenes_.find(key.first);
          return scene != scenes_.end() && scene->second.world != nullptr;
        });
    // A state that is no episode's current one is stale (a replayed or repeated sample): dropped.
    // Only a start's candidates wait, until its episode has begun.
    choices_.TakeComplete(
        [&](const SnippetKey& key, oracle::CandidateSet& candidates, Scores& scores) {
          if (planner::Episode* episode = CurrentEpisode(key))
            Step(*episode, key, candidates, scores);
        },
        [&](const SnippetKey& key) {
          return key.second >= aria::kEpisodeIndexStride || episodes_.count(key) > 0;
        },
        [&] { return runtime_->ShouldStop(); });
    ack_reader_.Take([&](const nbv_msgs_msg_dds__StoreAck_& ack) {
      unacknowledged_.erase({ack.scene_id, ack.snippet_id});
    });
    runtime_->Heartbeat("running", steps_, errors_, last_error_);
    if (Done()) {
      if (options_.record_to_store) {
        if (!unacknowledged_.empty()) continue;  // the store has not recorded every state yet
        PublishDataset(true);
        if (!dataset_writer_.writer().WaitForAcks(std::chrono::seconds(10)))
          runtime_->Log("warning", "the completed dataset was not acknowledged within 10 s");
      }
      WriteResults();
      runtime_->Log("info", "every episode is done: exiting");
      runtime_->Heartbeat("finished", steps_, errors_, last_error_, true);
      // Transient-local samples leave with their writer: let subscribers have the last steps.
      if (!step_writer_.writer().WaitForAcks(std::chrono::seconds(10)))
        runtime_->Log("warning", "the last episode steps were not acknowledged within 10 s");
      return 0;
    }
  }
  return 0;
}

void ViewExecutorNode::StartEpisode(const aria::Snippet& start) {
  const SnippetKey key{start.scene_id, start.index};
  const Scene& scene = scenes_.at(start.scene_id);
  const auto focus = focus_.find(start.scene_id);
  if (focus != focus_.end()) {
    episode_focus_[key] = std::make_unique<planner::Focus>(
        planner::MakeFocus(focus->second.entity,
                           *scene.mesh,
                           options_.labeler.oracle.entities.margin_m,
                           options_.episode.metrics,
                           DeriveSeed(options_.episode.seed, 1)));  // as nbv_rollout's
    runtime_->Log("info",
                  "episode " + key.first + "/" + std::to_string(key.second) + ": focus on " +
                      planner::FocusName(focus->second.entity));
  }
  std::unique_ptr<planner::Episode> episode;
  if (focus != focus_.end()) {
    try {
      episode = std::make_unique<planner::Episode>(
          *scene.world, start, "vin_entity", nullptr, episode_focus_.at(key).get());
    } catch (const ConfigError& error) {  // e.g. the start has no point in the entity's region
      runtime_->Log("warning",
                    "episode " + key.first + "/" + std::to_string(key.second) +
                        ": not focused: " + error.what());
      episode_focus_.erase(key);
    }
  }
  if (!episode) episode = std::make_unique<planner::Episode>(*scene.world, start, "vin");
  planner::Replay(journal_.EntriesOf(start.scene_id, start.index), episode.get());
  if (episode->step() > 0) {
    runtime_->Log("info",
                  "episode " + key.first + "/" + std::to_string(key.second) + ": replayed " +
                      std::to_string(episode->step()) + " journaled steps");
  }
  // Republished in full: what an earlier run published left with its writer.
  for (size_t k = 0; k < episode->result().steps.size(); ++k) {
    auto out = ToMessage(episode->result(),
                         episode->result().steps[k],
                         episode->done() && k + 1 == episode->result().steps.size());
    step_writer_.Publish(out.get());
  }
  // Step 0's state is the start snippet itself.
  if (!episode->done() && episode->step() > 0) PublishState(*episode);
  episodes_[key] = std::move(episode);
}

planner::Episode* ViewExecutorNode::CurrentEpisode(const SnippetKey& state) {
  // A state's index is step * kEpisodeIndexStride + start (a start's own index at step 0).
  const auto it = episodes_.find({state.first, state.second % aria::kEpisodeIndexStride});
  if (it == episodes_.end() || it->second->done() ||
      it->second->reconstruction().index != state.second) {
    return nullptr;
  }
  return it->second.get();
}

void ViewExecutorNode::Step(planner::Episode& episode,
                            const SnippetKey& state_key,
                            const oracle::CandidateSet& candidates,
                            const Scores& scores) {
  planner::JournalEntry entry;
  entry.scene_id = episode.result().scene_id;
  entry.start_snippet = episode.result().start_snippet;
  entry.step = episode.step() + 1;
  if (candidates.kept.empty()) {
    episode.EndForWantOfCandidates(candidates);
    entry.ended_early = episode.result().ended_early;
    entry.ended_early_rejections = episode.result().ended_early_rejections;
    journal_.Append(entry);  // durable before the end is published
  } else {
    if (scores.expected_score.size() != candidates.kept.size()) {
      ++errors_;
      last_error_ = state_key.first + "/" + std::to_string(state_key.second) + ": " +
                    std::to_string(scores.expected_score.size()) + " VIN scores for " +
                    std::to_string(candidates.kept.size()) + " candidates";
      runtime_->Log("error", last_error_);
      return;  // the state stays current: matching samples may follow
    }
    entry.retraced_poses = oracle::RetracedPoses(episode.reconstruction(), candidates);
    if (entry.retraced_poses < 0) {
      ++errors_;
      last_error_ = state_key.first + "/" + std::to_string(state_key.second) +
                    ": the candidates were drawn around no pose of the state's history";
      runtime_->Log("error", last_error_);
      return;
    }
    entry.candidates = static_cast<int>(candidates.kept.size());
    entry.chosen_index = planner::VinPick(scores.best_index, scores.expected_score);
    entry.shell_index = candidates.kept[entry.chosen_index];
    entry.T_world_cam = candidates.shell.at(entry.shell_index).T_world_cam;
    journal_.Append(entry);  // durable before anyone sees the step
    episode.Take(entry.T_world_cam,
                 entry.candidates,
                 entry.chosen_index,
                 entry.shell_index,
                 entry.retraced_poses);
  }
  ++steps_;
  auto out = ToMessage(episode.result(), episode.result().steps.back(), episode.done());
  step_writer_.Publish(out.get());
  if (!episode.done()) PublishState(episode);
}

void ViewExecutorNode::PublishState(const planner::Episode& episode) {
  auto out = ToMessage(episode.reconstruction());
  if (options_.record_to_store)
    unacknowledged_.insert({episode.reconstruction().scene_id, episode.reconstruction().index});
  snippet_writer_.Publish(out.get());
}

void ViewExecutorNode::PublishDataset(bool complete) {
  Outgoing<nbv_msgs_msg_dds__Dataset_> out;
  out.msg.source = out.storage.String(runtime_->name());
  out.msg.complete = complete;
  out.msg.all_published = complete;
  dataset_writer_.Publish(&out);
}

bool ViewExecutorNode::Done() const {
  if (all_published_.empty()) return false;
  for (const auto& [source, published] : all_published_) {
    if (!published) return false;
  }
  for (const auto& [scene_id, count] : announced_) {
    int done = 0;
    for (const auto& [key, episode] : episodes_) done += key.first == scene_id && episode->done();
    if (done < count) return false;
  }
  return true;
}

void ViewExecutorNode::WriteResults() const {
  if (options_.out_dir.empty()) return;
  std::string lines;
  for (const std::string& scene_id : scene_order_) {
    for (const auto& [key, episode] : episodes_) {
      if (key.first == scene_id) lines += planner::EpisodeJsonLines(episode->result());
    }
  }
  std::filesystem::create_directories(options_.out_dir);
  WriteFileAtomically(options_.out_dir + "/episodes.jsonl", lines);
  runtime_->Log("info", "wrote " + options_.out_dir + "/episodes.jsonl");
}

ComponentInfo ViewExecutorComponent() {
  class Executor : public Component {
   public:
    void RegisterParameters(ParameterSet* p) override {
      oracle::RegisterParameters(&options_.labeler, p);
      planner::RegisterParameters(&options_.episode, p);
      p->Add("state_dir", &options_.state_dir, "where the step journal lives (required)");
      p->Add("out_dir", &options_.out_dir, "write episodes.jsonl here when every episode is done");
      p->Add("record_to_store",
             &options_.record_to_store,
             "hold store_writer's finalisation until the store acknowledged every episode state "
             "(run with mesh_oracle and store_writer)");
      parameters_ = p;
    }
    int Run(Runtime* runtime) override {
      // The journal is keyed by everything that decides a step: labeler and planner parameters.
      std::string planner_text;
      for (const auto& [key, value] : parameters_->Values()) {
        if (key.rfind("planner.", 0) == 0) planner_text += key + "=" + value + "\n";
      }
      const std::string labeler_signature = oracle::LabelerConfigSignature(*parameters_);
      return ViewExecutorNode(runtime, options_, labeler_signature, planner_text).Run();
    }

   private:
    ViewExecutorOptions options_;
    const ParameterSet* parameters_ = nullptr;
  };
  return {"view_executor",
          "Close the loop: capture the VIN's best view, publish the episode's next state.",
          [] { return std::make_unique<Executor>(); }};
}

}  // namespace nbv::components
