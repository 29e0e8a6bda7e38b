// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "aria/point_filter.h"
#include "geometry/rigid3d.h"

namespace nbv::aria {

// How a snippet's points were selected.
enum class SnippetPointSource { kObservations, kFrustum };
std::string ToString(SnippetPointSource source);

// A 2 s window of a scene (paper IV-B) with its semi-dense point set P_t.
struct Snippet {
  std::string scene_id;
  int index = 0;
  std::vector<int64_t> timestamps_us;          // one per frame
  std::vector<geometry::Rigid3d> T_world_rig;  // one per frame; rig = Aria device frame
  Eigen::Vector3d gravity_world{0.0, 0.0, -9.81};
  // The RGB camera in the rig frame (the scene's RgbCamera().T_device_camera): the VIN's voxel
  // grid is anchored at the last RGB pose, as EVL's (paper section III).
  geometry::Rigid3d T_rig_rgb;

  // P_t: the points observed in the snippet's frames, exact duplicates merged, ordered by uid.
  std::vector<uint64_t> point_uids;
  std::vector<Eigen::Vector3f> points_world;
  std::vector<float> inv_dist_std;
  std::vector<float> dist_std;
  std::vector<int32_t> num_observations;  // observations (or camera-frame sightings) in the snippet
  SnippetPointSource point_source = SnippetPointSource::kObservations;

  // AABB of P_t, the occupancy bounds used for pruning and cropping (as the original's effective
  // behaviour: the snippet's own point bounds, no margin). Empty when P_t is empty.
  Eigen::AlignedBox3d occupancy_bounds;

  // What the point filters removed from the whole scene before P_t was selected (the same for
  // every snippet of a scene; all zero with the filters off).
  PointFilterReport point_filter;

  // A closed-loop episode's state (docs/closed_loop.md): the reconstruction after step
  // episode_step >= 1 of the episode that started at snippet episode_start, with index
  // EpisodeSnippetIndex(episode_start, episode_step). 0 for a snippet of the recording.
  int episode_step = 0;
  int episode_start = 0;

  // geometry::ContentSha256 of the scene's GT mesh, as the source that read the scene computed it
  // ("" when unknown or meshless): two scenes that share an id are told apart by it at every join.
  std::string mesh_sha256;

  const geometry::Rigid3d& last_T_world_rig() const { return T_world_rig.back(); }
  geometry::Rigid3d last_T_world_rgb() const { return T_world_rig.back() * T_rig_rgb; }
  size_t num_points() const { return points_world.size(); }
};

// Index of an episode state snippet: step * kEpisodeIndexStride + start, apart from every snippet
// of a recording (fewer than kEpisodeIndexStride: 27 hours at 10 Hz) and from each other.
inline constexpr int kEpisodeIndexStride = 1000000;
inline constexpr int kMaxEpisodeSteps = 2000;  // keeps the indices inside an int
inline int EpisodeSnippetIndex(int start, int step) { return step * kEpisodeIndexStride + start; }

}  // namespace nbv::aria
