// SPDX-License-Identifier: Apache-2.0
#include "planner/capture.h"

#include <cmath>

#include "util/check.h"
#include "util/options_check.h"
#include "util/random.h"

namespace nbv::planner {
namespace {

// Whether the valid pixel (u, v) lies on an image edge (CaptureOptions).
bool IsEdgePixel(const std::vector<float>& depth,
                 int width,
                 int height,
                 int u,
                 int v,
                 const CaptureOptions& options) {
  const double z = depth[static_cast<size_t>(v) * width + u];
  const int du[4] = {-1, 1, 0, 0}, dv[4] = {0, 0, -1, 1};
  double inverse_sum = 0.0;
  int inside = 0;
  for (int n = 0; n < 4; ++n) {
    const int nu = u + du[n], nv = v + dv[n];
    if (nu < 0 || nv < 0 || nu >= width || nv >= height) continue;
    const double zn = depth[static_cast<size_t>(nv) * width + nu];
    if (zn <= 0.0) return true;
    if (std::abs(zn - z) > options.discontinuity_ratio * z) return true;
    inverse_sum += 1.0 / zn;
    ++inside;
  }
  if (inside < 4) return false;  // the image border is no edge of the scene
  return std::abs(inverse_sum - 4.0 / z) > options.curvature_ratio / z;
}

}  // namespace

const EnumNames<CaptureMode>& CaptureModeNames() {
  static const EnumNames<CaptureMode> kNames(
      "capture mode", {{CaptureMode::kDense, "dense"}, {CaptureMode::kSemidense, "semidense"}});
  return kNames;
}

bool CaptureOptions::Check(std::string* error) const {
  return OptionsCheck("CaptureOptions", error)
      .Require(discontinuity_ratio > 0,
               "discontinuity_ratio",
               "discontinuity_ratio > 0",
               discontinuity_ratio)
      .Require(curvature_ratio > 0, "curvature_ratio", "curvature_ratio > 0", curvature_ratio)
      .Require(random_share >= 0 && random_share <= 1,
               "random_share",
               "0 <= random_share <= 1",
               random_share)
      .ok();
}

void RegisterParameters(CaptureOptions* options, ParameterSet* parameters) {
  parameters->AddEnum("planner.capture.mode",
                      &options->mode,
                      CaptureModeNames(),
                      "What a capture adds: dense (every valid pixel) or semidense (edges first, "
                      "then a sparse random share)");
  parameters->Add(
      "planner.capture.discontinuity_ratio",
      &options->discontinuity_ratio,
      "semidense: a depth jump to a neighbour above this share of the depth is an edge");
  parameters->Add("planner.capture.curvature_ratio",
                  &options->curvature_ratio,
                  "semidense: an inverse-depth Laplacian above this share of the inverse depth "
                  "is a crease");
  parameters->Add("planner.capture.random_share",
                  &options->random_share,
                  "semidense: share of the non-edge valid pixels kept at random");
}

CapturedPoints CapturePoints(const oracle::CandidateRender& render,
                             int width,
                             int height,
                             int stride,
                             const CaptureOptions& options,
                             uint64_t seed) {
  NBV_CHECK(render.depth_m.size() == static_cast<size_t>(width) * height)
      << "depth map of " << render.depth_m.size() << " pixels for a " << width << " x " << height
      << " camera";
  NBV_CHECK(render.point_faces.size() == render.points_world.size()) << "faces must match points";
  CapturedPoints captured;
  if (options.mode == CaptureMode::kDense) {
    captured.points_world = render.points_world;
    captured.faces = render.point_faces;
    return captured;
  }
  Rng rng(seed);
  size_t point = 0;
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      if (render.depth_m[static_cast<size_t>(v) * width + u] <= 0.0f) continue;
      if (u % stride != 0 || v % stride != 0) continue;
      NBV_CHECK(point < render.points_world.size()) << "render has fewer points than valid pixels";
      // One draw per point, edge or not, so that a pixel's draw does not depend on its neighbours.
      const bool drawn = rng.Bernoulli(options.random_share);
      if (drawn || IsEdgePixel(render.depth_m, width, height, u, v, options)) {
        captured.points_world.push_back(render.points_world[point]);
        captured.faces.push_back(render.point_faces[point]);
      }
      ++point;
    }
  }
  NBV_CHECK(point == render.points_world.size()) << "render has more points than valid pixels";
  return captured;
}

}  // namespace nbv::planner
