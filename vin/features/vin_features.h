// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "aria/snippetizer.h"
#include "geometry/camera_model.h"
#include "geometry/rigid3d.h"
#include "util/parameters.h"

namespace nbv::vin {

// Parameter-free inputs of the VIN v3 scorer (paper VII-B, E, F, G, H), computed once per snippet
// from its semi-dense points and poses and the candidates' poses, with the oracle's camera model.
// EVL cannot run here, so the scene field is a geometric voxel backbone with EVL's contract.
struct FeatureOptions {
  int grid_size = 48;          // V: voxels per side
  double half_extent_m = 2.0;  // the cube spans [-2, 2] x [0, 4] x [-2, 2] m in the voxel frame
  int semidense_grid = 12;     // G_sem: image grid of the projection statistics and grid CNN
  int max_points = 16384;      // P_max: semi-dense points projected (a deterministic stride subset)
  int pool_grid = 5;           // G_pool: coarse voxel grid of the voxel-projection statistics
  double carve_range_m = 6.0;  // free-space carving and view counts reach this far from a frame, m
  double view_half_angle_deg = 70.0;  // a frame sees a voxel within this angle of its forward axis
  int carve_frame_stride = 5;         // carve from every n-th frame of the snippet
  double max_observations = 40.0;     // n_obs normalisation (original cache statistics)
  double max_inv_dist_std = 0.011;    // inv_dist_std normalisation (p95 of the original cache)
  // When set, the scene field of each snippet is read from here (LoadExternalSceneField) instead of
  // computed: the way to plug in EVL features exported elsewhere.
  std::string external_field_dir;
  int num_threads = 2;  // results are identical for any count

  bool Check(std::string* error) const;
};

// Scene-field channels, in this order (6, as the paper's parameter count assumes).
enum SceneChannel {
  kOccupancyPrior = 0,    // occ_pr: occupied voxels dilated by one voxel (our choice, docs/vin.md)
  kOccupiedByPoints = 1,  // occ_input / V_surf: a P_t point lies in the voxel
  kCountsNorm = 2,  // eq. 30: log1p(counts) / log1p(max counts), counts = frames that see the voxel
  kUnknown = 3,     // eq. 31: 1 - counts_norm (in place of EVL's centerness)
  kFree = 4,        // eq. 32: observed (carved by a ray to a point) and not occupied
  kNewSurfacePrior = 5,  // eq. 31: unknown * occ_pr
  kNumSceneChannels = 6,
};

// Voxel frame: the last RGB camera pose (Snippet::last_T_world_rgb, EVL's anchor) after
// RotateYawCw90, levelled against `world_up` (UpFromGravity), with axes relabelled so that x is
// left, y forward and z down; the cube [-2,2] x [0,4] x [-2,2] lies ahead of where the wearer
// looks. (Anchored at the rig, SLAM-left, pose it would be turned about 38 deg to the side.)
geometry::Rigid3d VoxelFrame(const geometry::Rigid3d& T_world_last_rgb,
                             const Eigen::Vector3d& world_up);

// Voxel indices of a voxel-frame point in a cube of size^3 voxels spanning [-h, h] x [0, 2h] x
// [-h, h] (h = half_extent_m); false when outside it. SceneField::VoxelOf for raw channel arrays.
// Split in two so that code computing the continuous coordinates (p + h) / voxel several at a
// time (the free-space march) shares the rest.
inline bool VoxelIndicesOfCoordinates(
    double fx, double fy, double fz, int size, int* x, int* y, int* z) {
  if (!(fx >= 0 && fy >= 0 && fz >= 0 && fx < size && fy < size && fz < size)) return false;
  *x = static_cast<int>(fx);
  *y = static_cast<int>(fy);
  *z = static_cast<int>(fz);
  return true;
}
inline bool VoxelIndices(
    const Eigen::Vector3d& p_voxel, int size, double half_extent_m, int* x, int* y, int* z) {
  const double voxel = 2.0 * half_extent_m / size;
  return VoxelIndicesOfCoordinates((p_voxel.x() + half_extent_m) / voxel,
                                   p_voxel.y() / voxel,
                                   (p_voxel.z() + half_extent_m) / voxel,
                                   size,
                                   x,
                                   y,
                                   z);
}

struct SceneField {
  geometry::Rigid3d T_world_voxel;
  int size = 48;
  double half_extent_m = 2.0;
  std::vector<float> channels;  // [channel][z][y][x], kNumSceneChannels * size^3

