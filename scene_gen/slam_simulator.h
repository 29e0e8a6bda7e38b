// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "aria/semidense.h"
#include "geometry/camera_model.h"
#include "geometry/mesh_raycaster.h"
#include "scene_gen/mesh_builder.h"
#include "scene_gen/walk_planner.h"

namespace nbv::scene_gen {

struct SlamOptions {
  // Candidate feature points per m^2 of surface, by material (before the texture test). Walls
  // are plain paint, furniture and clutter richly textured, as in real homes.
  double wall_density_per_m2 = 40.0;
  double floor_density_per_m2 = 120.0;
  double ceiling_density_per_m2 = 15.0;
  double furniture_density_per_m2 = 500.0;
  double clutter_density_per_m2 = 1200.0;
  // Spacing of candidate points along geometric creases (box edges, rims), m.
  double edge_spacing_m = 0.02;
  // Candidate points per m^2 on curved surfaces (cylinders, cones, spheres), tracked only from
  // where they lie on the surface's outline: within this angle of grazing (deg).
  double contour_density_per_m2 = 800.0;
  double contour_band_deg = 10.0;
  // A camera observes a point within this range (m) ...
  double max_range_m = 6.0;
  // ... seen at most this far from the surface normal (grazing views do not track), deg ...
  double max_incidence_deg = 78.0;
  // ... and, of the points it could see, tracks each with this probability, ...
  double detection_probability = 0.8;
  // ... keeping at most this many per image (a stable preference, so tracks persist) ...
  int max_observations_per_image = 1000;
  // ... for a track length drawn per point with this mean (frames).
  double mean_track_length = 5.5;
  // A point is emitted once it has this many observations from positions this far apart.
  int min_observations = 3;
  double min_baseline_m = 0.05;
  // Noise of a tracked bearing (rad). A point's inverse-depth uncertainty is that of least-squares
  // triangulation from its track, inv_dist_std = bearing_std / sqrt(sum of squared camera offsets
  // across the mean ray), dist_std = inv_dist_std * d^2; its position is perturbed by them.
  double bearing_std_rad = 0.00025;
  // Points less certain than this are not reported (m^-1): the largest inv_dist_std of ASE's
  // semi-dense points (shared/reference/original_implementation.md).
  double max_inv_dist_std = 0.03;
  // Observation pixel noise (px) on top of the exact projection of the stored point.
  double pixel_noise_px = 0.15;
  int num_threads = 2;

  bool Check(std::string* error) const;
};

struct SlamResult {
  std::vector<aria::SemidensePoint> points;  // sorted by uid
  aria::Observations observations;           // sorted by (timestamp, uid, camera)
  int64_t candidate_features = 0;
};

// Simulates the semi-dense SLAM points and their observations that MPS would produce for this
// walk: candidate features where a tracker would lock on (texture, creases, the outlines of curved
// surfaces), seen by the SLAM cameras when in view, in range, unoccluded (Embree) and not grazing
// (outlines: only near grazing), with the uncertainty of triangulating each track. Output is
// identical for any num_threads.
// A device pose of the walk (Aria device frame = camera-slam-left) at a frame time.
struct DeviceFrame {
  int64_t timestamp_us = 0;
  geometry::Rigid3d T_world_device;
};

SlamResult SimulateSlam(const MeshBuilder& geometry,
                        const geometry::MeshRaycaster& raycaster,
                        const std::vector<DeviceFrame>& frames,
                        const std::vector<geometry::CameraCalibration>& cameras,
                        const SlamOptions& options,
                        uint64_t seed);

}  // namespace nbv::scene_gen
