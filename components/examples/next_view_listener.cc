// SPDX-License-Identifier: Apache-2.0
// next_view_listener: the smallest process that uses the VIN scores. It subscribes to
// nbv/vin_scores and nbv/candidates and prints, per snippet, the candidate to look at next and its
// position; with compare_with_oracle it also waits for nbv/oracle_labels and shows how good the
// pick is next to the oracle's best (the README's main command runs it that way). Copy it to start
// a planner. What it needs from nbv:
//   - the IDL types (idl/nbv.idl, generated as nbv_msgs_msg_dds__VinScores_ /
//   nbv_msgs_msg_dds__CandidateSet_) and
//     their conversions (components/messages/conversions.h),
//   - the topic names and the one work-item QoS profile (components/dds/qos_profiles.h): reliable,
//     transient-local, keep-last 1 per instance, so a late subscriber still gets every snippet,
//   - the key (scene_id, snippet_id) that ties a score set to its candidate set; scores are in the
//     order of the candidate set's kept candidates (components/runtime/snippet_join.h joins them).
//
//   build/bin/next_view_listener [--set count=N] [--set compare_with_oracle=true] [--set
//   dds.domain_id=D]
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>

#include "components/dds/dds.h"
#include "components/dds/qos_profiles.h"
#include "components/messages/conversions.h"
#include "components/runtime/pipeline_topics.h"
#include "components/runtime/runtime.h"
#include "components/runtime/snippet_join.h"
#include "vin/features/ranking_metrics.h"

namespace {

// The parts of one snippet the listener joins (nbv::components::SnippetJoin needs distinct types).
struct KeptPositions {
  std::vector<Eigen::Vector3d> positions;  // from nbv/candidates, in kept order
  std::vector<int> shell_indices;          // each one's draw in the shell (the viewer's #number)
};
struct OracleRris {
  std::vector<double> rri;  // from nbv/oracle_labels (NaN: invalid candidate)
};
struct VinPick {
  int best_index = -1;  // from nbv/vin_scores
  std::string text;     // formatted
};

using namespace nbv::components;

class NextViewListener : public Component {
 public:
  void RegisterParameters(nbv::ParameterSet* p) override {
    p->Add("count", &count, "snippets to print before exiting (0: until interrupted)");
    p->Add("compare_with_oracle",
           &compare_with_oracle,
           "also wait for nbv/oracle_labels and print the oracle RRI of the pick next to the "
           "best one");
  }

