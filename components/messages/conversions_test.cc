// SPDX-License-Identifier: Apache-2.0
// IDL <-> library conversions round-trip bit for bit (no DDS involved: the C structs only).
#include "components/messages/conversions.h"

#include <catch2/catch.hpp>

#include "aria/calibration.h"
#include "oracle/labels_json.h"
#include "tests/support/fake_sample.h"
#include "util/errors.h"

namespace nbv::components {
namespace {

TEST_CASE("Conversions: snippets round-trip exactly", "[components]") {
  testing::FakeLabeledSnippet fake = testing::MakeFakeLabeledSnippet("scene", 3);
  fake.snippet.point_filter = {100, 1, 2, 3, 4, 5};
  const auto message = ToMessage(fake.snippet);
  const aria::Snippet back = FromMessage(message->msg);
  CHECK(back.scene_id == "scene");
  CHECK(back.index == 3);
  CHECK(back.timestamps_us == fake.snippet.timestamps_us);
  REQUIRE(back.T_world_rig.size() == fake.snippet.T_world_rig.size());
  for (size_t f = 0; f < back.T_world_rig.size(); ++f) {
    CHECK(back.T_world_rig[f].rotation.coeffs() == fake.snippet.T_world_rig[f].rotation.coeffs());
    CHECK(back.T_world_rig[f].translation == fake.snippet.T_world_rig[f].translation);
  }
  CHECK(back.points_world == fake.snippet.points_world);
  CHECK(back.inv_dist_std == fake.snippet.inv_dist_std);
  CHECK(back.num_observations == fake.snippet.num_observations);
  CHECK(back.occupancy_bounds.min() == fake.snippet.occupancy_bounds.min());
  CHECK(back.point_filter == fake.snippet.point_filter);
}

TEST_CASE("Conversions: candidates and labels rebuild the same labels line", "[components]") {
  const testing::FakeLabeledSnippet fake = testing::MakeFakeLabeledSnippet("scene", 4);
  const auto candidates = ToMessage("scene", 4, fake.labels.candidate_set, "sig");
  const auto labels = ToMessage(fake.labels, fake.camera);
  oracle::SnippetLabels back = FromMessage(labels->msg);
  AttachCandidates(FromMessage(candidates->msg), &back);
  const geometry::CameraModel camera = CameraFromMessage(labels->msg.camera);
  CHECK(oracle::SnippetLabelsJsonLine(back, fake.snippet, camera) ==
        oracle::SnippetLabelsJsonLine(fake.labels, fake.snippet, fake.camera));
  oracle::CandidateSet short_set = FromMessage(candidates->msg);
  short_set.kept.pop_back();
  CHECK_THROWS_AS(AttachCandidates(short_set, &back), ConfigError);
}

TEST_CASE("Conversions: received messages whose parts disagree are refused, not indexed",
          "[components]") {
  const testing::FakeLabeledSnippet fake = testing::MakeFakeLabeledSnippet("scene", 5);
  auto snippet = ToMessage(fake.snippet);
  --snippet->msg.inv_dist_std._length;
  CHECK_THROWS_WITH(FromMessage(snippet->msg),
                    Catch::Contains("snippet scene/5") && Catch::Contains("per-point fields"));
  snippet = ToMessage(fake.snippet);
  snippet->msg.t_world_rig._length -= kPoseSize;
  CHECK_THROWS_WITH(FromMessage(snippet->msg), Catch::Contains("poses and timestamps"));
  snippet = ToMessage(fake.snippet);
  std::fill(snippet->msg.t_world_rig._buffer, snippet->msg.t_world_rig._buffer + 4, 0.0);
  CHECK_THROWS_WITH(FromMessage(snippet->msg), Catch::Contains("unit quaternion"));
  snippet = ToMessage(fake.snippet);
  snippet->msg.point_filter.input = 10;
  snippet->msg.point_filter.removed_radius = 11;
  CHECK_THROWS_WITH(FromMessage(snippet->msg), Catch::Contains("point filter counts"));
  // Found by fuzz/message_fuzzer.cc: counts at the int64 limits overflowed the check itself.
  snippet->msg.point_filter.input = INT64_MAX;
  snippet->msg.point_filter.removed_radius = INT64_MAX;
  snippet->msg.point_filter.removed_voxel = INT64_MAX;
  CHECK_THROWS_WITH(FromMessage(snippet->msg), Catch::Contains("point filter counts"));

  auto candidates = ToMessage("scene", 5, fake.labels.candidate_set, "sig");
  candidates->msg.shell_t_world_cam._length -= kPoseSize;
  CHECK_THROWS_WITH(FromMessage(candidates->msg), Catch::Contains("7 per draw"));
  candidates = ToMessage("scene", 5, fake.labels.candidate_set, "sig");
  REQUIRE(candidates->msg.kept._length > 0);
  candidates->msg.kept._buffer[0] = 1 << 20;
  CHECK_THROWS_WITH(FromMessage(candidates->msg), Catch::Contains("kept index outside"));
  candidates = ToMessage("scene", 5, fake.labels.candidate_set, "sig");
  candidates->msg.shell_rejection._buffer[0] = 7;
  CHECK_THROWS_WITH(FromMessage(candidates->msg), Catch::Contains("names no reason"));

  auto labels = ToMessage(fake.labels, fake.camera);
  --labels->msg.hit_ratio._length;
  CHECK_THROWS_WITH(FromMessage(labels->msg), Catch::Contains("per-candidate fields"));
  labels = ToMessage(fake.labels, fake.camera);
  --labels->msg.camera.params._length;
  CHECK_THROWS_WITH(CameraFromMessage(labels->msg.camera), Catch::Contains("params"));
}

TEST_CASE("Conversions: meshes and calibrations", "[components]") {
  geometry::TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0.5f}};
  mesh.faces = {{0, 1, 2}};
  const geometry::CameraCalibration rgb = aria::AseRgbCalibration();
  const auto message = ToMessage("s", mesh, rgb);
  const geometry::TriangleMesh back = MeshFromMessage(message->msg);
  CHECK(back.vertices == mesh.vertices);
  CHECK(back.faces == mesh.faces);
  const geometry::CameraCalibration calibration = CalibrationFromMessage(message->msg.rgb);
  CHECK(calibration.label == "camera-rgb");
  CHECK(calibration.model.params() == rgb.model.params());
  CHECK(calibration.model.valid_radius_px() == rgb.model.valid_radius_px());
  CHECK(calibration.T_device_camera.rotation.coeffs() == rgb.T_device_camera.rotation.coeffs());
}

}  // namespace
}  // namespace nbv::components
