// SPDX-License-Identifier: Apache-2.0
#include "planner/episode.h"

#include <algorithm>
#include <chrono>

#include "mapping/point_rules.h"
#include "planner/focus.h"
#include "planner/policies.h"
#include "util/check.h"
#include "util/errors.h"
#include "util/options_check.h"
#include "util/random.h"
#include "util/statistics.h"

namespace nbv::planner {
namespace {

// Captured points get uids above every real one (the top bit set), in capture order.
constexpr uint64_t kCapturedUidBase = uint64_t{1} << 63;
constexpr int64_t kStepPeriodUs = 100000;  // one step is one 10 Hz frame later

double MillisecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace

bool EpisodeOptions::Check(std::string* error) const {
  if (!capture.Check(error) || !metrics.Check(error)) return false;
  return OptionsCheck("EpisodeOptions", error)
      .Require(steps >= 1 && steps <= aria::kMaxEpisodeSteps,
               "steps",
               "1 <= steps <= " + std::to_string(aria::kMaxEpisodeSteps),
               steps)
      .ok();
}

void RegisterParameters(EpisodeOptions* options, ParameterSet* parameters) {
  parameters->Add("planner.steps", &options->steps, "Steps K of an episode");
  parameters->Add("planner.seed",
                  &options->seed,
                  "Seed of the shells after step 1, the captures, the random policy and the "
                  "recall samples");
  RegisterParameters(&options->capture, parameters);
  RegisterParameters(&options->metrics, parameters);
}

EpisodeWorld::EpisodeWorld(const geometry::TriangleMesh& mesh,
                           const geometry::CameraCalibration& rgb,
                           const oracle::OracleOptions& oracle,
                           const EpisodeOptions& episode)
    : mesh_(mesh),
      T_camera_device_(rgb.T_device_camera.Inverse()),
      oracle_(oracle),
      episode_(episode),
      camera_(oracle::CandidateCamera(rgb, oracle.render)) {
  std::string error;
  if (!oracle.Check(&error) || !episode.Check(&error)) throw ConfigError(error);
  raycaster_ = std::make_unique<geometry::MeshRaycaster>(mesh_);
  region_ = std::make_unique<EvaluationRegion>(mesh_, episode.metrics, DeriveSeed(episode.seed, 1));
}

EpisodeWorld::~EpisodeWorld() = default;

std::vector<oracle::CandidateRender> EpisodeWorld::Render(
    const std::vector<geometry::Rigid3d>& T_world_cams) const {
  return oracle::RenderCandidates(
      *raycaster_, camera_, T_world_cams, oracle_.render, oracle_.num_threads);
}

CapturedPoints EpisodeWorld::Capture(const oracle::CandidateRender& render, uint64_t seed) const {
  return CapturePoints(render,
                       camera_.width(),
                       camera_.height(),
                       oracle_.render.backprojection_stride,
                       episode_.capture,
                       seed);
}

geometry::Rigid3d EpisodeWorld::RigPoseOf(const geometry::Rigid3d& T_world_cam) const {
  return T_world_cam * T_camera_device_;
}

Episode::Episode(const EpisodeWorld& world,
                 const aria::Snippet& start,
                 const std::string& policy,
                 const mapping::PointMap* walk_map,
                 const Focus* focus)
    : world_(world),
      walk_map_(walk_map),
      focus_(focus),
      reconstruction_(start),
      history_(start.T_world_rig.size()) {
  result_.scene_id = start.scene_id;
  result_.start_snippet = start.index;
  result_.policy = policy;
  if (start.T_world_rig.empty() || start.episode_step != 0) {
    throw ConfigError("snippet " + std::to_string(start.index) + " of scene " + start.scene_id +
                      (start.T_world_rig.empty() ? " has no frames to start from"
                                                 : " is an episode state, not a start"));
  }
  // Captured points join R with the median fields of the start's P_t, so that the VIN reads them
  // as typical points of the reconstruction (docs/closed_loop.md); 0 for an empty start.
  inv_dist_std_ = UpperMedian(start.inv_dist_std);
  dist_std_ = UpperMedian(start.dist_std);
  observations_ = UpperMedian(start.num_observations);
  evaluator_ = std::make_unique<ReconstructionEvaluator>(
      world.region(), start.points_world, world.options().metrics, world.oracle().num_threads);
  if (focus != nullptr) {
    result_.focus = focus->entity;
    focus_evaluator_ = std::make_unique<ReconstructionEvaluator>(
        *focus->region, start.points_world, world.options().metrics, world.oracle().num_threads);
  }
  episode_seed_ = DeriveSeed(DeriveSeed(world.options().seed, HashString(start.scene_id)),
                             static_cast<uint64_t>(start.index));
  next_uid_ = kCapturedUidBase;
  StepRecord record;
  record.T_world_rig = start.last_T_world_rig();
  record.reconstruction_points = static_cast<int64_t>(reconstruction_.num_points());
  record.metrics = evaluator_->metrics();
  if (focus_evaluator_) record.focus_metrics = focus_evaluator_->metrics();
  result_.steps.push_back(record);
}

Episode::~Episode() = default;

oracle::CandidateSet Episode::NextCandidates() const {
  const oracle::CandidateOptions& options = world_.oracle().candidates;
  if (oracle::ResolvePruning(options.pruning, true) == oracle::CandidatePruning::kPoints) {
    // The walk's map and R_k, built afresh from them: the same state gives the same candidates,
    // resumed from a journal or not.
    mapping::PointMap map = walk_map_ ? *walk_map_ : mapping::PointMap(options.points);
    return mapping::GeneratePointPrunedCandidates(&map, reconstruction_, options);
  }
  return oracle::GenerateSnippetCandidates(reconstruction_, world_.raycaster(), options);
}

std::string Episode::MeshRejection(const geometry::Rigid3d& T_world_cam,
                                   const Eigen::Vector3d& rig_before) const {
  const oracle::CandidateOptions& c = world_.oracle().candidates;
  const oracle::MinDistanceToMeshRule clearance(world_.raycaster(), c.min_distance_to_mesh_m);
  if (!clearance.Accept(T_world_cam, rig_before)) return oracle::ToString(clearance.reason());
  const oracle::PathCollisionRule path(world_.raycaster(), c.path_samples, c.path_clearance_m);
  if (!path.Accept(T_world_cam, rig_before)) return oracle::ToString(path.reason());
  return "";
}

uint64_t Episode::NextStepSeed() const {
  return DeriveSeed(episode_seed_, static_cast<uint64_t>(step() + 1));
}

uint64_t Episode::NextCaptureSeed() const { return DeriveSeed(NextStepSeed(), 1); }

const StepRecord& Episode::Take(const geometry::Rigid3d& T_world_cam,
                                int candidates,
                                int chosen_index,
                                int shell_index,
                                int retraced_poses,
                                double decision_ms,
                                double candidates_ms) {
  const auto step_start = std::chrono::steady_clock::now();
  NBV_CHECK(!done()) << "episode " << result_.scene_id << "/" << result_.start_snippet
                     << " is done";
  std::vector<geometry::Rigid3d>& history = reconstruction_.T_world_rig;
  if (retraced_poses < 0 || retraced_poses >= static_cast<int>(history.size())) {
    throw ConfigError("episode " + result_.scene_id + "/" + std::to_string(result_.start_snippet) +
                      " step " + std::to_string(step() + 1) + ": cannot retrace " +
                      std::to_string(retraced_poses) + " of its " + std::to_string(history.size()) +
                      " poses");
  }
  // The way back, newest first: the rig walks it before the view is taken.
  const std::vector<geometry::Rigid3d> way_back(history.rbegin() + 1,
                                                history.rbegin() + 1 + retraced_poses);
  double retraced_m = 0;
  Eigen::Vector3d rig_before = history.back().translation;
  for (const geometry::Rigid3d& pose : way_back) {
    retraced_m += (pose.translation - rig_before).norm();
    rig_before = pose.translation;
  }
  CapturedPoints captured = world_.Capture(world_.Render({T_world_cam}).front(), NextCaptureSeed());
  const StepRecord& previous = result_.steps.back();
  const double chamfer_before = previous.metrics.chamfer;
  const int64_t added_points = static_cast<int64_t>(captured.size());
  for (const Eigen::Vector3f& p : captured.points_world) {
    reconstruction_.point_uids.push_back(next_uid_++);
    reconstruction_.points_world.push_back(p);
    reconstruction_.inv_dist_std.push_back(inv_dist_std_);
    reconstruction_.dist_std.push_back(dist_std_);
    reconstruction_.num_observations.push_back(observations_);
    reconstruction_.occupancy_bounds.extend(p.cast<double>());
  }
  if (focus_evaluator_) focus_evaluator_->Add(captured);
  evaluator_->Add(std::move(captured));
  const geometry::Rigid3d T_world_rig = world_.RigPoseOf(T_world_cam);
  std::vector<int64_t>& timestamps = reconstruction_.timestamps_us;
  for (const geometry::Rigid3d& pose : way_back) {
    history.push_back(pose);
    timestamps.push_back(timestamps.back() + kStepPeriodUs);
  }
  history.push_back(T_world_rig);
  timestamps.push_back(timestamps.back() + kStepPeriodUs);
  if (history.size() > history_) {
    const auto excess = static_cast<std::ptrdiff_t>(history.size() - history_);
    history.erase(history.begin(), history.begin() + excess);
    timestamps.erase(timestamps.begin(), timestamps.begin() + excess);
  }

  StepRecord record;
  record.step = step() + 1;
  record.candidates = candidates;
  record.chosen_index = chosen_index;
  record.shell_index = shell_index;
  record.T_world_cam = T_world_cam;
  record.T_world_rig = T_world_rig;
  record.added_points = added_points;
  record.reconstruction_points = static_cast<int64_t>(reconstruction_.num_points());
  record.metrics = evaluator_->metrics();
  record.rri = oracle::RelativeReconstructionImprovement(chamfer_before, record.metrics.chamfer);
  if (focus_evaluator_) {
    record.focus_metrics = focus_evaluator_->metrics();
    record.focus_rri = oracle::RelativeReconstructionImprovement(previous.focus_metrics->chamfer,
                                                                 record.focus_metrics->chamfer);
  }
  record.retraced_poses = retraced_poses;
  for (const geometry::Rigid3d& pose : way_back) record.way_back.push_back(pose.translation);
  record.path_length_m =
      previous.path_length_m + retraced_m + (T_world_rig.translation - rig_before).norm();
  record.mesh_rejection = MeshRejection(T_world_cam, rig_before);
  record.decision_ms = decision_ms;
  record.step_ms = candidates_ms + decision_ms + MillisecondsSince(step_start);
  result_.steps.push_back(record);
  reconstruction_.episode_step = record.step;
  reconstruction_.episode_start = result_.start_snippet;
  reconstruction_.index = aria::EpisodeSnippetIndex(result_.start_snippet, record.step);
  return result_.steps.back();
}

void Episode::EndForWantOfCandidates(const oracle::CandidateSet& candidates) {
  std::map<std::string, int> rejections;
  for (const auto& [reason, count] : candidates.RejectionCounts()) rejections[reason] = count;
  EndEarly("no_valid_candidates", rejections);
}

EpisodeResult RunEpisode(const EpisodeWorld& world,
                         const aria::Snippet& start,
                         Policy* policy,
                         aria::Snippet* reconstruction,
                         const mapping::PointMap* walk_map,
                         const Focus* focus) {
  Episode episode(world, start, policy->name(), walk_map, focus);
  while (!episode.done()) {
    const auto step_start = std::chrono::steady_clock::now();
    const oracle::CandidateSet candidates = episode.NextCandidates();
    if (candidates.kept.empty()) {
      episode.EndForWantOfCandidates(candidates);
      break;
    }
    const std::vector<geometry::Rigid3d> T_world_cams = candidates.KeptPoses();
    const PlannerState state{episode.reconstruction(),
                             candidates,
                             T_world_cams,
                             world,
                             episode.evaluator(),
                             episode.step() + 1,
                             episode.NextStepSeed(),
                             episode.NextCaptureSeed(),
                             episode.focus(),
                             episode.focus_evaluator()};
    const auto decision_start = std::chrono::steady_clock::now();
    const PolicyChoice choice = policy->Choose(state);
    const double decision_ms = MillisecondsSince(decision_start);
    NBV_CHECK(choice.index >= 0 && choice.index < static_cast<int>(T_world_cams.size()))
        << "policy " << policy->name() << " chose candidate " << choice.index << " of "
        << T_world_cams.size();
    const int retraced_poses = oracle::RetracedPoses(episode.reconstruction(), candidates);
    NBV_CHECK(retraced_poses >= 0) << "the candidates were not drawn around the episode's history";
    episode.Take(T_world_cams[choice.index],
                 static_cast<int>(T_world_cams.size()),
                 choice.index,
                 candidates.kept[choice.index],
                 retraced_poses,
                 decision_ms,
                 MillisecondsSince(step_start) - decision_ms);
  }
  if (reconstruction != nullptr) *reconstruction = episode.reconstruction();
  return episode.result();
}

std::vector<mapping::PointMap> WalkMapsBefore(const aria::Snippetizer& snippetizer,
                                              const std::vector<int>& starts,
                                              const oracle::PointPruningOptions& options) {
  NBV_CHECK(std::is_sorted(starts.begin(), starts.end())) << "starts must be ascending";
  std::vector<mapping::PointMap> maps;
  mapping::PointMap map(options);
  int inserted = 0;
  for (const int start : starts) {
    for (; inserted < std::min(start, snippetizer.num_snippets()); ++inserted)
      map.Insert(snippetizer.Make(inserted));
    maps.push_back(map);
  }
  return maps;
}

}  // namespace nbv::planner