  int Run(Runtime* runtime) override {
    const auto& participant = runtime->participant();
    const PipelineTopics topics(participant);
    nbv::dds::Reader<nbv_msgs_msg_dds__VinScores_> scores(
        participant, topics.vin_scores, nbv::dds::WorkItemQos());
    nbv::dds::Reader<nbv_msgs_msg_dds__CandidateSet_> candidates(
        participant, topics.candidates, nbv::dds::WorkItemQos());
    nbv::dds::Reader<nbv_msgs_msg_dds__OracleLabels_> labels(
        participant, topics.oracle_labels, nbv::dds::WorkItemQos());
    nbv::dds::WaitSet waitset = runtime->MakeWaitSet();
    for (const dds_entity_t reader : {scores.get(), candidates.get(), labels.get()})
      waitset.Attach(reader);
    SnippetJoin<KeptPositions, OracleRris, VinPick> snippets;
    int printed = 0;
    double fraction_sum = 0;
    int compared = 0;  // snippets with a best RRI > 0 (nbv::vin::PickFraction)
    while (!runtime->ShouldStop() && (count == 0 || printed < count)) {
      waitset.Wait(std::chrono::milliseconds(200));
      candidates.Take([&](const nbv_msgs_msg_dds__CandidateSet_& msg) {
        const nbv::oracle::CandidateSet set = FromMessage(msg);
        KeptPositions kept;
        for (const nbv::geometry::Rigid3d& pose : set.KeptPoses())
          kept.positions.push_back(pose.translation);
        kept.shell_indices = set.kept;
        snippets.Set({msg.scene_id, msg.snippet_id}, kept);
      });
      labels.Take([&](const nbv_msgs_msg_dds__OracleLabels_& msg) {
        OracleRris rris;
        for (uint32_t c = 0; c < msg.rri._length; ++c) {
          rris.rri.push_back(msg.valid && msg.candidate_valid._buffer[c] ? msg.rri._buffer[c]
                                                                         : NAN);
        }
        snippets.Set({msg.scene_id, msg.snippet_id}, rris);
      });
      scores.Take([&](const nbv_msgs_msg_dds__VinScores_& s) {
        VinPick pick;
        pick.best_index = s.best_index;
        char line[256] = "no valid candidate";
        if (s.best_index >= 0) {
          std::snprintf(line,
                        sizeof(line),
                        "next view = candidate %d (score %.3f, expected RRI %.4f)",
                        s.best_index,
                        s.expected_score._buffer[s.best_index],
                        s.expected_rri._buffer[s.best_index]);
        }
        pick.text = line;
        snippets.Set({s.scene_id, s.snippet_id}, pick);
        // Without the comparison the labels are not waited for.
        if (!compare_with_oracle) snippets.Set({s.scene_id, s.snippet_id}, OracleRris{});
      });
      snippets.TakeComplete(
          [&](const SnippetKey& key,
              const KeptPositions& kept,
              const OracleRris& oracle,
              const VinPick& vin) {
            std::printf("%s/%d: %s", key.first.c_str(), key.second, vin.text.c_str());
            const int pick = vin.best_index;
            // People meet a candidate by both numbers: its place among the kept candidates (the
            // scores' order) and its shell draw (#, as nbv_view and the label figures name it).
            auto shell = [&](int c) {
              return c >= 0 && c < static_cast<int>(kept.shell_indices.size())
                         ? kept.shell_indices[c]
                         : -1;
            };
            if (pick >= 0 && pick < static_cast<int>(kept.positions.size())) {
              const Eigen::Vector3d& p = kept.positions[pick];
              std::printf(" = shell #%d at (%.2f, %.2f, %.2f) m", shell(pick), p.x(), p.y(), p.z());
            }
            if (compare_with_oracle) {
              int best = -1;
              for (int c = 0; c < static_cast<int>(oracle.rri.size()); ++c) {
                if (std::isfinite(oracle.rri[c]) && (best < 0 || oracle.rri[c] > oracle.rri[best]))
                  best = c;
              }
              if (const std::optional<double> fraction = nbv::vin::PickFraction(oracle.rri, pick)) {
                fraction_sum += *fraction;
                ++compared;
                std::printf(
                    "; oracle RRI of the pick %.4f, oracle's best: candidate %d = shell #%d "
                    "(RRI %.4f), %.0f %% of it",
                    pick >= 0 && pick < static_cast<int>(oracle.rri.size()) ? oracle.rri[pick]
                                                                            : NAN,
                    best,
                    shell(best),
                    oracle.rri[best],
                    100 * *fraction);
              } else {
                std::printf("; no candidate improves the reconstruction (left out of the mean)");
              }
            }
            std::printf("\n");
            std::fflush(stdout);
            ++printed;
          },
          {},
          [&] { return count > 0 && printed >= count; });
    }
    if (compare_with_oracle && compared > 0) {
      std::printf(
          "mean over %d snippets: the VIN's pick reaches %.0f %% of the oracle's best RRI\n",
          compared,
          100 * fraction_sum / compared);
    }
    return 0;
  }

 private:
  int count = 0;  // stop after this many snippets (0: run until SIGINT)
  bool compare_with_oracle = false;
};

}  // namespace

int main(int argc, char** argv) {
  return RunComponentMain(argc,
                          argv,
                          {"next_view_listener",
                           "Print the VIN's next-view pick per snippet from nbv/vin_scores.",
                           [] { return std::make_unique<NextViewListener>(); }});
}
