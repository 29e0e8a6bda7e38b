// SPDX-License-Identifier: Apache-2.0
#include "aria/snippetizer.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

#include "util/errors.h"
#include "util/hash.h"
#include "util/options_check.h"

namespace nbv::aria {
namespace {

// Hash of the exact bit pattern of a point, for removing exact duplicates.
struct ExactPointHash {
  size_t operator()(const Eigen::Vector3d& p) const {
    return HashCombine(HashCombine(BitsOf(p.x()), BitsOf(p.y())), BitsOf(p.z()));
  }
};
struct ExactPointEqual {
  bool operator()(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
    return a.x() == b.x() && a.y() == b.y() && a.z() == b.z();
  }
};

}  // namespace

bool SnippetOptions::Check(std::string* error) const {
  return OptionsCheck("SnippetOptions", error)
             .Require(frames_per_snippet >= 2,
                      "frames_per_snippet",
                      "frames_per_snippet >= 2",
                      frames_per_snippet)
             .Require(stride_frames >= 1, "stride_frames", "stride_frames >= 1", stride_frames)
             .Require(frame_rate_hz > 0, "frame_rate_hz", "frame_rate_hz > 0", frame_rate_hz)
             .Require(observation_tolerance_s >= 0,
                      "observation_tolerance_s",
                      "observation_tolerance_s >= 0",
                      observation_tolerance_s)
             .Require(frustum_max_distance_m > 0,
                      "frustum_max_distance_m",
                      "frustum_max_distance_m > 0",
                      frustum_max_distance_m)
             .Require(max_pose_gap_s > 0, "max_pose_gap_s", "max_pose_gap_s > 0", max_pose_gap_s)
             .ok() &&
         filter.Check(error);
}

void RegisterParameters(const std::string& prefix, SnippetOptions* o, ParameterSet* p) {
  p->Add(prefix + ".frames_per_snippet",
         &o->frames_per_snippet,
         "frames per snippet (paper: 20 = 2 s at 10 Hz)");
  p->Add(prefix + ".stride_frames", &o->stride_frames, "frames between snippet starts (paper: 10)");
  p->Add(prefix + ".frame_rate_hz",
         &o->frame_rate_hz,
         "snippet frame rate; other trajectory rates are resampled");
  p->Add(prefix + ".observation_tolerance_s",
         &o->observation_tolerance_s,
         "observations this close to the snippet window belong to it, s");
  p->Add(prefix + ".frustum_max_distance_m",
         &o->frustum_max_distance_m,
         "without observations: points seen within this distance, m");
  p->Add(prefix + ".max_pose_gap_s",
         &o->max_pose_gap_s,
         "trajectory rows further apart are refused as a corrupt timestamp, s");
  RegisterParameters(prefix + ".filter", &o->filter, p);
}

std::string ToString(SnippetPointSource source) {
  return source == SnippetPointSource::kObservations ? "observations" : "frustum";
}

Snippetizer::Snippetizer(const AriaScene& scene, const SnippetOptions& options)
    : scene_(scene), options_(options) {
  std::string error;
  if (!options.Check(&error)) throw ConfigError(error);
  if (!scene.recorded_snippets.empty() || scene.layout == "atek") {
    // ATEK shards hold their snippets (20 frames each, 1 s apart): nothing to cut or resample.
    if (options.filter.enabled())
      throw ConfigError(scene.directory +
                        ": snippets.filter.* apply to ASE and MPS points, not to recorded ATEK "
                        "snippets");
    num_snippets_ = static_cast<int>(scene.recorded_snippets.size());
    frame_rows_.resize(scene.trajectory.poses.size());
    std::iota(frame_rows_.begin(), frame_rows_.end(), size_t{0});
    return;
  }

  const std::vector<TrajectoryPose>& poses = scene.trajectory.poses;
  for (size_t i = 1; i < poses.size(); ++i) {
    const double gap_s =
        1e-6 * static_cast<double>(poses[i].timestamp_us - poses[i - 1].timestamp_us);
    if (gap_s > options.max_pose_gap_s) {
      // Pose i is line i + 2 of the file (after the header).
      throw ParseError(scene.trajectory.path,
                       static_cast<int64_t>(i) + 2,
                       "timestamp",
                       "jumps by " + std::to_string(gap_s) +
                           " s after the previous row (more than snippets.max_pose_gap_s = " +
                           std::to_string(options.max_pose_gap_s) + " s): a corrupt timestamp?");
    }
  }
  const double rate = scene.trajectory.median_rate_hz();
  // Aria trajectories run at 10 Hz (ASE) to 1 kHz (MPS); read as microseconds, nanosecond stamps
  // would look like a trajectory of 1 Hz or less and give silently different labels.
  if (poses.size() >= 2 && rate < kMinTrajectoryRateHz) {
    throw ParseError(scene.trajectory.path,
                     0,
                     "tracking_timestamp_us",
                     "rows are a median " + std::to_string(1.0 / rate) + " s apart (under " +
                         std::to_string(kMinTrajectoryRateHz) +
                         " Hz): timestamps must be microseconds (nanoseconds?)");
  }
  if (poses.size() >= 2 && std::abs(rate - options.frame_rate_hz) > 0.05 * options.frame_rate_hz) {
    resampled_ = true;
    const double period_us = 1e6 / options.frame_rate_hz;
    const int64_t first = poses.front().timestamp_us;
    size_t row = 0;
    for (int64_t k = 0;; ++k) {
      const double target = first + k * period_us;
      if (target > poses.back().timestamp_us) break;
      while (row + 1 < poses.size() && std::abs(poses[row + 1].timestamp_us - target) <=
                                           std::abs(poses[row].timestamp_us - target)) {
        ++row;
      }
      frame_rows_.push_back(row);
    }
  } else {
    frame_rows_.resize(poses.size());
    std::iota(frame_rows_.begin(), frame_rows_.end(), size_t{0});
  }
  const int frames = num_frames();
  num_snippets_ = frames >= options.frames_per_snippet
                      ? (frames - options.frames_per_snippet) / options.stride_frames + 1
                      : 0;

  std::unordered_map<uint64_t, int32_t> point_of_uid;
  point_of_uid.reserve(scene.points.size());
  for (size_t i = 0; i < scene.points.size(); ++i)
    point_of_uid.emplace(scene.points[i].uid, static_cast<int32_t>(i));
  point_of_row_.reserve(scene.observations.rows.size());
  for (const Observations::Row& row : scene.observations.rows) {
    const auto it = point_of_uid.find(row.uid);
    point_of_row_.push_back(it == point_of_uid.end() ? -1 : it->second);
    if (it == point_of_uid.end()) ++unmatched_observations_;
  }
  point_stage_ = FilterSemidensePoints(scene.points, options.filter, &point_filter_report_);
}

void Snippetizer::SelectByObservations(int64_t begin_us,
                                       int64_t end_us,
                                       std::vector<int32_t>* counts) const {
  const auto& rows = scene_.observations.rows;
  auto first = std::lower_bound(
      rows.begin(), rows.end(), begin_us, [](const Observations::Row& row, int64_t t) {
        return row.timestamp_us < t;
      });
  for (auto it = first; it != rows.end() && it->timestamp_us <= end_us; ++it) {
    const int32_t point = point_of_row_[static_cast<size_t>(it - rows.begin())];
    if (point >= 0) ++(*counts)[point];
  }
}

void Snippetizer::SelectByFrustum(const Snippet& snippet, std::vector<int32_t>* counts) const {
  const double max_distance2 = options_.frustum_max_distance_m * options_.frustum_max_distance_m;
  for (const geometry::Rigid3d& T_world_rig : snippet.T_world_rig) {
    for (const geometry::CameraCalibration& camera : scene_.cameras) {
      const geometry::Rigid3d T_camera_world = (T_world_rig * camera.T_device_camera).Inverse();
      for (size_t i = 0; i < scene_.points.size(); ++i) {
        const Eigen::Vector3d p_camera = T_camera_world * scene_.points[i].p_world;
        if (p_camera.squaredNorm() <= max_distance2 && camera.model.Project(p_camera))
          ++(*counts)[i];
      }
    }
  }
}

Snippet Snippetizer::Make(int index) const {
  if (index < 0 || index >= num_snippets_) {
    throw ConfigError("snippet index " + std::to_string(index) + " out of range: scene '" +
                      scene_.scene_id + "' has " + std::to_string(num_snippets_) + " snippets");
  }
  if (!scene_.recorded_snippets.empty()) {
    Snippet recorded = scene_.recorded_snippets[static_cast<size_t>(index)];
    recorded.T_rig_rgb = scene_.RgbCamera().T_device_camera;
    return recorded;
  }
  Snippet snippet;
  snippet.scene_id = scene_.scene_id;
  snippet.index = index;
  snippet.T_rig_rgb = scene_.RgbCamera().T_device_camera;
  const int first_frame = index * options_.stride_frames;
  for (int f = 0; f < options_.frames_per_snippet; ++f) {
    const TrajectoryPose& pose = scene_.trajectory.poses[frame_rows_[first_frame + f]];
    snippet.timestamps_us.push_back(pose.timestamp_us);
    snippet.T_world_rig.push_back(pose.T_world_device);
    if (f == 0 && pose.gravity_world) snippet.gravity_world = *pose.gravity_world;
  }

  std::vector<int32_t> counts(scene_.points.size(), 0);
  if (scene_.observations.empty()) {
    snippet.point_source = SnippetPointSource::kFrustum;
    SelectByFrustum(snippet, &counts);
  } else {
    const int64_t tolerance_us = std::llround(options_.observation_tolerance_s * 1e6);
    SelectByObservations(snippet.timestamps_us.front() - tolerance_us,
                         snippet.timestamps_us.back() + tolerance_us,
                         &counts);
  }

  std::vector<int32_t> selected;
  for (size_t i = 0; i < counts.size(); ++i) {
    if (counts[i] > 0 && point_stage_[i] == PointFilterStage::kKept)
      selected.push_back(static_cast<int32_t>(i));
  }
  snippet.point_filter = point_filter_report_;
  std::sort(selected.begin(), selected.end(), [&](int32_t a, int32_t b) {
    return scene_.points[a].uid < scene_.points[b].uid;
  });

  // Exact duplicates (same coordinates, different uids) are merged: counts add up, the
  // uncertainties are averaged (as the original's collapse with observation counts).
  std::unordered_map<Eigen::Vector3d, size_t, ExactPointHash, ExactPointEqual> slot_of;
  std::vector<int> merged;
  for (const int32_t i : selected) {
    const SemidensePoint& point = scene_.points[i];
    const auto [it, inserted] = slot_of.emplace(point.p_world, snippet.points_world.size());
    if (inserted) {
      snippet.point_uids.push_back(point.uid);
      snippet.points_world.push_back(point.p_world.cast<float>());
      snippet.inv_dist_std.push_back(point.inv_dist_std);
      snippet.dist_std.push_back(point.dist_std);
      snippet.num_observations.push_back(counts[i]);
      merged.push_back(1);
      snippet.occupancy_bounds.extend(point.p_world);
    } else {
      const size_t slot = it->second;
      const float n = static_cast<float>(++merged[slot]);
      snippet.inv_dist_std[slot] += (point.inv_dist_std - snippet.inv_dist_std[slot]) / n;
      snippet.dist_std[slot] += (point.dist_std - snippet.dist_std[slot]) / n;
      snippet.num_observations[slot] += counts[i];
    }
  }
  return snippet;
}

}  // namespace nbv::aria
