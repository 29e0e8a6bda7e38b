// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "aria/snippetizer.h"
#include "geometry/mesh_raycaster.h"
#include "geometry/rigid3d.h"
#include "oracle/candidate_rules.h"
#include "util/enum_names.h"

namespace nbv::oracle {

enum class SamplingStrategy { kUniformSphere, kForwardPowerSpherical };
enum class ViewDirectionMode { kRadialAway, kForward, kRadialTowards, kTargetPoint };
// kPerSnippet: seed derived from (seed, scene id, snippet id). kSharedShell: every snippet reuses
// one shell drawn from `seed` (what the original does by re-seeding with 0 on every call).
enum class SeedMode { kPerSnippet, kSharedShell };
// The one name table of each (used by ToString, the FromString parsers and the parameters).
const EnumNames<SamplingStrategy>& SamplingStrategyNames();
const EnumNames<ViewDirectionMode>& ViewDirectionModeNames();
const EnumNames<SeedMode>& SeedModeNames();
std::string ToString(SamplingStrategy value);
std::string ToString(ViewDirectionMode value);
std::string ToString(SeedMode value);
// These throw ConfigError on an unknown name.
SamplingStrategy SamplingStrategyFromString(const std::string& name);
ViewDirectionMode ViewDirectionModeFromString(const std::string& name);
SeedMode SeedModeFromString(const std::string& name);

// Candidate generation (paper VI-B, Tables 1-2; defaults of the original's
// CandidateViewGeneratorConfig).
struct CandidateOptions {
  int num_candidates = 60;           // N_q: candidates kept (the first valid ones in draw order)
  double oversample_factor = 2.0;    // shell draws = ceil(N_q * factor)
  double min_radius_m = 0.5;         // r_min; radii ~ U(r_min, r_max), linear as the original
  double max_radius_m = 1.8;         // r_max
  double min_elevation_deg = -20.0;  // theta_min, in the gravity-aligned sampling frame
  double max_elevation_deg = 25.0;   // theta_max
  double azimuth_span_deg = 170.0;   // psi_span (total, so +-85 deg)
  SamplingStrategy sampling = SamplingStrategy::kUniformSphere;
  double kappa = 4.0;            // Power Spherical concentration about the forward axis
  bool align_to_gravity = true;  // sample in the gravity-aligned reference frame
  ViewDirectionMode view_mode = ViewDirectionMode::kRadialAway;
  Eigen::Vector3d target_point_world = Eigen::Vector3d::Zero();  // for kTargetPoint
  // Box-uniform jitter: yaw ~ U(-yaw, yaw), pitch ~ U(-pitch, pitch), roll ~ U(-roll, roll), deg.
  // The full configured value on each side, as the original does (the paper's eq. 16 writes
  // U(-psi/2, psi/2); halve these values to get that reading).
  double yaw_jitter_deg = 60.0;    // psi_delta
  double pitch_jitter_deg = 30.0;  // theta_delta
  double roll_jitter_deg = 0.0;    // phi_delta
  // Pruning rules, in this order.
  bool ensure_free_space = true;        // centre inside the occupancy bounds
  double min_distance_to_mesh_m = 0.2;  // centre strictly farther from the mesh (0 disables)
  bool ensure_collision_free = true;    // straight path from the rig keeps path_clearance_m
  int path_samples = 32;
  double path_clearance_m = 0.1;
  uint64_t seed = 0;
  SeedMode seed_mode = SeedMode::kPerSnippet;
  // What the rules prune against (the rules above are the mesh's), and the point rules.
  CandidatePruning pruning = CandidatePruning::kAuto;
  PointPruningOptions points;

  bool Check(std::string* error) const;
};

// One shell draw. The camera frame is the camera model's: x right, y down, z forward (RDF,
// +X along image u); the paper's LUF camera frame is this one turned 180 deg about z.
struct Candidate {
  int shell_index = 0;
  geometry::Rigid3d T_world_cam;
  RejectionReason rejection = RejectionReason::kNone;  // kNone for kept candidates
};

struct CandidateSet {
  geometry::Rigid3d T_world_reference;  // last rig pose after RotateYawCw90 (LUF)
  geometry::Rigid3d T_world_sampling;   // its gravity-aligned version (or itself)
  std::vector<Candidate> shell;         // every draw, in draw order, with its rejection reason
  std::vector<int> kept;                // shell indices of the kept candidates, in draw order
  std::string mesh_sha256;  // of the mesh the shell was pruned against ("" when unknown)
  int count(RejectionReason reason) const;
  // The reasons that rejected at least one draw (ToString names) with their counts, in reason
  // order.
  std::vector<std::pair<std::string, int>> RejectionCounts() const;
  // The kept candidates' camera poses (T_world_cam, RDF), in kept order.
  std::vector<geometry::Rigid3d> KeptPoses() const;
};

// The mesh rules of `options`, in order: free space (inside `occupancy_bounds`), clearance from
// the mesh, collision-free path. `raycaster` must outlive them.
CandidateRules MeshRules(const Eigen::AlignedBox3d& occupancy_bounds,
                         const geometry::MeshRaycaster& raycaster,
                         const CandidateOptions& options);

// Draws the shell around the snippet's last rig pose and prunes it by `rules` (MeshRules, or the
// point rules of mapping/point_rules.h). `world_up` (a unit vector, UpFromGravity) levels the
// sampling frame and the candidates' roll. The shell depends on the options, scene id and snippet
// index only, never on the rules: mesh and point pruning draw the same poses, so a shell index
// names the same view under either. Deterministic for given inputs and options.
CandidateSet GenerateCandidates(const geometry::Rigid3d& T_world_last_rig,
                                const Eigen::Vector3d& world_up,
                                const std::string& scene_id,
                                int snippet_index,
                                const CandidateRules& rules,
                                const CandidateOptions& options);

// The candidates of a snippet: GenerateCandidates around its last rig pose within its occupancy
// bounds, levelled against its gravity. For a closed-loop episode state (episode_step = k >= 1)
// they are the candidates of step k + 1 of the episode from snippet episode_start: drawn as for
// that snippet, with the seed DeriveSeed(seed, k + 1), so that step 1 offers the start snippet's
// own (labeled) shell and every later step a shell of its own. An episode state whose shell keeps
// nothing backs out of the dead end: the same draws are made around each earlier pose of its
// history, most recent first (the rig can retrace the way it came), and the first shell that keeps
// a candidate is the state's; when none does, the last pose's (empty) shell. A recorded snippet
// (episode_step 0) never backs out, so the labels of recordings do not depend on it. Throws
// ConfigError for a snippet without frames or with episode fields that do not match its index.
CandidateSet GenerateSnippetCandidates(const aria::Snippet& snippet,
                                       const CandidateRules& rules,
                                       const CandidateOptions& options);
// With the mesh rules (MeshRules of the snippet's occupancy bounds).
CandidateSet GenerateSnippetCandidates(const aria::Snippet& snippet,
                                       const geometry::MeshRaycaster& raycaster,
                                       const CandidateOptions& options);

// How many poses of the snippet's history the rig retraces to reach the pose `candidates` were
// drawn around (their reference's position, compared exactly): 0 for the last pose, k for
// T_world_rig[size - 1 - k] (the most recent such pose), -1 when no pose of the history is it.
int RetracedPoses(const aria::Snippet& snippet, const CandidateSet& candidates);

// LUF <-> RDF camera frames (a 180 deg turn about z).
geometry::Rigid3d LufToRdf(const geometry::Rigid3d& T_world_luf);

}  // namespace nbv::oracle
