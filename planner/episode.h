// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "aria/snippets.h"
#include "geometry/camera_model.h"
#include "geometry/mesh_raycaster.h"
#include "oracle/oracle_labeler.h"
#include "planner/capture.h"
#include "planner/metrics.h"
#include "util/parameters.h"

namespace nbv::planner {

class Policy;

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
  double path_length_m = 0;  // rig travel since the start
  // Wall times (reported beside the episode's bytes, never in them): the policy's choice, and the
  // whole step (candidates, choice, capture, metrics).
  double decision_ms = 0;
  double step_ms = 0;
};

struct EpisodeResult {
  std::string scene_id;
  int start_snippet = 0;
  std::string policy;
  std::vector<StepRecord> steps;  // step 0 .. the last step taken
  // Why the episode stopped before K steps ("" when it ran them all): no_valid_candidates.
  std::string ended_early;
};

// Runs one episode of `policy` from `start` (a snippet of world's scene). Throws ConfigError when
// the start has no frame or no point inside the evaluation region. Deterministic: same inputs,
// options and seed give the same result (wall times aside) for any thread count.
EpisodeResult RunEpisode(const EpisodeWorld& world, const aria::Snippet& start, Policy* policy);

}  // namespace nbv::planner
