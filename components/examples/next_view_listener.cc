// SPDX-License-Identifier: Apache-2.0
// next_view_listener: the smallest process that uses the VIN scores. It subscribes to
// nbv/vin_scores and nbv/candidates and prints, per snippet, the candidate to look at next and its
// position; with compare_with_oracle it also waits for nbv/oracle_labels and shows how good the pick
// is next to the oracle's best (the README's main command runs it that way). Copy it to start a planner. What it needs from nbv:
//   - the IDL types (idl/nbv.idl, generated as nbv_msg_VinScores / nbv_msg_CandidateSet) and
//     their conversions (components/conversions.h),
//   - the topic names and the one work-item QoS profile (components/dds/qos_profiles.h): reliable,
//     transient-local, keep-last 1 per instance, so a late subscriber still gets every snippet,
//   - the key (scene_id, snippet_id) that ties a score set to its candidate set; scores are in the
//     order of the candidate set's kept candidates.
//
//   build/bin/next_view_listener [--set count=N] [--set compare_with_oracle=true] [--set dds.domain_id=D]
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "components/conversions.h"
#include "components/dds/dds.h"
#include "components/dds/qos_profiles.h"
#include "components/pipeline_topics.h"
#include "components/runtime.h"

namespace {

// What arrived for one snippet.
struct SnippetViews {
  std::vector<Eigen::Vector3d> kept_positions;  // from nbv/candidates, in kept order
  std::vector<double> oracle_rri;               // from nbv/oracle_labels (NaN: invalid candidate)
  bool has_labels = false;
  std::optional<std::string> pick;              // the VIN's pick, formatted, from nbv/vin_scores
  int best_index = -1;
};

}  // namespace

int main(int argc, char** argv) {
  using namespace nbv::components;
  int count = 0;  // stop after this many snippets (0: run until SIGINT)
  bool compare_with_oracle = false;
  return RunComponentMain(
      argc, argv, "next_view_listener", "Print the VIN's next-view pick per snippet from nbv/vin_scores.",
      [&](nbv::ParameterSet* p) {
        p->Add("count", &count, "snippets to print before exiting (0: until interrupted)");
        p->Add("compare_with_oracle", &compare_with_oracle,
               "also wait for nbv/oracle_labels and print the oracle RRI of the pick next to the best one");
      },
      [&](Runtime* runtime) {
        const auto& participant = runtime->participant();
        const PipelineTopics topics(participant);
        const nbv::dds::Topic scores_topic(participant, &nbv_msg_VinScores_desc, nbv::dds::kVinScoresTopic,
                                           nbv::dds::WorkItemQos());
        nbv::dds::Reader<nbv_msg_VinScores> scores(participant, scores_topic, nbv::dds::WorkItemQos());
        nbv::dds::Reader<nbv_msg_CandidateSet> candidates(participant, topics.candidates, nbv::dds::WorkItemQos());
        nbv::dds::Reader<nbv_msg_OracleLabels> labels(participant, topics.oracle_labels, nbv::dds::WorkItemQos());
        nbv::dds::WaitSet waitset(participant);
        for (const dds_entity_t reader : {scores.get(), candidates.get(), labels.get()}) waitset.Attach(reader);
        std::map<std::pair<std::string, int>, SnippetViews> snippets;
        int printed = 0;
        double fraction_sum = 0;
        while (!runtime->ShouldStop() && (count == 0 || printed < count)) {
          waitset.Wait(std::chrono::milliseconds(200));
          candidates.Take([&](const nbv_msg_CandidateSet& msg) {
            const nbv::oracle::CandidateSet set = FromMessage(msg);
            SnippetViews& views = snippets[{msg.scene_id, msg.snippet_id}];
            for (const int index : set.kept) views.kept_positions.push_back(set.shell[index].T_world_cam.translation);
          });
          labels.Take([&](const nbv_msg_OracleLabels& msg) {
            SnippetViews& views = snippets[{msg.scene_id, msg.snippet_id}];
            views.has_labels = true;
            for (uint32_t c = 0; c < msg.rri._length; ++c) {
              views.oracle_rri.push_back(msg.valid && msg.candidate_valid._buffer[c] ? msg.rri._buffer[c] : NAN);
            }
          });
          scores.Take([&](const nbv_msg_VinScores& s) {
            SnippetViews& views = snippets[{s.scene_id, s.snippet_id}];
            views.best_index = s.best_index;
            char line[256] = "no valid candidate";
            if (s.best_index >= 0) {
              std::snprintf(line, sizeof(line), "next view = candidate %d (score %.3f, expected RRI %.4f)", s.best_index,
                            s.expected_score._buffer[s.best_index], s.expected_rri._buffer[s.best_index]);
            }
            views.pick = line;
          });
          for (auto it = snippets.begin(); it != snippets.end();) {
            SnippetViews& views = it->second;
            if (!views.pick || (compare_with_oracle && !views.has_labels)) {
              ++it;
              continue;
            }
            std::printf("%s/%d: %s", it->first.first.c_str(), it->first.second, views.pick->c_str());
            const int pick = views.best_index;
            if (pick >= 0 && pick < static_cast<int>(views.kept_positions.size())) {
              const Eigen::Vector3d& p = views.kept_positions[pick];
              std::printf(" at (%.2f, %.2f, %.2f) m", p.x(), p.y(), p.z());
            }
            if (compare_with_oracle && pick >= 0 && pick < static_cast<int>(views.oracle_rri.size())) {
              int best = -1;
              for (int c = 0; c < static_cast<int>(views.oracle_rri.size()); ++c) {
                if (std::isfinite(views.oracle_rri[c]) && (best < 0 || views.oracle_rri[c] > views.oracle_rri[best])) best = c;
              }
              if (best >= 0 && std::isfinite(views.oracle_rri[pick])) {
                const double fraction = views.oracle_rri[best] > 0 ? views.oracle_rri[pick] / views.oracle_rri[best] : 1.0;
                fraction_sum += fraction;
                std::printf("; oracle RRI of the pick %.4f, oracle's best: candidate %d (RRI %.4f), %.0f %% of it", views.oracle_rri[pick],
                            best, views.oracle_rri[best], 100 * fraction);
              }
            }
            std::printf("\n");
            std::fflush(stdout);
            ++printed;
            it = snippets.erase(it);
          }
        }
        if (compare_with_oracle && printed > 0) {
          std::printf("mean over %d snippets: the VIN's pick reaches %.0f %% of the oracle's best RRI\n", printed,
                      100 * fraction_sum / printed);
        }
        return 0;
      });
}
