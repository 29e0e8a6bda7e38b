// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "aria/point_filter.h"
#include "aria/scene.h"
#include "aria/snippet.h"
#include "geometry/rigid3d.h"
#include "util/parameters.h"

namespace nbv::aria {

struct SnippetOptions {
  // Frames per snippet (paper IV-B: 20 frames = 2 s at 10 Hz).
  int frames_per_snippet = 20;
  // Frames between the starts of consecutive snippets (paper: 10 = 1 s).
  int stride_frames = 10;
  // Frame rate of snippets in Hz. Trajectories at another rate (MPS: 1 kHz) are resampled by
  // nearest timestamp.
  double frame_rate_hz = 10.0;
  // Observations within this many seconds of a snippet's first/last frame belong to it; half a
  // frame period, so that every observation falls into the snippet windows that cover it.
  double observation_tolerance_s = 0.05;
  // Without an observations file: a point belongs to a snippet if some snippet camera sees it
  // within this distance (m), ignoring occlusion.
  double frustum_max_distance_m = 5.0;
  // Consecutive trajectory rows further apart than this (s) are refused as a corrupt timestamp:
  // resampling would otherwise make a frame for every period of the gap (a 1e11 us jump: 1e6
  // frames of one pose). Real ASE and MPS trajectories have no gaps of seconds.
  double max_pose_gap_s = 10.0;
  // Filters of the scene's semi-dense points before any snippet is cut (off by default, as the
  // paper; for real MPS points).
  PointFilterOptions filter;

  // Returns false and describes the violated rule, e.g. "SnippetOptions::stride_frames = 0;
  // violated: stride_frames >= 1".
  bool Check(std::string* error) const;
};

// Trajectories sampled more sparsely than this are refused: their timestamps are not microseconds.
inline constexpr double kMinTrajectoryRateHz = 2.0;

// Registers every SnippetOptions field under `prefix` ("snippets.frames_per_snippet", ...).
void RegisterParameters(const std::string& prefix,
                        SnippetOptions* options,
                        ParameterSet* parameters);

// Cuts a scene into snippets. Holds references: the scene must outlive it. Construction does the
// per-scene work once (resampling, observation and uid indices); Make() is const and may be
// called from several threads.
class Snippetizer {
 public:
  // Throws ConfigError if options.Check fails.
  Snippetizer(const AriaScene& scene, const SnippetOptions& options);

  // Number of whole snippets (0 when the scene is shorter than one snippet).
  int num_snippets() const { return num_snippets_; }
  // Trajectory frames after resampling to frame_rate_hz.
  int num_frames() const { return static_cast<int>(frame_rows_.size()); }
  bool resampled() const { return resampled_; }
  // Observations whose uid is not in the points file (they are skipped).
  int64_t unmatched_observations() const { return unmatched_observations_; }
  // What options.filter removed from the scene's points (all zero with the filters off).
  const PointFilterReport& point_filter_report() const { return point_filter_report_; }

  // Snippet `index` in [0, num_snippets()). Throws ConfigError otherwise.
  Snippet Make(int index) const;

 private:
  void SelectByObservations(int64_t begin_us, int64_t end_us, std::vector<int32_t>* counts) const;
  void SelectByFrustum(const Snippet& snippet, std::vector<int32_t>* counts) const;

  const AriaScene& scene_;
  SnippetOptions options_;
  std::vector<size_t> frame_rows_;     // trajectory row of each resampled frame
  std::vector<int32_t> point_of_row_;  // observation row -> point index (-1: unknown uid)
  int num_snippets_ = 0;
  bool resampled_ = false;
  int64_t unmatched_observations_ = 0;
  std::vector<PointFilterStage>
      point_stage_;  // per scene point: kKept or the filter that removed it
  PointFilterReport point_filter_report_;
};

}  // namespace nbv::aria
