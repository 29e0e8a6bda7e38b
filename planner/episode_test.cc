// SPDX-License-Identifier: Apache-2.0
#include "planner/episode.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "aria/entities.h"
#include "aria/scene.h"
#include "geometry/ply_io.h"
#include "mapping/point_map.h"
#include "oracle/candidate_rules.h"
#include "planner/episode_journal.h"
#include "planner/focus.h"
#include "planner/policies.h"
#include "planner/rollout_report.h"
#include "planner/rollout_viewer.h"
#include "tests/support/synthetic_scene.h"
#include "tests/support/temp_dir.h"
#include "util/atomic_file.h"
#include "util/check.h"
#include "util/errors.h"
#include "util/random.h"

namespace nbv::planner {
namespace {

struct Fixture {
  aria::AriaScene scene = aria::LoadAriaScene(testing::SmallSyntheticScene());
  geometry::TriangleMesh mesh = geometry::ReadPly(*scene.mesh_path);
  aria::Snippet start = aria::Snippetizer(scene, aria::SnippetOptions{}).Make(2);
};

const Fixture& Shared() {
  static const Fixture fixture;
  return fixture;
}

EpisodeResult Run(const std::string& policy_name,
                  int threads,
                  EpisodeOptions episode = {},
                  oracle::OracleOptions oracle = {},
                  const Focus* focus = nullptr) {
  const Fixture& f = Shared();
  if (episode.steps == EpisodeOptions{}.steps) episode.steps = 3;
  oracle.num_threads = threads;
  PolicyOptions policy_options;
  policy_options.features.num_threads = threads;
  const EpisodeWorld world(f.mesh, f.scene.RgbCamera(), oracle, episode);
  const std::unique_ptr<Policy> policy = MakePolicy(policy_name, policy_options);
  return RunEpisode(world, f.start, policy.get(), nullptr, nullptr, focus);
}

// The small scene's nearest object the start sees, as nbv_rollout --focus near:1 picks it.
const Focus& NearestFocus() {
  static const Focus focus = [] {
    const Fixture& f = Shared();
    std::vector<std::string> skipped;
    const std::vector<aria::Entity> entities =
        ResolveFocus({"near:1"},
                     aria::ReadEntities(testing::SmallSyntheticScene(), f.scene.world_bound_m),
                     {},
                     f.start,
                     f.mesh,
                     0.1,
                     f.scene.world_bound_m,
                     &skipped);
    NBV_CHECK(entities.size() == 1) << "the small scene's start sees no object";
    return MakeFocus(entities[0], f.mesh, 0.1, MetricsOptions{}, 7);
  }();
  return focus;
}

// Appends an episode's steps to a journal as view_executor logs them: one entry per step taken,
// then its early end with the rejections, if it had one.
void JournalEpisode(const EpisodeResult& episode, const std::string& path) {
  EpisodeJournal journal(path);
  for (size_t k = 1; k < episode.steps.size(); ++k) {
    const StepRecord& s = episode.steps[k];
    journal.Append({episode.scene_id,
                    episode.start_snippet,
                    s.step,
                    s.candidates,
                    s.chosen_index,
                    s.shell_index,
                    s.retraced_poses,
                    s.T_world_cam,
                    s.decision_ms,
                    "",
                    {}});
  }
  if (!episode.ended_early.empty()) {
    JournalEntry end;
    end.scene_id = episode.scene_id;
    end.start_snippet = episode.start_snippet;
    end.step = static_cast<int>(episode.steps.size());
    end.ended_early = episode.ended_early;
    end.ended_early_rejections = episode.ended_early_rejections;
    journal.Append(end);
  }
}

TEST_CASE("Episode: every policy gives identical bytes for 1 and 2 threads", "[planner]") {
  for (const std::string& name : PolicyNames()) {
    INFO(name);
    if (name != "entity_coverage" && name != "vin_entity") {  // these two need a focus
      const EpisodeResult one = Run(name, 1), two = Run(name, 2);
      REQUIRE(one.steps.size() == 4);
      CHECK(one.ended_early.empty());
      CHECK(EpisodeJsonLines(one) == EpisodeJsonLines(two));
    }
    INFO("with a focus");
    const EpisodeResult one = Run(name, 1, {}, {}, &NearestFocus()),
                        two = Run(name, 2, {}, {}, &NearestFocus());
    // Focused, a policy may walk into a corner beside its object and end with no valid candidate
    // (docs/entities.md); the bytes must still agree.
    INFO("ended early: " << one.ended_early);
    REQUIRE(one.steps.size() >= 2);
    if (one.steps.size() < 4) CHECK(one.ended_early == "no_valid_candidates");
    CHECK(one.focus->uid == NearestFocus().entity.uid);
    CHECK(EpisodeJsonLines(one) == EpisodeJsonLines(two));
  }
}

// A focus whose region holds the whole mesh, with the samples of the scene's region, measures
// what the scene measures, and the oracle focused on it (entity weight 1, scene weight 0) takes
// the views it takes unfocused.
TEST_CASE("Episode: a focus holding the whole scene is the scene", "[planner][entities]") {
  const Fixture& f = Shared();
  aria::Entity everything;
  everything.uid = -1;
  everything.box_in_object =
      Eigen::AlignedBox3d(Eigen::Vector3d::Constant(-90), Eigen::Vector3d::Constant(90));
  EpisodeOptions options;
  const Focus focus =
      MakeFocus(everything, f.mesh, 0, options.metrics, DeriveSeed(options.seed, 1));
  const EpisodeResult plain = Run("oracle", 2), focused = Run("oracle", 2, {}, {}, &focus);
  REQUIRE(focused.steps.size() == plain.steps.size());
  for (size_t k = 0; k < plain.steps.size(); ++k) {
    INFO("step " << k);
    CHECK(focused.steps[k].T_world_cam.ToQt() == plain.steps[k].T_world_cam.ToQt());
    CHECK(focused.steps[k].focus_metrics->chamfer == plain.steps[k].metrics.chamfer);
    CHECK(focused.steps[k].focus_metrics->fscore == plain.steps[k].metrics.fscore);
    CHECK(focused.steps[k].focus_rri == plain.steps[k].rri);
  }
}

TEST_CASE("Episode: focused, the oracle's first view improves the entity most",
          "[planner][entities]") {
  const EpisodeResult oracle = Run("oracle", 2, {}, {}, &NearestFocus());
  CHECK(oracle.steps[1].focus_rri > 0);
  for (const std::string name : {"oracle_unfocused", "entity_coverage", "coverage", "random"}) {
    INFO(name);
    const EpisodeResult other = name == std::string("oracle_unfocused")
                                    ? Run("oracle", 2, {}, {}, nullptr)
                                    : Run(name, 2, {}, {}, &NearestFocus());
    // Same start, same shell at step 1 (the focus changes no candidate).
    CHECK(oracle.steps[1].candidates == other.steps[1].candidates);
    if (other.focus) CHECK(oracle.steps[1].focus_rri >= other.steps[1].focus_rri);
  }
  // The unfocused oracle, measured on the entity by an episode that replays its first view.
  const Fixture& f = Shared();
  EpisodeOptions options;
  options.steps = 3;
  const EpisodeWorld world(f.mesh, f.scene.RgbCamera(), oracle::OracleOptions{}, options);
  const EpisodeResult unfocused = Run("oracle", 2, {}, {}, nullptr);
  Episode replay(world, f.start, "oracle", nullptr, &NearestFocus());
  replay.Take(unfocused.steps[1].T_world_cam, 0, 0, 0);
  CHECK(oracle.steps[1].focus_rri >= replay.result().steps[1].focus_rri);
}

TEST_CASE("Episode: the reconstruction only grows, and the rig moves to the chosen view",
          "[planner]") {
  const EpisodeResult result = Run("random", 2);
  for (size_t k = 1; k < result.steps.size(); ++k) {
    const StepRecord &before = result.steps[k - 1], &after = result.steps[k];
    CHECK(after.reconstruction_points == before.reconstruction_points + after.added_points);
    CHECK(after.metrics.recall >= before.metrics.recall);
    CHECK(after.metrics.completeness <= before.metrics.completeness);
    CHECK(after.path_length_m > before.path_length_m);
    CHECK(after.added_points > 0);
    // The rig's RGB camera is where the view was taken.
    const geometry::Rigid3d camera = after.T_world_rig * Shared().scene.RgbCamera().T_device_camera;
    CHECK((camera.translation - after.T_world_cam.translation).norm() < 1e-9);
  }
}

TEST_CASE(
    "Episode: from the same start the oracle's first view is at least as good as every other "
    "policy's",
    "[planner]") {
  const EpisodeResult oracle = Run("oracle", 2);
  for (const std::string name : {"vin", "coverage", "semidense_emptiness", "random"}) {
    const EpisodeResult other = Run(name, 2);
    // Same start, same shell at step 1: the greedy oracle's first view is at least as good.
    CHECK(oracle.steps[1].rri >= other.steps[1].rri);
    CHECK(oracle.steps[1].candidates == other.steps[1].candidates);
  }
  CHECK(oracle.steps[1].rri > 0);
}

// Brute force over the candidates: at each step of the oracle's episode, every kept candidate is
// taken in turn from the oracle's state before that step (its earlier views taken again), and the
// step RRI each one records (the episode's own metrics, not the policy's scorer) is compared.
TEST_CASE(
    "Episode: at every step the oracle's pick has the largest RRI of taking each kept candidate "
    "in turn",
    "[planner]") {
  const Fixture& f = Shared();
  EpisodeOptions options;
  options.steps = 3;
  oracle::OracleOptions oracle_options;
  oracle_options.num_threads = 2;
  const EpisodeWorld world(f.mesh, f.scene.RgbCamera(), oracle_options, options);
  const std::unique_ptr<Policy> policy = MakePolicy("oracle", PolicyOptions{});
  const EpisodeResult result = RunEpisode(world, f.start, policy.get());
  REQUIRE(result.steps.size() == 4);
  for (size_t k = 1; k < result.steps.size(); ++k) {
    INFO("step " << k);
    const auto state_before_step = [&] {
      auto episode = std::make_unique<Episode>(world, f.start, "oracle");
      for (size_t j = 1; j < k; ++j) {
        const StepRecord& s = result.steps[j];
        episode->Take(s.T_world_cam, s.candidates, s.chosen_index, s.shell_index, s.retraced_poses);
      }
      return episode;
    };
    const oracle::CandidateSet candidates = state_before_step()->NextCandidates();
    REQUIRE(static_cast<int>(candidates.kept.size()) == result.steps[k].candidates);
    REQUIRE(candidates.kept.size() > 1);
    std::vector<double> rri;
    for (size_t c = 0; c < candidates.kept.size(); ++c) {
      const int shell_index = candidates.kept[c];
      rri.push_back(state_before_step()
                        ->Take(candidates.shell[shell_index].T_world_cam,
                               result.steps[k].candidates,
                               static_cast<int>(c),
                               shell_index)
                        .rri);
    }
    const double best = *std::max_element(rri.begin(), rri.end());
    CHECK(rri[result.steps[k].chosen_index] == best);
    CHECK(result.steps[k].rri == best);
    CHECK(best > *std::min_element(rri.begin(), rri.end()));  // the choice mattered
  }
}

// Point pruning in the closed loop: policies choose among the views the point rules keep; the
// mesh (which still captures and grades) judges each view taken by its own rules (too close, or a
// path through geometry from the rig's position before the step). The target is none. With the
// committed model of 2026-12-25 (trained on closed-loop states too), of the 9 views the three
// policies take on this scene 2 are unsafe with the map of R_k alone and 1 with the map of the
// walk before the start as well (nbv_rollout's, WalkMapsBefore); the model before took one fewer
// in each (1 and 0), and on the 400 steps of docs/guidance.md's forty episodes 5 against 4. A
// regression guard of those figures, so that they can only get better.
TEST_CASE(
    "Regression guard: with point pruning, at most 2 of the closed-loop views taken are ones the "
    "mesh rejects as unsafe, 1 with the walk's map",
    "[planner]") {
  const Fixture& f = Shared();
  oracle::OracleOptions oracle_options;
  oracle_options.candidates.pruning = oracle::CandidatePruning::kPoints;
  EpisodeOptions options;
  options.steps = 3;
  const EpisodeWorld world(f.mesh, f.scene.RgbCamera(), oracle_options, options);
  const oracle::CandidateOptions& c = oracle_options.candidates;
  const oracle::MinDistanceToMeshRule clearance(world.raycaster(), c.min_distance_to_mesh_m);
  const oracle::PathCollisionRule path(world.raycaster(), c.path_samples, c.path_clearance_m);
  const mapping::PointMap walk_map = WalkMapsBefore(
      aria::Snippetizer(f.scene, aria::SnippetOptions{}), {f.start.index}, c.points)[0];
  for (const mapping::PointMap* walk :
       {static_cast<const mapping::PointMap*>(nullptr), &walk_map}) {
    INFO((walk ? "with the walk's map" : "R_k alone"));
    int steps = 0, unsafe = 0;
    for (const std::string name : {"random", "coverage", "vin"}) {
      INFO(name);
      const std::unique_ptr<Policy> policy = MakePolicy(name, PolicyOptions{});
      const EpisodeResult result = RunEpisode(world, f.start, policy.get(), nullptr, walk);
      REQUIRE(result.steps.size() >= 2);
      CHECK(EpisodeJsonLines(result) ==
            EpisodeJsonLines(RunEpisode(world, f.start, policy.get(), nullptr, walk)));
      for (size_t k = 1; k < result.steps.size(); ++k) {
        const Eigen::Vector3d& from = result.steps[k - 1].T_world_rig.translation;
        ++steps;
        const bool rejected = !clearance.Accept(result.steps[k].T_world_cam, from) ||
                              !path.Accept(result.steps[k].T_world_cam, from);
        unsafe += rejected;
        CHECK(result.steps[k].mesh_rejection.empty() == !rejected);  // what episodes.jsonl says
      }
      const std::vector<PolicySummary> summary = Summarize({result}, options.steps);
      CHECK(summary[0].unsafe_steps ==
            std::count_if(result.steps.begin(), result.steps.end(), [](const StepRecord& s) {
              return !s.mesh_rejection.empty();
            }));
    }
    INFO(steps << " steps taken, " << unsafe << " unsafe");
    CHECK(steps >= 6);  // an episode may end early when no view passes the point rules
    CHECK(unsafe <= (walk ? 1 : 2));
  }
}

TEST_CASE("Episode: semidense capture adds fewer points than dense, deterministically",
          "[planner]") {
  EpisodeOptions options;
  options.capture.mode = CaptureMode::kSemidense;
  const EpisodeResult semidense = Run("random", 2, options), dense = Run("random", 2);
  CHECK(semidense.steps[1].added_points > 0);
  CHECK(semidense.steps[1].added_points < dense.steps[1].added_points / 2);
  CHECK(EpisodeJsonLines(semidense) == EpisodeJsonLines(Run("random", 1, options)));
}

// The rig is put 3 cm in front of the first surface the start's rig sees straight ahead, where
// every path from it starts inside the path clearance: the next shell is drawn around the pose
// before, the rig walks back there first, and a journal replays the step to the same bytes.
TEST_CASE("Episode: a rig wedged against the mesh backs out along its way", "[planner]") {
  const Fixture& f = Shared();
  EpisodeOptions options;
  options.steps = 3;
  const EpisodeWorld world(f.mesh, f.scene.RgbCamera(), oracle::OracleOptions{}, options);
  const geometry::Rigid3d start_rig = f.start.last_T_world_rig();
  Eigen::Vector3d ahead = f.start.last_T_world_rgb().RotationMatrix().col(2);  // RDF: +z ahead
  ahead.z() = 0;
  ahead.normalize();
  const auto hit =
      world.raycaster().Intersect(start_rig.translation.cast<float>(), ahead.cast<float>());
  REQUIRE(hit.has_value());
  REQUIRE(hit->distance > 0.5);
  const geometry::Rigid3d wedged_rig(start_rig.rotation,
                                     start_rig.translation + (hit->distance - 0.03) * ahead);
  const geometry::Rigid3d wedged_cam = wedged_rig * f.scene.RgbCamera().T_device_camera;

  Episode episode(world, f.start, "random");
  episode.Take(wedged_cam, 1, 0, 0);
  REQUIRE(
      (episode.reconstruction().last_T_world_rig().translation - wedged_rig.translation).norm() <
      1e-9);
  const oracle::CandidateSet candidates = episode.NextCandidates();
  REQUIRE_FALSE(candidates.kept.empty());
  const int retraced = oracle::RetracedPoses(episode.reconstruction(), candidates);
  REQUIRE(retraced == 1);  // the start's last pose, where the rig stood before
  CHECK((candidates.T_world_reference.translation - start_rig.translation).norm() == 0);
  CHECK_THROWS_AS(Episode(world, f.start, "random").Take(wedged_cam, 1, 0, 0, 20), ConfigError);

  const size_t history = episode.reconstruction().T_world_rig.size();
  const int64_t last_time = episode.reconstruction().timestamps_us.back();
  const geometry::Rigid3d view = candidates.shell[candidates.kept[0]].T_world_cam;
  const StepRecord& step =
      episode.Take(view, static_cast<int>(candidates.kept.size()), 0, candidates.kept[0], retraced);
  CHECK(step.retraced_poses == 1);
  REQUIRE(step.way_back.size() == 1);
  CHECK(step.way_back[0] == start_rig.translation);
  CHECK(step.mesh_rejection.empty());  // judged from where the rig backed out to
  // Travel: in, back out the same way, then to the view.
  const Eigen::Vector3d view_rig = world.RigPoseOf(view).translation;
  const double way_in = (wedged_rig.translation - start_rig.translation).norm();
  CHECK(step.path_length_m ==
        Approx(2 * way_in + (view_rig - start_rig.translation).norm()).epsilon(1e-12));
  // The history holds the way back as a frame of its own, then the view's pose.
  const std::vector<geometry::Rigid3d>& poses = episode.reconstruction().T_world_rig;
  REQUIRE(poses.size() == history);
  CHECK(poses[history - 3].translation == wedged_rig.translation);
  CHECK(poses[history - 2].translation == start_rig.translation);
  CHECK((poses[history - 1].translation - view_rig).norm() < 1e-9);
  CHECK(episode.reconstruction().timestamps_us.back() == last_time + 200000);
  const std::string lines = EpisodeJsonLines(episode.result());
  CHECK_THAT(lines, Catch::Contains("\"retraced_poses\":1"));
  CHECK(Summarize({episode.result()}, options.steps)[0].backed_out_steps == 1);

  // Journaled and replayed, the step is the same.
  const testing::TempDir dir;
  JournalEpisode(episode.result(), dir.File("journal.jsonl"));
  Episode replayed(world, f.start, "random");
  Replay(EpisodeJournal(dir.File("journal.jsonl"))
             .EntriesOf(episode.result().scene_id, episode.result().start_snippet),
         &replayed);
  CHECK(EpisodeJsonLines(replayed.result()) == lines);

  // Read back from episodes.jsonl (which keeps only the count) and replayed for the viewer, the
  // step has its way back again, and the viewer's rig line runs through it.
  WriteFileAtomically(dir.File("episodes.jsonl"), lines);
  std::vector<EpisodeResult> read = ReadEpisodesJsonl(dir.File("episodes.jsonl"));
  REQUIRE(read.size() == 1);
  REQUIRE(read[0].steps.size() == 3);
  CHECK(read[0].steps[2].way_back.empty());
  const aria::Snippet reconstruction = ReplayEpisode(world, f.start, &read[0]);
  REQUIRE(read[0].steps[2].way_back.size() == 1);
  CHECK(read[0].steps[2].way_back[0] == start_rig.translation);
  CHECK(read[0].steps[1].way_back.empty());
  const viz::ViewerEpisode shown = ViewerEpisodeOf(read[0], reconstruction);
  REQUIRE(shown.steps.size() == 3);
  CHECK(shown.steps[2].way_back == step.way_back);
  CHECK(shown.steps[1].way_back.empty());
}

TEST_CASE("Episode: a step without a valid candidate ends the episode early and says so",
          "[planner]") {
  oracle::OracleOptions oracle;
  oracle.candidates.min_distance_to_mesh_m = 100.0;  // every candidate is too close to the mesh
  const EpisodeResult result = Run("random", 1, EpisodeOptions{}, oracle);
  CHECK(result.steps.size() == 1);
  CHECK(result.ended_early == "no_valid_candidates");
  CHECK_THAT(EpisodeJsonLines(result), Catch::Contains("\"ended_early\":\"no_valid_candidates\""));
  // Every draw of the last shell is accounted for, by the two rules that can reject it first.
  int rejected = 0;
  for (const auto& [reason, count] : result.ended_early_rejections) {
    INFO(reason);
    CHECK((reason == "outside_occupancy_bounds" || reason == "too_close_to_mesh"));
    rejected += count;
  }
  CHECK(rejected == 120);  // ceil(N_q 60 x oversample 2.0) draws
  CHECK(result.ended_early_rejections.at("too_close_to_mesh") > 0);
  CHECK_THAT(EpisodeJsonLines(result), Catch::Contains("\"ended_early_rejections\":{"));
  const std::vector<PolicySummary> summary = Summarize({result}, 3);
  CHECK(summary[0].final_chamfer == result.steps[0].metrics.chamfer);

  // Journaled (as view_executor does) and replayed, the end and its rejections are the same.
  const testing::TempDir dir;
  JournalEpisode(result, dir.File("journal.jsonl"));
  const Fixture& f = Shared();
  const EpisodeWorld world(f.mesh, f.scene.RgbCamera(), oracle, EpisodeOptions{});
  Episode replayed(world, f.start, "random");
  Replay(EpisodeJournal(dir.File("journal.jsonl")).EntriesOf(result.scene_id, result.start_snippet),
         &replayed);
  CHECK(EpisodeJsonLines(replayed.result()) == EpisodeJsonLines(result));
}

TEST_CASE("Episode: the random policy follows its seed", "[planner]") {
  EpisodeOptions other_seed;
  other_seed.seed = 99;
  const EpisodeResult a = Run("random", 1), b = Run("random", 1, other_seed);
  std::vector<int> chosen_a, chosen_b;
  for (size_t k = 1; k < a.steps.size(); ++k) chosen_a.push_back(a.steps[k].chosen_index);
  for (size_t k = 1; k < b.steps.size(); ++k) chosen_b.push_back(b.steps[k].chosen_index);
  CHECK(chosen_a != chosen_b);
}

TEST_CASE("Policies: unknown names and unusable VIN runs are refused", "[planner]") {
  CHECK_THROWS_WITH(MakePolicy("greedy", PolicyOptions{}), Catch::Contains("unknown policy"));
  PolicyOptions missing;
  missing.vin_run_dir = "/nonexistent/run";
  CHECK_THROWS_WITH(MakePolicy("vin", missing), Catch::Contains("/nonexistent/run"));
  CHECK(ArgMax({}) == -1);
  CHECK(ArgMax({1.0, 3.0, 3.0}) == 1);
}

// Hand-made episodes: the summary's numbers computed by hand, not by the formula under test.
EpisodeResult HandMadeEpisode(const std::string& policy,
                              std::vector<double> chamfer,
                              std::vector<double> fscore) {
  EpisodeResult episode;
  episode.policy = policy;
  for (size_t k = 0; k < chamfer.size(); ++k) {
    StepRecord step;
    step.step = static_cast<int>(k);
    step.metrics.chamfer = chamfer[k];
    step.metrics.fscore = fscore[k];
    step.path_length_m = 1.5 * static_cast<double>(k);
    episode.steps.push_back(step);
  }
  return episode;
}

TEST_CASE("Summary: gap closed, final means and the F-score area on hand-computed numbers",
          "[planner]") {
  const std::vector<EpisodeResult> episodes = {
      HandMadeEpisode("random", {2.0, 1.4, 1.2}, {0.1, 0.2, 0.3}),
      HandMadeEpisode("oracle", {2.0, 0.8, 0.2}, {0.1, 0.5, 0.7}),
      HandMadeEpisode("coverage", {2.0, 1.0, 0.5}, {0.1, 0.3, 0.5}),
      HandMadeEpisode("coverage", {2.0, 1.2, 0.9}, {0.1, 0.3, 0.3})};
  const std::vector<PolicySummary> summary = Summarize(episodes, 2);
  REQUIRE(summary.size() == 3);
  CHECK(summary[2].policy == "coverage");
  CHECK(summary[2].episodes == 2);
  CHECK(summary[2].final_chamfer == Approx(0.7));  // (0.5 + 0.9) / 2
  CHECK(summary[2].final_fscore == Approx(0.4));   // (0.5 + 0.3) / 2
  // Trapezoids over two steps, / 2: (0.2 + 0.4) / 2 = 0.3 and (0.2 + 0.3) / 2 = 0.25.
  CHECK(summary[2].fscore_auc == Approx(0.275));
  CHECK(summary[2].final_path_length_m == Approx(3.0));
  CHECK(summary[2].steps_taken == 4);
  CHECK(summary[2].unsafe_steps == 0);
  // (CD_random - CD) / (CD_random - CD_oracle) = (1.2 - 0.7) / (1.2 - 0.2) = 0.5.
  REQUIRE(summary[2].gap_closed.has_value());
  CHECK(*summary[2].gap_closed == Approx(0.5));
  // (F - F_random) / (F_oracle - F_random) = (0.4 - 0.3) / (0.7 - 0.3) = 0.25.
  REQUIRE(summary[2].fscore_gap_closed.has_value());
  CHECK(*summary[2].fscore_gap_closed == Approx(0.25));
  CHECK(*summary[0].fscore_gap_closed == Approx(0.0));
  CHECK(*summary[1].fscore_gap_closed == Approx(1.0));
  CHECK_THAT(SummaryJson(summary, 2, 0.05), Catch::Contains("\"fscore_gap_closed\""));
  CHECK_THAT(SummaryMarkdown(summary, 0.05), Catch::Contains("| 50.0 % | 25.0 % |"));
  // Without the random baseline there is no gap to close.
  CHECK_FALSE(Summarize({episodes[1], episodes[2]}, 2)[1].gap_closed.has_value());
  // Baselines that end within 0.001 of F-score leave no F-score gap (the ratio would be noise),
  // while their Chamfer gap still counts.
  const std::vector<PolicySummary> level =
      Summarize({HandMadeEpisode("random", {2.0, 1.2}, {0.1, 0.3094}),
                 HandMadeEpisode("oracle", {2.0, 0.2}, {0.1, 0.3090}),
                 HandMadeEpisode("coverage", {2.0, 0.7}, {0.1, 0.35})},
                1);
  CHECK_FALSE(level[2].fscore_gap_closed.has_value());
  REQUIRE(level[2].gap_closed.has_value());
  CHECK(*level[2].gap_closed == Approx(0.5));
  CHECK_THAT(SummaryMarkdown(level, 0.05), Catch::Contains("| 50.0 % | n/a |"));
}

// Two starts: a resample of two with replacement holds {a, a}, {a, b} or {b, b}, each often in
// 2,000 draws, so the interval runs from the smallest of the three gaps to the largest, all by
// hand.
TEST_CASE("Summary: the 95 % intervals of the gaps closed span the resamples' gaps, by hand",
          "[planner]") {
  const auto at = [](EpisodeResult episode, const std::string& scene) {
    episode.scene_id = scene;
    return episode;
  };
  std::vector<EpisodeResult> episodes = {at(HandMadeEpisode("random", {3.0, 1.0}, {0.1, 0.3}), "a"),
                                         at(HandMadeEpisode("oracle", {3.0, 0.2}, {0.1, 0.7}), "a"),
                                         at(HandMadeEpisode("vin", {3.0, 0.4}, {0.1, 0.6}), "a"),
                                         at(HandMadeEpisode("random", {3.0, 2.0}, {0.1, 0.2}), "b"),
                                         at(HandMadeEpisode("oracle", {3.0, 1.0}, {0.1, 0.6}), "b"),
                                         at(HandMadeEpisode("vin", {3.0, 1.8}, {0.1, 0.3}), "b")};
  const std::vector<PolicySummary> summary = Summarize(episodes, 1);
  REQUIRE(summary.size() == 3);
  const PolicySummary& vin = summary[2];
  // Both starts: means 1.5 / 0.6 / 1.1, so (1.5 - 1.1) / (1.5 - 0.6); F (0.45 - 0.25) / 0.4.
  CHECK(*vin.gap_closed == Approx(0.4 / 0.9));
  CHECK(*vin.fscore_gap_closed == Approx(0.5));
  // {a, a}: (1 - 0.4) / 0.8 = 0.75 and F 0.3 / 0.4 = 0.75; {b, b}: 0.2 / 1 and F 0.1 / 0.4.
  REQUIRE(vin.gap_closed_95.has_value());
  CHECK((*vin.gap_closed_95)[0] == Approx(0.2));
  CHECK((*vin.gap_closed_95)[1] == Approx(0.75));
  REQUIRE(vin.fscore_gap_closed_95.has_value());
  CHECK((*vin.fscore_gap_closed_95)[0] == Approx(0.25));
  CHECK((*vin.fscore_gap_closed_95)[1] == Approx(0.75));
  CHECK((*summary[1].gap_closed_95)[0] == Approx(1.0));  // the oracle closes its own gap always
  CHECK((*summary[1].gap_closed_95)[1] == Approx(1.0));
  CHECK_THAT(SummaryMarkdown(summary, 0.05),
             Catch::Contains("| 44.4 % [20, 75] | 50.0 % [25, 75] |"));
  const nlohmann::json json = nlohmann::json::parse(SummaryJson(summary, 1, 0.05));
  CHECK(json["policies"][2]["gap_closed_95"][1].get<double>() == Approx(0.75));
  CHECK(SummaryJson(Summarize(episodes, 1), 1, 0.05) == SummaryJson(summary, 1, 0.05));
  // A policy without an episode of some start cannot be paired: no interval, the means stay.
  episodes.pop_back();
  const std::vector<PolicySummary> unpaired = Summarize(episodes, 1);
  CHECK_FALSE(unpaired[2].gap_closed_95.has_value());
  CHECK(unpaired[2].gap_closed.has_value());
  CHECK(nlohmann::json::parse(SummaryJson(unpaired, 1, 0.05))["policies"][2]["gap_closed_95"]
            .is_null());
}

TEST_CASE("EpisodeTimingLines: one line per step taken, with its wall times", "[planner]") {
  EpisodeResult episode = HandMadeEpisode("coverage", {2.0, 1.0, 0.5}, {0.1, 0.3, 0.5});
  episode.scene_id = "s";
  episode.start_snippet = 4;
  episode.steps[1].decision_ms = 12.5;
  episode.steps[1].step_ms = 40;
  episode.steps[2].decision_ms = 7;
  episode.steps[2].step_ms = 30.25;
  std::istringstream lines(EpisodeTimingLines(episode));
  std::vector<nlohmann::json> parsed;
  for (std::string line; std::getline(lines, line);) parsed.push_back(nlohmann::json::parse(line));
  REQUIRE(parsed.size() == 2);  // step 0 is the start: nothing was decided or taken
  CHECK(parsed[0] == nlohmann::json{{"scene_id", "s"},
                                    {"start_snippet", 4},
                                    {"policy", "coverage"},
                                    {"step", 1},
                                    {"decision_ms", 12.5},
                                    {"step_ms", 40.0}});
  CHECK(parsed[1].at("step") == 2);
  CHECK(parsed[1].at("step_ms") == 30.25);
}

TEST_CASE("VinPick: the best valid candidate, else the highest expected score", "[planner]") {
  CHECK(VinPick(2, {0.9, 0.1, 0.5}) == 2);   // the scorer's best valid one, even if not the max
  CHECK(VinPick(-1, {0.2, 0.9, 0.5}) == 1);  // none valid: the highest score
  CHECK(VinPick(-1, {}) == -1);
}

TEST_CASE("Summary: gap closed is 0 for random and 1 for the oracle", "[planner]") {
  const std::vector<EpisodeResult> episodes = {Run("oracle", 2), Run("random", 2)};
  const std::vector<PolicySummary> summary = Summarize(episodes, 3);
  REQUIRE(summary.size() == 2);
  REQUIRE(summary[0].gap_closed.has_value());
  CHECK(*summary[0].gap_closed == Approx(1.0));
  CHECK(*summary[1].gap_closed == Approx(0.0));
  CHECK(summary[0].fscore_auc > 0);
  CHECK_THAT(SummaryJson(summary, 3, 0.05), Catch::Contains("\"gap_closed\""));
}

TEST_CASE("Journal: replaying the logged steps rebuilds the identical episode", "[planner]") {
  const Fixture& f = Shared();
  EpisodeOptions options;
  options.steps = 3;
  const EpisodeWorld world(f.mesh, f.scene.RgbCamera(), oracle::OracleOptions{}, options);
  const std::unique_ptr<Policy> policy = MakePolicy("random", PolicyOptions{});
  const EpisodeResult original = RunEpisode(world, f.start, policy.get());
  testing::TempDir dir;
  const std::string path = dir.File("journal.jsonl");
  JournalEpisode(original, path);
  // A crash in the middle of the next append leaves a torn line: it is dropped.
  WriteFileAtomically(path, ReadFile(path) + "{\"scene_id\": \"x\", \"sta");
  const EpisodeJournal journal(path);
  const std::vector<JournalEntry> entries = journal.EntriesOf(f.start.scene_id, f.start.index);
  REQUIRE(entries.size() == 3);
  CHECK(ReadFile(path).back() == '\n');
  Episode replayed(world, f.start, "random");
  Replay(entries, &replayed);
  CHECK(replayed.done());
  CHECK(EpisodeJsonLines(replayed.result()) == EpisodeJsonLines(original));
  // Half replayed, then continued by hand: the same as never having stopped.
  Episode resumed(world, f.start, "random");
  Replay({entries[0]}, &resumed);
  CHECK(resumed.step() == 1);
  CHECK(resumed.reconstruction().index == aria::EpisodeSnippetIndex(f.start.index, 1));
  CHECK(resumed.reconstruction().episode_step == 1);
  CHECK(EpisodeJsonLines(resumed.result()) ==
        EpisodeJsonLines(original).substr(0, EpisodeJsonLines(resumed.result()).size()));
  CHECK_THROWS_AS(Replay({entries[2]}, &resumed), ConfigError);
}

TEST_CASE("Journal: a corrupt line is refused, naming the file and line", "[planner]") {
  testing::TempDir dir;
  const std::string path = dir.File("journal.jsonl");
  WriteFileAtomically(path,
                      "{\"scene_id\": \"a\", \"start_snippet\": 1, \"step\": 1, "
                      "\"ended_early\": \"no_valid_candidates\"}\n{\"scene_id\": 3}\n");
  CHECK_THROWS_WITH(EpisodeJournal(path), Catch::Contains(path + ":2:"));
}

}  // namespace
}  // namespace nbv::planner