  float at(int channel, int x, int y, int z) const {
    return channels[((static_cast<size_t>(channel) * size + z) * size + y) * size + x];
  }
  // Voxel indices of a voxel-frame point, false when outside the cube.
  bool VoxelOf(const Eigen::Vector3d& p_voxel, int* x, int* y, int* z) const;
  Eigen::Vector3d VoxelCentre(int x, int y, int z) const;  // in the voxel frame
  // The centres of the pool_grid^3 coarse cells of the cube in the voxel frame, z outermost, then
  // y, then x: the order of the network's pooled tokens, which the FiLM statistics and the token
  // positions must share.
  std::vector<Eigen::Vector3d> PooledCellCentres(int pool_grid) const;
  // Trilinear sample of a channel at a world point; 0 outside the cube.
  double Sample(int channel, const Eigen::Vector3d& p_world) const;
};

// Registers the user-facing feature options vin.external_field_dir and vin.num_threads (the others
// are fixed by the network and the store layout).
void RegisterParameters(FeatureOptions* options, ParameterSet* parameters);

SceneField ComputeSceneField(const aria::Snippet& snippet, const FeatureOptions& options);

// An externally computed scene field (docs/vin.md, "External scene fields"): in
// `dir`/<scene_id>/ the files <index as %06d>_field.npy, float32 [6, V, V, V] in SceneChannel order
// and [channel][z][y][x] layout, and <index>_field.json, {"T_world_voxel": 12 numbers (3 x 4
// row-major, voxel frame as VoxelFrame's: cube [-h, h] x [0, 2h] x [-h, h]), "half_extent_m": h}.
// h must equal `expected_half_extent_m` (2 m, EVL's 4 m cube, on which the network is trained).
// Throws ParseError naming the file and field for anything that breaks the contract.
SceneField LoadExternalSceneField(const std::string& dir,
                                  const std::string& scene_id,
                                  int snippet_index,
                                  double expected_half_extent_m);

// Per-candidate projection statistics (eq. 37): coverage and empty fraction of the G_sem x G_sem
// grid, (reliability-weighted) visibility fraction (eq. 39), depth mean and std over valid points.
struct ProjectionStats {
  double coverage = 0, empty_fraction = 1, visibility = 0, depth_mean = 0, depth_std = 0;
  // The statistics in this order, the order of SnippetFeatures::semidense_stats / voxel_stats rows,
  // the stored vin_semidense_stats / vin_voxel_stats and the network's inputs.
  enum Index : int {
    kCoverage = 0,
    kEmptyFraction = 1,
    kVisibility = 2,
    kDepthMean = 3,
    kDepthStd = 4,
    kCount = 5
  };
  std::array<float, kCount> ToArray() const;
};

// Projects points (world) into a candidate (T_world_cam, RDF) with the camera model; a point is
// valid when finite, in front (z > 0) and inside [0, W) x [0, H) (eq. 38). `weights` may be empty
// (uniform). `grid` (optional) receives the 3 x G x G occupancy / depth mean / depth std grid of
// the valid points (unweighted, as the original's grid CNN input). `may_be_valid` (optional, one
// flag per point) lets a caller that knows points cannot be valid skip their projection (they
// still count in the visibility's denominator): the result is the same as without it.
ProjectionStats ProjectPoints(const std::vector<Eigen::Vector3f>& points,
                              const std::vector<float>& weights,
                              const geometry::CameraModel& camera,
                              const geometry::Rigid3d& T_world_cam,
                              int grid_size,
                              std::vector<float>* grid,
                              const std::vector<uint8_t>* may_be_valid = nullptr);

// Reliability weight of a semi-dense point: normalised observation count times (1 - normalised
// inverse-distance uncertainty), both clamped to [0, 1]. (The original multiplies by the normalised
// uncertainty itself, which favours the least reliable points; see docs/vin.md.)
float ReliabilityWeight(int num_observations, float inv_dist_std, const FeatureOptions& options);

// Everything the VIN needs per snippet besides the network: the scene field and, per candidate,
// the semi-dense projection statistics and grid, the voxel evidence at the centre (v_q) and the
// statistics of the pooled voxel centres' projection (FiLM input).
struct SnippetFeatures {
  SceneField field;
  std::vector<std::array<float, 5>> semidense_stats;  // per candidate
  std::vector<float> semidense_grids;                 // per candidate 3 x G x G
  std::vector<float>
      voxel_evidence;  // per candidate: counts_norm at the centre (v_q; stored as vin_voxel_valid)
  std::vector<std::array<float, 5>> voxel_stats;  // per candidate
};

SnippetFeatures ComputeSnippetFeatures(const aria::Snippet& snippet,
                                       const std::vector<geometry::Rigid3d>& T_world_cams,
                                       const geometry::CameraModel& camera,
                                       const FeatureOptions& options);

}  // namespace nbv::vin
