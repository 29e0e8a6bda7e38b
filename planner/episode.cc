// SPDX-License-Identifier: Apache-2.0
#include "planner/episode.h"

#include <algorithm>
#include <chrono>

#include "planner/policies.h"
#include "util/check.h"
#include "util/errors.h"
#include "util/options_check.h"
#include "util/random.h"

namespace nbv::planner {
namespace {

// Captured points join R with the median fields of the start's P_t, so that the VIN reads them as
// typical points of the reconstruction (docs/closed_loop.md); 0 for an empty start.
template <typename T>
T Median(std::vector<T> values) {
  if (values.empty()) return T{};
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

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
      .Require(steps >= 1, "steps", "steps >= 1", steps)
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

EpisodeResult RunEpisode(const EpisodeWorld& world, const aria::Snippet& start, Policy* policy) {
  const EpisodeOptions& options = world.options();
  EpisodeResult result;
  result.scene_id = start.scene_id;
  result.start_snippet = start.index;
  result.policy = policy->name();
  if (start.T_world_rig.empty())
    throw ConfigError("snippet " + std::to_string(start.index) + " of scene " + start.scene_id +
                      " has no frames to start from");

  aria::Snippet reconstruction = start;
  const float inv_dist_std = Median(start.inv_dist_std), dist_std = Median(start.dist_std);
  const int32_t observations = Median(start.num_observations);
  ReconstructionEvaluator evaluator(
      world.region(), start.points_world, options.metrics, world.oracle().num_threads);

  StepRecord record;
  record.T_world_rig = start.last_T_world_rig();
  record.reconstruction_points = static_cast<int64_t>(reconstruction.num_points());
  record.metrics = evaluator.metrics();
  result.steps.push_back(record);

  const uint64_t episode_seed =
      DeriveSeed(DeriveSeed(options.seed, HashString(start.scene_id)), start.index);
  const size_t history = start.T_world_rig.size();
  uint64_t next_uid = kCapturedUidBase;
  for (int k = 1; k <= options.steps; ++k) {
    const auto step_start = std::chrono::steady_clock::now();
    oracle::CandidateOptions candidate_options = world.oracle().candidates;
    // Step 1 draws the start snippet's own shell (the one its labels have); later steps new ones.
    if (k > 1) candidate_options.seed = DeriveSeed(candidate_options.seed, k);
    const oracle::CandidateSet candidates =
        oracle::GenerateCandidates(reconstruction.last_T_world_rig(),
                                   reconstruction.occupancy_bounds,
                                   start.scene_id,
                                   start.index,
                                   world.raycaster(),
                                   candidate_options);
    if (candidates.kept.empty()) {
      result.ended_early = "no_valid_candidates";
      break;
    }
    std::vector<geometry::Rigid3d> T_world_cams;
    for (const int index : candidates.kept)
      T_world_cams.push_back(candidates.shell[index].T_world_cam);

    const uint64_t step_seed = DeriveSeed(episode_seed, static_cast<uint64_t>(k));
    const PlannerState state{reconstruction,
                             candidates,
                             T_world_cams,
                             world,
                             evaluator,
                             k,
                             step_seed,
                             DeriveSeed(step_seed, 1)};
    const auto decision_start = std::chrono::steady_clock::now();
    const PolicyChoice choice = policy->Choose(state);
    const double decision_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - decision_start)
            .count();
    NBV_CHECK(choice.index >= 0 && choice.index < static_cast<int>(T_world_cams.size()))
        << "policy " << policy->name() << " chose candidate " << choice.index << " of "
        << T_world_cams.size();

    const geometry::Rigid3d& T_world_cam = T_world_cams[choice.index];
    const CapturedPoints captured =
        world.Capture(world.Render({T_world_cam}).front(), state.capture_seed);
    const double chamfer_before = result.steps.back().metrics.chamfer;
    evaluator.Add(captured);
    for (const Eigen::Vector3f& p : captured.points_world) {
      reconstruction.point_uids.push_back(next_uid++);
      reconstruction.points_world.push_back(p);
      reconstruction.inv_dist_std.push_back(inv_dist_std);
      reconstruction.dist_std.push_back(dist_std);
      reconstruction.num_observations.push_back(observations);
      reconstruction.occupancy_bounds.extend(p.cast<double>());
    }
    const geometry::Rigid3d T_world_rig = world.RigPoseOf(T_world_cam);
    reconstruction.T_world_rig.push_back(T_world_rig);
    reconstruction.timestamps_us.push_back(reconstruction.timestamps_us.back() + kStepPeriodUs);
    if (reconstruction.T_world_rig.size() > history) {
      reconstruction.T_world_rig.erase(reconstruction.T_world_rig.begin());
      reconstruction.timestamps_us.erase(reconstruction.timestamps_us.begin());
    }

    StepRecord step;
    step.step = k;
    step.candidates = static_cast<int>(T_world_cams.size());
    step.chosen_index = choice.index;
    step.shell_index = candidates.kept[choice.index];
    step.T_world_cam = T_world_cam;
    step.T_world_rig = T_world_rig;
    step.added_points = static_cast<int64_t>(captured.size());
    step.reconstruction_points = static_cast<int64_t>(reconstruction.num_points());
    step.metrics = evaluator.metrics();
    step.rri = oracle::RelativeReconstructionImprovement(chamfer_before, step.metrics.chamfer);
    step.path_length_m =
        result.steps.back().path_length_m +
        (T_world_rig.translation - result.steps.back().T_world_rig.translation).norm();
    step.decision_ms = decision_ms;
    step.step_ms = MillisecondsSince(step_start);
    result.steps.push_back(step);
  }
  return result;
}

}  // namespace nbv::planner
