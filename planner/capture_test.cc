// SPDX-License-Identifier: Apache-2.0
#include "planner/capture.h"

#include <catch2/catch.hpp>

namespace nbv::planner {
namespace {

// A synthetic render: a wall at depth `far` with a box at `near` over [x0, x1) x [y0, y1).
oracle::CandidateRender BoxOnWall(int width, int height, float far, float near) {
  oracle::CandidateRender render;
  render.depth_m.assign(width * height, far);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      if (u >= 8 && u < 16 && v >= 8 && v < 16) render.depth_m[v * width + u] = near;
      if (u >= 28) render.depth_m[v * width + u] = 0.0f;  // nothing hit: empty space
      if (render.depth_m[v * width + u] <= 0) continue;
      render.points_world.emplace_back(u, v, render.depth_m[v * width + u]);
      render.point_faces.push_back(static_cast<uint32_t>(u + v));
    }
  }
  render.valid_pixels = static_cast<int>(render.points_world.size());
  render.camera_pixels = width * height;
  return render;
}

TEST_CASE("Capture: dense keeps every rendered point", "[planner]") {
  const oracle::CandidateRender render = BoxOnWall(32, 24, 3.0f, 1.5f);
  const CapturedPoints captured = CapturePoints(render, 32, 24, 1, CaptureOptions{}, 1);
  CHECK(captured.points_world == render.points_world);
  CHECK(captured.faces == render.point_faces);
}

TEST_CASE("Capture: semidense keeps occlusion and silhouette edges, a random share elsewhere",
          "[planner]") {
  const oracle::CandidateRender render = BoxOnWall(32, 24, 3.0f, 1.5f);
  CaptureOptions options;
  options.mode = CaptureMode::kSemidense;
  options.random_share = 0.0;
  const CapturedPoints edges = CapturePoints(render, 32, 24, 1, options, 1);
  // The box outline on both sides of the jump (8 x 8 box: 28 inside, 32 outside) and the column
  // beside the empty space (24 rows); flat wall and box faces are not edges.
  CHECK(edges.size() == 28 + 32 + 24);
  for (const Eigen::Vector3f& p : edges.points_world) {
    const int u = static_cast<int>(p.x()), v = static_cast<int>(p.y());
    const bool box_outline =
        u >= 7 && u <= 16 && v >= 7 && v <= 16 && !(u >= 9 && u < 15 && v >= 9 && v < 15);
    CHECK((box_outline || u == 27));
  }
  options.random_share = 0.2;
  const CapturedPoints some = CapturePoints(render, 32, 24, 1, options, 1);
  CHECK(some.size() > edges.size());
  CHECK(some.size() < render.points_world.size() / 2);
  CHECK(CapturePoints(render, 32, 24, 1, options, 1).points_world == some.points_world);
  CHECK(CapturePoints(render, 32, 24, 1, options, 2).points_world != some.points_world);
  options.random_share = 1.0;
  CHECK(CapturePoints(render, 32, 24, 1, options, 1).size() == render.points_world.size());
}

TEST_CASE("Capture: a crease is an edge, a tilted plane is not", "[planner]") {
  // Inverse depth affine in u on the left half (a tilted plane), constant on the right: a crease.
  const int width = 20, height = 6;
  oracle::CandidateRender render;
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const double inverse = u < 10 ? 0.2 + 0.005 * u : 0.25;
      render.depth_m.push_back(static_cast<float>(1.0 / inverse));
      render.points_world.emplace_back(u, v, 0);
      render.point_faces.push_back(0);
    }
  }
  CaptureOptions options;
  options.mode = CaptureMode::kSemidense;
  options.random_share = 0.0;
  options.curvature_ratio = 0.01;
  const CapturedPoints captured = CapturePoints(render, width, height, 1, options, 1);
  REQUIRE(captured.size() == height - 2);  // the crease column, away from the image border
  for (const Eigen::Vector3f& p : captured.points_world) CHECK(p.x() == 10.0f);
}

TEST_CASE("Capture: bad options are refused", "[planner]") {
  CaptureOptions options;
  std::string error;
  options.random_share = 1.5;
  CHECK_FALSE(options.Check(&error));
  CHECK_THAT(error, Catch::Contains("random_share"));
}

}  // namespace
}  // namespace nbv::planner
