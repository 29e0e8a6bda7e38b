// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "aria/entities.h"
#include "aria/snippetizer.h"
#include "geometry/camera_model.h"
#include "geometry/mesh_raycaster.h"
#include "oracle/oracle_labeler.h"
#include "planner/capture.h"
#include "planner/reconstruction_metrics.h"
#include "util/parameters.h"

namespace nbv::mapping {
class PointMap;
}

namespace nbv::planner {

class Policy;
struct Focus;

// One closed-loop episode (docs/closed_loop.md): the reconstruction R_0 is a snippet's P_t and the
// rig stands at its last pose; each step generates and prunes candidates around the rig, a policy
// picks one, the simulated sensor captures it, R_k = R_{k-1} u P_q, and the rig moves there.
struct EpisodeOptions {
  int steps = 10;  // K
  CaptureOptions capture;
  MetricsOptions metrics;
  uint64_t seed = 0;  // candidate shells beyond step 1, captures, the random policy, the region

  bool Check(std::string* error) const;
};
void RegisterParameters(EpisodeOptions* options, ParameterSet* parameters);  // planner.*

// The scene an episode runs in: the prepared GT mesh with its BVH, the candidate camera, the RGB
// extrinsic that moves the rig, and the options. Const and shareable between episodes; the mesh
// must outlive it.
class EpisodeWorld {
 public:
  // rgb: the calibration candidates are derived from. Throws ConfigError for bad options.
  EpisodeWorld(const geometry::TriangleMesh& mesh,
               const geometry::CameraCalibration& rgb,
               const oracle::OracleOptions& oracle,
               const EpisodeOptions& episode);
  ~EpisodeWorld();

  const geometry::TriangleMesh& mesh() const { return mesh_; }
  const geometry::MeshRaycaster& raycaster() const { return *raycaster_; }
  const geometry::CameraModel& camera() const { return camera_; }
  const oracle::OracleOptions& oracle() const { return oracle_; }
  const EpisodeOptions& options() const { return episode_; }
  // The evaluation region, the same for every episode and policy in this scene.
  const EvaluationRegion& region() const { return *region_; }

  // Renders views with the oracle's renderer (threads over views).
  std::vector<oracle::CandidateRender> Render(
      const std::vector<geometry::Rigid3d>& T_world_cams) const;
  // The points a capture of this render adds (CaptureOptions), deterministic for the seed.
  CapturedPoints Capture(const oracle::CandidateRender& render, uint64_t seed) const;
  // The rig pose whose RGB camera is at T_world_cam: T_world_cam * T_device_camera^-1.
  geometry::Rigid3d RigPoseOf(const geometry::Rigid3d& T_world_cam) const;

 private:
  const geometry::TriangleMesh& mesh_;
  geometry::Rigid3d T_camera_device_;
  oracle::OracleOptions oracle_;
  EpisodeOptions episode_;
  geometry::CameraModel camera_;
  std::unique_ptr<geometry::MeshRaycaster> raycaster_;
  std::unique_ptr<EvaluationRegion> region_;
};

// The state after a step (step 0: the start).
struct StepRecord {
  int step = 0;
  int candidates = 0;     // kept candidates offered to the policy (0 at step 0)
  int chosen_index = -1;  // into the kept candidates
  int shell_index = -1;
  geometry::Rigid3d T_world_cam;  // the chosen view (step 0: none)
  geometry::Rigid3d T_world_rig;  // the rig after the step
  double rri = 0;  // (CD_{k-1} - CD_k) / CD_{k-1} against the region: the exact RRI taken
  int64_t added_points = 0;
  int64_t reconstruction_points = 0;  // |R_k|, inside the region or not
  ReconstructionMetrics metrics;
  // With a focus: the metrics against the entity's region, and the step's RRI_e there.
  std::optional<ReconstructionMetrics> focus_metrics;
  double focus_rri = 0;
  double path_length_m = 0;  // rig travel since the start, retraced stretches included
  // How many poses of the state's history the rig retraced before the step because the shell
  // around its pose kept nothing (oracle::GenerateSnippetCandidates backs out); 0 normally.
  int retraced_poses = 0;
  // The positions it walked back through, newest first (figures draw the way; episodes.jsonl
  // keeps only the count, from which a replay rebuilds them).
  std::vector<Eigen::Vector3d> way_back;
  // The mesh rule that rejects the view taken, judged from the rig's position before the step
  // (too_close_to_mesh, path_collision), "" when the mesh keeps it. Always "" when the candidates
  // were pruned against the mesh; with point pruning, a step through geometry the points missed.
  std::string mesh_rejection;
  // Wall times (reported beside the episode's bytes, never in them): the policy's choice, and the
  // whole step (candidates, choice, capture, metrics).
  double decision_ms = 0;
  double step_ms = 0;
};

struct EpisodeResult {
  std::string scene_id;
  int start_snippet = 0;
  std::string policy;
  std::optional<aria::Entity> focus;  // the entity the episode focused on, when it had one
  std::vector<StepRecord> steps;      // step 0 .. the last step taken
  // Why the episode stopped before K steps ("" when it ran them all): no_valid_candidates.
  std::string ended_early;
  // For no_valid_candidates: how many of the last shell's draws each pruning rule rejected
  // (ToString(RejectionReason) -> count), so a user sees which rule left nothing.
  std::map<std::string, int> ended_early_rejections;
};

// One episode as a state machine, for callers that choose views themselves (view_executor takes
// the VIN's pick from nbv/vin_scores): the candidates of the next step, then Take() the chosen one.
// RunEpisode drives it with a Policy. The world must outlive it.
class Episode {
 public:
  // Throws ConfigError when the start has no frame or no point inside the evaluation region (or
  // the focus's). `walk_map` (optional; must outlive the episode): the device's point map of the
  // recording before the start, which point pruning extends by R_k at every step
  // (WalkMapsBefore). `focus` (optional; must outlive the episode): an entity measured beside the
  // scene at every step, which the oracle policy optimises (eq. 51).
  Episode(const EpisodeWorld& world,
          const aria::Snippet& start,
          const std::string& policy,
          const mapping::PointMap* walk_map = nullptr,
          const Focus* focus = nullptr);
  ~Episode();

