// SPDX-License-Identifier: Apache-2.0
#include "oracle/depth_renderer.h"

#include <catch2/catch.hpp>

#include "aria/calibration.h"
#include "oracle/candidate_generator.h"
#include "util/random.h"

namespace nbv::oracle {
namespace {

// The inside of a 6 x 6 x 3 m box room with a pillar.
geometry::TriangleMesh Room() {
  geometry::TriangleMesh mesh;
  auto box = [&](Eigen::Vector3f lo, Eigen::Vector3f hi) {
    const uint32_t first = static_cast<uint32_t>(mesh.vertices.size());
    for (int corner = 0; corner < 8; ++corner) {
      mesh.vertices.emplace_back(
          corner & 1 ? hi.x() : lo.x(), corner & 2 ? hi.y() : lo.y(), corner & 4 ? hi.z() : lo.z());
    }
    const uint32_t quads[6][4] = {
        {0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
    for (const auto& q : quads) {
      mesh.faces.push_back({first + q[0], first + q[1], first + q[2]});
      mesh.faces.push_back({first + q[0], first + q[2], first + q[3]});
    }
  };
  box({-3, -3, 0}, {3, 3, 3});
  box({1, 1, 0}, {1.5f, 1.5f, 3});
  return mesh;
}

std::vector<geometry::Rigid3d> RandomCameras(int count) {
  Rng rng(2);
  std::vector<geometry::Rigid3d> poses;
  for (int i = 0; i < count; ++i) {
    const Eigen::Quaterniond q(rng.Normal(), rng.Normal(), rng.Normal(), rng.Normal());
    poses.emplace_back(
        q, Eigen::Vector3d(rng.Uniform(-2, 0.5), rng.Uniform(-2, 0.5), rng.Uniform(0.5, 2.5)));
  }
  return poses;
}

TEST_CASE("Candidate camera: the original's 120 x 120 pinhole from the ASE RGB calibration",
          "[oracle]") {
  const geometry::CameraModel camera = CandidateCamera(aria::AseRgbCalibration(), RenderOptions{});
  CHECK(camera.type() == geometry::CameraModelType::kPinhole);
  CHECK(camera.width() == 120);
  CHECK(camera.height() == 120);
  CHECK(camera.fx() == Approx(50.73).margin(0.01));
  CHECK(camera.cx() == Approx(60.55).margin(0.01));
  CHECK(camera.cy() == Approx(59.11).margin(0.01));
  RenderOptions fisheye;
  fisheye.camera_model = CandidateCameraModel::kFisheye624;
  CHECK(CandidateCamera(aria::AseRgbCalibration(), fisheye).type() ==
        geometry::CameraModelType::kFisheye624);
}

TEST_CASE("Depth rendering: backprojected points lie on the mesh and reproject to their pixels",
          "[oracle]") {
  const geometry::TriangleMesh mesh = Room();
  const geometry::MeshRaycaster raycaster(mesh);
  for (const CandidateCameraModel model :
       {CandidateCameraModel::kPinhole, CandidateCameraModel::kFisheye624}) {
    RenderOptions options;
    options.camera_model = model;
    const geometry::CameraModel camera = CandidateCamera(aria::AseRgbCalibration(), options);
    const std::vector<geometry::Rigid3d> poses = RandomCameras(6);
    const std::vector<CandidateRender> renders =
        RenderCandidates(raycaster, camera, poses, options, 2);
    for (size_t c = 0; c < poses.size(); ++c) {
      const CandidateRender& render = renders[c];
      CHECK(render.hit_ratio() == 1.0);  // closed room: every ray hits
      REQUIRE(render.points_world.size() == static_cast<size_t>(render.valid_pixels));
      const geometry::Rigid3d T_cam_world = poses[c].Inverse();
      size_t i = 0;
      for (int v = 0; v < camera.height(); ++v) {
        for (int u = 0; u < camera.width(); ++u) {
          const float depth = render.depth_m[v * camera.width() + u];
          if (depth == 0.0f) continue;
          const Eigen::Vector3d p = render.points_world[i].cast<double>();
          CHECK(raycaster.Distance(p) < 1e-5);
          const Eigen::Vector3d p_cam = T_cam_world * p;
          CHECK(std::abs(p_cam.z() - depth) < 1e-4);
          const auto uv = camera.Project(p_cam);
          REQUIRE(uv.has_value());
          CHECK((*uv - Eigen::Vector2d(u, v)).norm() < 1e-3);
          ++i;
        }
      }
    }
    // Thread count does not change a bit.
    const std::vector<CandidateRender> single =
        RenderCandidates(raycaster, camera, poses, options, 1);
    for (size_t c = 0; c < poses.size(); ++c) {
      CHECK(single[c].depth_m == renders[c].depth_m);
      CHECK(single[c].points_world == renders[c].points_world);
    }
  }
}

TEST_CASE("Depth rendering: z-far clips and back faces can be culled", "[oracle]") {
  const geometry::TriangleMesh mesh = Room();
  const geometry::MeshRaycaster raycaster(mesh);
  RenderOptions options;
  options.z_far_m = 0.5;
  const geometry::CameraModel camera = CandidateCamera(aria::AseRgbCalibration(), options);
  const std::vector<geometry::Rigid3d> poses = {
      geometry::Rigid3d()};  // at the origin, looking along +z (ceiling 3 m)
  CHECK(RenderCandidates(raycaster, camera, poses, options, 1)[0].valid_pixels == 0);
  // The room's faces are wound to face inwards. From inside, every first hit is a front face and
  // culling changes nothing; from below the floor, culling sees through it to the ceiling.
  options = RenderOptions{};
  options.cull_backfaces = true;
  const geometry::Rigid3d inside(Eigen::Quaterniond::Identity(), Eigen::Vector3d(-2, -2, 1));
  CHECK(RenderCandidates(raycaster, camera, {inside}, options, 1)[0].depth_m ==
        RenderCandidates(raycaster, camera, {inside}, RenderOptions{}, 1)[0].depth_m);
  const geometry::Rigid3d below(Eigen::Quaterniond::Identity(), Eigen::Vector3d(-2, -2, -2));
  const CandidateRender culled = RenderCandidates(raycaster, camera, {below}, options, 1)[0];
  const CandidateRender plain = RenderCandidates(raycaster, camera, {below}, RenderOptions{}, 1)[0];
  const size_t centre = 60 * camera.width() + 60;
  CHECK(plain.depth_m[centre] == Approx(2.0f));
  CHECK(culled.depth_m[centre] == Approx(5.0f));
}

}  // namespace
}  // namespace nbv::oracle
