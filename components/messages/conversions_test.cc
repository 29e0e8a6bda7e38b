// SPDX-License-Identifier: Apache-2.0
// IDL <-> library conversions round-trip bit for bit (no DDS involved: the C structs only).
#include "components/messages/conversions.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "aria/calibration.h"
#include "oracle/labels_json.h"
#include "tests/support/fake_sample.h"
#include "util/errors.h"

namespace nbv::components {
namespace {

bool SamePose(const geometry::Rigid3d& a, const geometry::Rigid3d& b) {
  return a.rotation.coeffs() == b.rotation.coeffs() && a.translation == b.translation;
}

// Every field of aria::Snippet, so that a snippet that crosses the wire is the same snippet.
#if defined(__GLIBCXX__) && defined(__x86_64__)
static_assert(sizeof(aria::Snippet) == 448,
              "aria::Snippet changed: compare its new field in \"snippets round-trip exactly\" "
              "below, then update this size");
#endif
void CheckSameSnippet(const aria::Snippet& back, const aria::Snippet& sent) {
  CHECK(back.scene_id == sent.scene_id);
  CHECK(back.index == sent.index);
  CHECK(back.timestamps_us == sent.timestamps_us);
  REQUIRE(back.T_world_rig.size() == sent.T_world_rig.size());
  for (size_t f = 0; f < back.T_world_rig.size(); ++f)
    CHECK(SamePose(back.T_world_rig[f], sent.T_world_rig[f]));
  CHECK(back.gravity_world == sent.gravity_world);
  CHECK(SamePose(back.T_rig_rgb, sent.T_rig_rgb));
  CHECK(back.point_uids == sent.point_uids);
  CHECK(back.points_world == sent.points_world);
  CHECK(back.inv_dist_std == sent.inv_dist_std);
  CHECK(back.dist_std == sent.dist_std);
  CHECK(back.num_observations == sent.num_observations);
  CHECK(back.point_source == sent.point_source);
  CHECK(back.occupancy_bounds.min() == sent.occupancy_bounds.min());
  CHECK(back.occupancy_bounds.max() == sent.occupancy_bounds.max());
  CHECK(back.point_filter == sent.point_filter);
  CHECK(back.episode_step == sent.episode_step);
  CHECK(back.episode_start == sent.episode_start);
  CHECK(back.mesh_sha256 == sent.mesh_sha256);
}

TEST_CASE("Conversions: snippets round-trip exactly", "[components]") {
  testing::FakeLabeledSnippet fake = testing::MakeFakeLabeledSnippet("scene", 3);
  // Every field away from its default, so that a field the conversion drops cannot pass.
  fake.snippet.point_filter = {100, 1, 2, 3, 4, 5};
  fake.snippet.gravity_world = {0.1, -9.8, 0.2};
  fake.snippet.T_rig_rgb = geometry::Rigid3d(Eigen::Quaterniond(0.9, 0.1, 0.3, 0.3).normalized(),
                                             Eigen::Vector3d(0.01, -0.02, 0.03));
  fake.snippet.point_source = aria::SnippetPointSource::kFrustum;
  fake.snippet.mesh_sha256 = std::string(64, 'a');
  REQUIRE(!fake.snippet.point_uids.empty());
  REQUIRE(!fake.snippet.dist_std.empty());
  CheckSameSnippet(FromMessage(ToMessage(fake.snippet)->msg), fake.snippet);
  // An episode state (closed loop) too.
  fake.snippet.episode_start = 3;
  fake.snippet.episode_step = 2;
  fake.snippet.index = aria::EpisodeSnippetIndex(3, 2);
  CheckSameSnippet(FromMessage(ToMessage(fake.snippet)->msg), fake.snippet);
}

TEST_CASE("Conversions: candidates and labels rebuild the same labels line", "[components]") {
  const testing::FakeLabeledSnippet fake = testing::MakeFakeLabeledSnippet("scene", 4);
  oracle::CandidateSet sent = fake.labels.candidate_set;
  sent.mesh_sha256 = std::string(64, 'b');
  const auto candidates = ToMessage("scene", 4, sent, "sig");
  CHECK(FromMessage(candidates->msg).mesh_sha256 == sent.mesh_sha256);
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

// Two entities by hand: one labeled (with every candidate status), one the snippet cannot label.
void AddEntityLabels(oracle::SnippetLabels* labels) {
  labels->entities_labeled = true;
  oracle::EntityLabel seen;
  seen.entity.uid = 12;
  seen.entity.class_name = "chair";
  seen.entity.T_world_object = geometry::Rigid3d(
      Eigen::Quaterniond(0.8, 0.1, 0.2, 0.3).normalized(), Eigen::Vector3d(1.5, -0.25, 0.125));
  seen.entity.box_in_object =
      Eigen::AlignedBox3d(Eigen::Vector3d(-0.3, -0.2, 0), Eigen::Vector3d(0.3, 0.2, 0.9));
  seen.distance_m = 1.25;
  seen.crop_faces = 321;
  seen.before = {1e-4, 2e-3, 400};
  const oracle::EntityLabelStatus statuses[3] = {oracle::EntityLabelStatus::kOk,
                                                 oracle::EntityLabelStatus::kMissesRegion,
                                                 oracle::EntityLabelStatus::kCandidateInvalid};
  for (size_t c = 0; c < labels->candidates.size(); ++c) {
    oracle::EntityCandidateLabel candidate;
    candidate.status = statuses[c % 3];
    if (candidate.status == oracle::EntityLabelStatus::kOk) {
      candidate.num_points = 50 + static_cast<int>(c);
      candidate.after = {9e-5, 1e-3 / (1.0 + c), 400 + candidate.num_points};
      candidate.rri = 0.25 + 0.01 * c;
    } else {
      candidate.after = seen.before;
    }
    seen.candidates.push_back(candidate);
    labels->candidates[c].rri_total = 0.5 * candidate.rri + 0.1 * labels->candidates[c].rri;
  }
  oracle::EntityLabel unseen;
  unseen.entity = seen.entity;
  unseen.entity.uid = 40;
  unseen.entity.class_name = "";
  unseen.status = oracle::EntityLabelStatus::kNoRegionPoints;
  unseen.crop_faces = 7;
  labels->entities = {seen, unseen};
}

TEST_CASE("Conversions: entity boxes and entity labels round-trip exactly", "[components]") {
  testing::FakeLabeledSnippet fake = testing::MakeFakeLabeledSnippet("scene", 6);
  REQUIRE(fake.labels.candidates.size() >= 3);
  AddEntityLabels(&fake.labels);
  const auto candidates = ToMessage("scene", 6, fake.labels.candidate_set, "sig");
  const auto labels = ToMessage(fake.labels, fake.camera);
  oracle::SnippetLabels back = FromMessage(labels->msg);
  AttachCandidates(FromMessage(candidates->msg), &back);
  CHECK(oracle::SnippetLabelsJsonLine(back, fake.snippet, fake.camera) ==
        oracle::SnippetLabelsJsonLine(fake.labels, fake.snippet, fake.camera));
  REQUIRE(back.entities.size() == 2);
  CHECK(SamePose(back.entities[0].entity.T_world_object,
                 fake.labels.entities[0].entity.T_world_object));
  CHECK(back.entities[1].candidates.empty());

  const std::vector<aria::Entity> boxes = {fake.labels.entities[0].entity,
                                           fake.labels.entities[1].entity};
  auto calibration = ToMessage("scene", aria::AseRgbCalibration(), "", boxes);
  const std::vector<aria::Entity> received = EntitiesFromMessage(calibration->msg);
  REQUIRE(received.size() == 2);
  CHECK(received[0].uid == 12);
  CHECK(received[0].class_name == "chair");
  CHECK(SamePose(received[0].T_world_object, boxes[0].T_world_object));
  CHECK(received[0].box_in_object.min() == boxes[0].box_in_object.min());
  CHECK(received[0].box_in_object.max() == boxes[0].box_in_object.max());
  calibration->msg.entity_box._buffer[3] = -1;  // max x below min x
  CHECK_THROWS_WITH(EntitiesFromMessage(calibration->msg),
                    Catch::Contains("entity 12") && Catch::Contains("positive extent"));
  calibration = ToMessage("scene", aria::AseRgbCalibration(), "", boxes);
  --calibration->msg.entity_class._length;
  CHECK_THROWS_WITH(EntitiesFromMessage(calibration->msg), Catch::Contains("different lengths"));
  // A focus: one entity with eq. 51's weights.
  const aria::EntityFocus focus{boxes[1], 2.0, 0.5};
  auto focus_message = ToMessage("scene", focus);
  const aria::EntityFocus focus_back = FocusFromMessage(focus_message->msg);
  CHECK(focus_back.entity.uid == boxes[1].uid);
  CHECK(SamePose(focus_back.entity.T_world_object, boxes[1].T_world_object));
  CHECK(focus_back.entity.box_in_object.max() == boxes[1].box_in_object.max());
  CHECK(focus_back.entity_weight == 2.0);
  CHECK(focus_back.scene_weight == 0.5);
  focus_message->msg.entity_weight = 0;
  CHECK_THROWS_WITH(FocusFromMessage(focus_message->msg),
                    Catch::Contains("focus of scene scene") && Catch::Contains("entity_weight"));
  focus_message = ToMessage("scene", focus);
  focus_message->msg.scene_weight = NAN;
  CHECK_THROWS_WITH(FocusFromMessage(focus_message->msg), Catch::Contains("scene_weight"));
  focus_message = ToMessage("scene", focus);
  focus_message->msg.entity_uid._length = 2;
  CHECK_THROWS_WITH(FocusFromMessage(focus_message->msg), Catch::Contains("exactly one entity"));

  auto broken = ToMessage(fake.labels, fake.camera);
  --broken->msg.entity_rri._length;
  CHECK_THROWS_WITH(FromMessage(broken->msg),
                    Catch::Contains("labels scene/6") && Catch::Contains("entity label fields"));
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
  candidates->msg.shell_rejection._buffer[0] =
      static_cast<uint8_t>(oracle::kLastRejectionReason) + 1;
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
  const auto message = ToMessage("s", mesh, geometry::ContentSha256(mesh));
  CHECK(std::string(message->msg.mesh_sha256) == geometry::ContentSha256(mesh));
  const geometry::TriangleMesh back = MeshFromMessage(message->msg);
  CHECK(back.vertices == mesh.vertices);
  CHECK(back.faces == mesh.faces);
  const auto calibration_message = ToMessage("s", rgb, "");
  CHECK(std::string(calibration_message->msg.scene_id) == "s");
  CHECK(std::string(calibration_message->msg.mesh_sha256).empty());
  const geometry::CameraCalibration calibration =
      CalibrationFromMessage(calibration_message->msg.rgb);
  CHECK(calibration.label == "camera-rgb");
  CHECK(calibration.model.params() == rgb.model.params());
  CHECK(calibration.model.valid_radius_px() == rgb.model.valid_radius_px());
  CHECK(calibration.T_device_camera.rotation.coeffs() == rgb.T_device_camera.rotation.coeffs());
}

}  // namespace
}  // namespace nbv::components
