// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "oracle/depth_renderer.h"
#include "util/enum_names.h"
#include "util/parameters.h"

namespace nbv::planner {

// What the simulated sensor adds to the reconstruction when the rig takes a view.
enum class CaptureMode {
  kDense,      // every valid pixel (with the render stride), the points the oracle's RRI assumes
  kSemidense,  // a SLAM-like subset: image edges first, then a sparse random share
};
const EnumNames<CaptureMode>& CaptureModeNames();

struct CaptureOptions {
  CaptureMode mode = CaptureMode::kDense;
  // kSemidense keeps every edge pixel: one whose 4-neighbour has no depth (a silhouette against
  // empty space), or whose depth differs from a neighbour's by more than discontinuity_ratio of its
  // own (an occlusion edge), or whose inverse-depth Laplacian exceeds curvature_ratio of its
  // inverse depth (a crease; inverse depth is affine on a plane, so flat surfaces never pass).
  double discontinuity_ratio = 0.05;
  double curvature_ratio = 0.02;
  // ... and this share of the other valid pixels, drawn uniformly (textured flat surfaces).
  double random_share = 0.02;

  bool Check(std::string* error) const;
};
void RegisterParameters(CaptureOptions* options, ParameterSet* parameters);  // planner.capture.*

// The points a capture adds, with the mesh face each lies on (the scorer's hint).
struct CapturedPoints {
  std::vector<Eigen::Vector3f> points_world;
  std::vector<uint32_t> faces;
  size_t size() const { return points_world.size(); }
};

// Selects the captured points from a candidate's render (width x height depth map, points in the
// renderer's order: valid pixels row-major, every `stride`-th in each direction). Deterministic
// for a seed; kDense returns the render's points unchanged.
CapturedPoints CapturePoints(const oracle::CandidateRender& render,
                             int width,
                             int height,
                             int stride,
                             const CaptureOptions& options,
                             uint64_t seed);

}  // namespace nbv::planner