  // R_k as the snippet the next choice reads: every point so far with its fields, the last poses,
  // index EpisodeSnippetIndex(start, k) and episode_step k (the start snippet itself at k = 0).
  const aria::Snippet& reconstruction() const { return reconstruction_; }
  const ReconstructionEvaluator& evaluator() const { return *evaluator_; }
  const Focus* focus() const { return focus_; }
  // R_k against the focus's region; nullptr without a focus.
  const ReconstructionEvaluator* focus_evaluator() const { return focus_evaluator_.get(); }
  int step() const { return static_cast<int>(result_.steps.size()) - 1; }
  bool done() const { return step() >= world_.options().steps || !result_.ended_early.empty(); }
  const EpisodeResult& result() const { return result_; }

  // The candidates of step k + 1 (oracle::GenerateSnippetCandidates of reconstruction(), backing
  // out along the history when the rig's own shell keeps nothing), pruned
  // against the mesh, or with candidates.pruning = points against the point map of R_k (every
  // point so far, mapping::PointMap), added to a copy of the walk's map when there is one:
  // policies then choose among views the device could judge safe, while capture and metrics
  // still use the mesh.
  oracle::CandidateSet NextCandidates() const;
  // The seeds of step k + 1: the policy's, and the capture's.
  uint64_t NextStepSeed() const;
  uint64_t NextCaptureSeed() const;
  // Takes view T_world_cam (kept candidate chosen_index of `candidates` offered; shell_index in
  // the shell) as step k + 1: the rig first retraces `retraced_poses` poses of the state's history
  // (oracle::RetracedPoses of the step's candidates: 0 unless the shell backed out of a dead end),
  // each joining the history as a frame, then it captures the view, grows R and records the step.
  // The wall times of the choice and of making the candidates go into the record's timings.
  // Throws ConfigError when retraced_poses is not an index into the history.
  const StepRecord& Take(const geometry::Rigid3d& T_world_cam,
                         int candidates,
                         int chosen_index,
                         int shell_index,
                         int retraced_poses = 0,
                         double decision_ms = 0,
                         double candidates_ms = 0);
  // Ends the episode before K steps, e.g. "no_valid_candidates", with the rejections behind it
  // (EpisodeResult::ended_early_rejections; a journal's replay passes the logged ones).
  void EndEarly(const std::string& reason, const std::map<std::string, int>& rejections = {}) {
    result_.ended_early = reason;
    result_.ended_early_rejections = rejections;
  }
  // Ends it with no_valid_candidates, recording the rejections of the shell that had none.
  void EndForWantOfCandidates(const oracle::CandidateSet& candidates);

 private:
  // StepRecord::mesh_rejection of the view T_world_cam taken from rig_before.
  std::string MeshRejection(const geometry::Rigid3d& T_world_cam,
                            const Eigen::Vector3d& rig_before) const;

  const EpisodeWorld& world_;
  const mapping::PointMap* walk_map_;
  const Focus* focus_;
  aria::Snippet reconstruction_;
  std::unique_ptr<ReconstructionEvaluator> evaluator_;
  std::unique_ptr<ReconstructionEvaluator> focus_evaluator_;
  EpisodeResult result_;
  size_t history_ = 0;
  float inv_dist_std_ = 0, dist_std_ = 0;
  int32_t observations_ = 0;
  uint64_t episode_seed_ = 0, next_uid_ = 0;
};

// Runs one episode of `policy` from `start` (a snippet of world's scene); with `reconstruction`,
// also returns R_K there. Throws ConfigError when the start has no frame or no point inside the
// evaluation region. Deterministic: same inputs, options and seed give the same result (wall
// times aside) for any thread count.
EpisodeResult RunEpisode(const EpisodeWorld& world,
                         const aria::Snippet& start,
                         Policy* policy,
                         aria::Snippet* reconstruction = nullptr,
                         const mapping::PointMap* walk_map = nullptr,
                         const Focus* focus = nullptr);

// The point maps a device has when a walk reaches each of `starts` (ascending): snippets
// 0 .. start - 1 of the snippetizer inserted in order (the map nbv_guide holds there), each
// snippet once for all starts. What Episode's point pruning extends; empty for the first snippet.
std::vector<mapping::PointMap> WalkMapsBefore(const aria::Snippetizer& snippetizer,
                                              const std::vector<int>& starts,
                                              const oracle::PointPruningOptions& options);

}  // namespace nbv::planner
