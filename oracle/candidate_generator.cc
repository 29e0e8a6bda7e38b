// SPDX-License-Identifier: Apache-2.0
#include "oracle/candidate_generator.h"

#include <cmath>
#include <memory>

#include "geometry/rig_frames.h"
#include "util/errors.h"
#include "util/options_check.h"
#include "util/random.h"

namespace nbv::oracle {
namespace {

using Eigen::Vector3d;
using geometry::Rigid3d;

constexpr double kDegToRad = M_PI / 180.0;

// A unit direction: uniform on the sphere, or Power Spherical about +Z (the sampling frame's
// forward axis) with concentration kappa (De Cao and Aziz 2020: t = 2 Beta(1 + kappa, 1) - 1).
Vector3d DrawDirection(const CandidateOptions& options, Rng* rng) {
  if (options.sampling == SamplingStrategy::kUniformSphere) {
    Vector3d v;
    do {
      v = Vector3d(rng->Normal(), rng->Normal(), rng->Normal());
    } while (v.squaredNorm() < 1e-12);
    return v.normalized();
  }
  const double t = 2.0 * std::pow(rng->Uniform(), 1.0 / (1.0 + options.kappa)) - 1.0;
  const double phi = rng->Uniform(0, 2 * M_PI);
  const double s = std::sqrt(std::max(0.0, 1.0 - t * t));
  return Vector3d(s * std::cos(phi), s * std::sin(phi), t);
}

// Squeezes a direction into the azimuth / elevation caps without rejection (original
// _scale_into_caps): azimuth atan2(x, z) scaled by span / 360 deg; sin(elevation) mapped
// linearly from [-1, 1] onto [sin(min), sin(max)], which keeps the band area-uniform.
Vector3d ScaleIntoCaps(const Vector3d& direction, const CandidateOptions& options) {
  const double azimuth =
      std::atan2(direction.x(), direction.z()) * options.azimuth_span_deg / 360.0;
  const double low = std::sin(options.min_elevation_deg * kDegToRad);
  const double high = std::sin(options.max_elevation_deg * kDegToRad);
  const double y = low + (std::clamp(direction.y(), -1.0, 1.0) + 1.0) * 0.5 * (high - low);
  const double horizontal = std::sqrt(std::max(0.0, 1.0 - y * y));
  return Vector3d(horizontal * std::sin(azimuth), y, horizontal * std::cos(azimuth));
}

// Roll-free LUF orientation with +Z along `forward` and +Y towards `up` (eqs. 14-15).
Eigen::Matrix3d LookAlong(const Vector3d& forward, const Vector3d& up) {
  const Vector3d z = forward.normalized();
  Vector3d y = up - up.dot(z) * z;
  if (y.norm() < 1e-9)
    y = Vector3d::UnitX() - Vector3d::UnitX().dot(z) * z;  // looking straight up or down
  y.normalize();
  Eigen::Matrix3d R;
  R.col(0) = y.cross(z);
  R.col(1) = y;
  R.col(2) = z;
  return R;
}

}  // namespace

const EnumNames<SamplingStrategy>& SamplingStrategyNames() {
  static const EnumNames<SamplingStrategy> kNames(
      "sampling strategy",
      {{SamplingStrategy::kUniformSphere, "uniform_sphere"},
       {SamplingStrategy::kForwardPowerSpherical, "forward_powerspherical"}});
  return kNames;
}
const EnumNames<ViewDirectionMode>& ViewDirectionModeNames() {
  static const EnumNames<ViewDirectionMode> kNames(
      "view direction mode",
      {{ViewDirectionMode::kRadialAway, "radial_away"},
       {ViewDirectionMode::kForward, "forward_rig"},
       {ViewDirectionMode::kRadialTowards, "radial_towards"},
       {ViewDirectionMode::kTargetPoint, "target_point"}});
  return kNames;
}
const EnumNames<SeedMode>& SeedModeNames() {
  static const EnumNames<SeedMode> kNames(
      "seed mode",
      {{SeedMode::kPerSnippet, "per_snippet"}, {SeedMode::kSharedShell, "shared_shell"}});
  return kNames;
}

std::string ToString(SamplingStrategy value) { return SamplingStrategyNames().Name(value); }
std::string ToString(ViewDirectionMode value) { return ViewDirectionModeNames().Name(value); }
std::string ToString(SeedMode value) { return SeedModeNames().Name(value); }
SamplingStrategy SamplingStrategyFromString(const std::string& name) {
  return SamplingStrategyNames().Parse(name);
}
ViewDirectionMode ViewDirectionModeFromString(const std::string& name) {
  return ViewDirectionModeNames().Parse(name);
}
SeedMode SeedModeFromString(const std::string& name) { return SeedModeNames().Parse(name); }

bool CandidateOptions::Check(std::string* error) const {
  OptionsCheck check("CandidateOptions", error);
  check.Require(num_candidates >= 1, "num_candidates", "num_candidates >= 1", num_candidates)
      .Require(oversample_factor >= 1.0,
               "oversample_factor",
               "oversample_factor >= 1",
               oversample_factor)
      .Require(min_radius_m > 0, "min_radius_m", "min_radius_m > 0", min_radius_m)
      .Require(max_radius_m >= min_radius_m,
               "max_radius_m",
               "max_radius_m >= min_radius_m",
               max_radius_m)
      .Require(min_elevation_deg >= -90 && min_elevation_deg <= max_elevation_deg,
               "min_elevation_deg",
               "-90 <= min_elevation_deg <= max_elevation_deg",
               min_elevation_deg)
      .Require(max_elevation_deg <= 90,
               "max_elevation_deg",
               "max_elevation_deg <= 90",
               max_elevation_deg)
      .Require(azimuth_span_deg > 0 && azimuth_span_deg <= 360,
               "azimuth_span_deg",
               "0 < azimuth_span_deg <= 360",
               azimuth_span_deg)
      .Require(kappa >= 0, "kappa", "kappa >= 0", kappa)
      .Require(yaw_jitter_deg >= 0 && yaw_jitter_deg <= 180,
               "yaw_jitter_deg",
               "0 <= yaw <= 180",
               yaw_jitter_deg)
      .Require(pitch_jitter_deg >= 0 && pitch_jitter_deg <= 90,
               "pitch_jitter_deg",
               "0 <= pitch <= 90",
               pitch_jitter_deg)
      .Require(roll_jitter_deg >= 0 && roll_jitter_deg <= 180,
               "roll_jitter_deg",
               "0 <= roll <= 180",
               roll_jitter_deg)
      .Require(min_distance_to_mesh_m >= 0,
               "min_distance_to_mesh_m",
               "min_distance_to_mesh_m >= 0",
               min_distance_to_mesh_m)
      .Require(path_samples >= 2, "path_samples", "path_samples >= 2", path_samples)
      .Require(
          path_clearance_m >= 0, "path_clearance_m", "path_clearance_m >= 0", path_clearance_m);
  return check.ok() && points.Check(error);
}

std::vector<geometry::Rigid3d> CandidateSet::KeptPoses() const {
  std::vector<geometry::Rigid3d> poses;
  poses.reserve(kept.size());
  for (const int index : kept) poses.push_back(shell.at(static_cast<size_t>(index)).T_world_cam);
  return poses;
}

int CandidateSet::count(RejectionReason reason) const {
  int n = 0;
  for (const Candidate& candidate : shell) n += candidate.rejection == reason ? 1 : 0;
  return n;
}

std::vector<std::pair<std::string, int>> CandidateSet::RejectionCounts() const {
  std::vector<std::pair<std::string, int>> counts;
  for (unsigned code = 1; code <= static_cast<unsigned>(kLastRejectionReason); ++code) {
    const auto reason = static_cast<RejectionReason>(code);
    if (const int n = count(reason); n > 0) counts.emplace_back(ToString(reason), n);
  }
  return counts;
}

Rigid3d LufToRdf(const Rigid3d& T_world_luf) {
  return T_world_luf * Rigid3d(geometry::RotationZ(M_PI), Vector3d::Zero());
}

CandidateRules MeshRules(const Eigen::AlignedBox3d& occupancy_bounds,
                         const geometry::MeshRaycaster& raycaster,
                         const CandidateOptions& options) {
  CandidateRules rules;
  if (options.ensure_free_space) rules.push_back(std::make_unique<FreeSpaceRule>(occupancy_bounds));
  if (options.min_distance_to_mesh_m > 0) {
    rules.push_back(
        std::make_unique<MinDistanceToMeshRule>(raycaster, options.min_distance_to_mesh_m));
  }
  if (options.ensure_collision_free) {
    rules.push_back(std::make_unique<PathCollisionRule>(
        raycaster, options.path_samples, options.path_clearance_m));
  }
  return rules;
}

CandidateSet GenerateCandidates(const Rigid3d& T_world_last_rig,
                                const Vector3d& world_up,
                                const std::string& scene_id,
                                int snippet_index,
                                const CandidateRules& rules,
                                const CandidateOptions& options) {
  std::string error;
  if (!options.Check(&error)) throw ConfigError(error);
  CandidateSet result;
  // The rig-basis correction is applied here, once (appendix XVI-A).
  result.T_world_reference = geometry::RotateYawCw90(T_world_last_rig);
  result.T_world_sampling = options.align_to_gravity
                                ? geometry::GravityAlign(result.T_world_reference, world_up)
                                : result.T_world_reference;
  const Vector3d reference = result.T_world_reference.translation;

  const uint64_t seed = options.seed_mode == SeedMode::kSharedShell
                            ? options.seed
                            : DeriveSeed(DeriveSeed(options.seed, HashString(scene_id)),
                                         static_cast<uint64_t>(snippet_index));
  Rng rng(seed);
  const int draws =
      static_cast<int>(std::ceil(options.num_candidates * options.oversample_factor - 1e-9));
  for (int i = 0; i < draws; ++i) {
    const Vector3d direction = ScaleIntoCaps(DrawDirection(options, &rng), options);
    const double radius = rng.Uniform(options.min_radius_m, options.max_radius_m);
    const double yaw = rng.Uniform(-1, 1) * options.yaw_jitter_deg * kDegToRad;
    const double pitch = rng.Uniform(-1, 1) * options.pitch_jitter_deg * kDegToRad;
    const double roll = rng.Uniform(-1, 1) * options.roll_jitter_deg * kDegToRad;
    const Vector3d centre = result.T_world_sampling * (radius * direction);

    Vector3d forward;
    switch (options.view_mode) {
      case ViewDirectionMode::kRadialAway:
        forward = centre - reference;
        break;
      case ViewDirectionMode::kRadialTowards:
        forward = reference - centre;
        break;
      case ViewDirectionMode::kForward:
        forward = result.T_world_sampling.RotationMatrix().col(2);
        break;
      case ViewDirectionMode::kTargetPoint:
        forward = options.target_point_world - centre;
        break;
    }
    if (forward.norm() < 1e-9) forward = result.T_world_sampling.RotationMatrix().col(2);
    // Jitter in the local frame: yaw about +Y, then pitch about +X, then roll about +Z.
    const Eigen::Matrix3d delta =
        (Eigen::AngleAxisd(yaw, Vector3d::UnitY()) * Eigen::AngleAxisd(pitch, Vector3d::UnitX()) *
         Eigen::AngleAxisd(roll, Vector3d::UnitZ()))
            .toRotationMatrix();
    Candidate candidate;
    candidate.shell_index = i;
    candidate.T_world_cam = LufToRdf(Rigid3d(LookAlong(forward, world_up) * delta, centre));
    for (const auto& rule : rules) {
      if (!rule->Accept(candidate.T_world_cam, reference)) {
        candidate.rejection = rule->reason();
        break;
      }
    }
    if (candidate.rejection == RejectionReason::kNone) {
      if (static_cast<int>(result.kept.size()) < options.num_candidates) {
        result.kept.push_back(i);
      } else {
        candidate.rejection = RejectionReason::kOverCap;
      }
    }
    result.shell.push_back(candidate);
  }
  return result;
}

CandidateSet GenerateSnippetCandidates(const aria::Snippet& snippet,
                                       const geometry::MeshRaycaster& raycaster,
                                       const CandidateOptions& options) {
  return GenerateSnippetCandidates(
      snippet, MeshRules(snippet.occupancy_bounds, raycaster, options), options);
}

CandidateSet GenerateSnippetCandidates(const aria::Snippet& snippet,
                                       const CandidateRules& rules,
                                       const CandidateOptions& options) {
  if (snippet.T_world_rig.empty()) throw ConfigError("snippet has no frames");
  const Vector3d world_up = geometry::UpFromGravity(snippet.gravity_world);
  if (snippet.episode_step == 0) {
    return GenerateCandidates(
        snippet.last_T_world_rig(), world_up, snippet.scene_id, snippet.index, rules, options);
  }
  if (snippet.episode_step < 0 || snippet.episode_step > aria::kMaxEpisodeSteps ||
      snippet.episode_start < 0 ||
      snippet.index != aria::EpisodeSnippetIndex(snippet.episode_start, snippet.episode_step)) {
    throw ConfigError("snippet " + snippet.scene_id + "/" + std::to_string(snippet.index) +
                      ": episode_step " + std::to_string(snippet.episode_step) +
                      " and episode_start " + std::to_string(snippet.episode_start) +
                      " do not match its index");
  }
  CandidateOptions step_options = options;
  step_options.seed = DeriveSeed(options.seed, static_cast<uint64_t>(snippet.episode_step + 1));
  const auto draw_around = [&](const Rigid3d& T_world_rig) {
    return GenerateCandidates(
        T_world_rig, world_up, snippet.scene_id, snippet.episode_start, rules, step_options);
  };
  CandidateSet at_last_pose = draw_around(snippet.last_T_world_rig());
  if (!at_last_pose.kept.empty()) return at_last_pose;
  for (size_t back = 2; back <= snippet.T_world_rig.size(); ++back) {
    CandidateSet earlier = draw_around(snippet.T_world_rig[snippet.T_world_rig.size() - back]);
    if (!earlier.kept.empty()) return earlier;
  }
  return at_last_pose;
}

int RetracedPoses(const aria::Snippet& snippet, const CandidateSet& candidates) {
  const Vector3d& origin = candidates.T_world_reference.translation;
  for (size_t back = 0; back < snippet.T_world_rig.size(); ++back) {
    if (snippet.T_world_rig[snippet.T_world_rig.size() - 1 - back].translation == origin)
      return static_cast<int>(back);
  }
  return -1;
}

}  // namespace nbv::oracle
