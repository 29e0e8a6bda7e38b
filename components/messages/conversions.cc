// SPDX-License-Identifier: Apache-2.0
#include "components/messages/conversions.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "util/errors.h"

namespace nbv::components {
void PoseTo7(const geometry::Rigid3d& pose, double* out) {
  const std::array<double, kPoseSize> values = pose.ToQt();
  std::copy(values.begin(), values.end(), out);
}

geometry::Rigid3d PoseFrom7(const double* in) { return geometry::Rigid3d::FromQt(in); }

namespace {

// Received samples are outside data: a message whose parts disagree is refused, not indexed.
void Require(bool condition, const std::string& message, const std::string& what) {
  if (!condition) throw ConfigError(message + ": " + what);
}

std::string SnippetName(const char* scene_id, int snippet_id) {
  return std::string(scene_id) + "/" + std::to_string(snippet_id);
}

void RequireUnitPoses(const double* values, uint32_t count, const std::string& message) {
  for (uint32_t i = 0; i < count; ++i) {
    Require(geometry::Rigid3d::IsValidQt(values + kPoseSize * i),
            message,
            "pose " + std::to_string(i) + " is not finite with a unit quaternion");
  }
}

template <typename Sequence>
auto Values(const Sequence& sequence) {
  using T = std::remove_pointer_t<decltype(sequence._buffer)>;
  return std::vector<T>(sequence._buffer, sequence._buffer + sequence._length);
}

void CameraToMessage(const geometry::CameraModel& camera,
                     nbv_msgs_msg_dds__CameraModel_* msg,
                     MessageStorage* storage) {
  msg->model = storage->String(geometry::ToString(camera.type()));
  msg->width = camera.width();
  msg->height = camera.height();
  storage->Set(
      &msg->params,
      std::vector<double>(camera.params().begin(), camera.params().begin() + camera.num_params()));
  msg->valid_radius_px = camera.valid_radius_px();
  msg->max_solid_angle_rad = camera.max_solid_angle_rad();
}

// Entity boxes on the wire (nbv/scene_calibration and nbv/oracle_labels have the same fields).
template <typename Message>
void EntitiesToMessage(const std::vector<aria::Entity>& entities,
                       Message* m,
                       MessageStorage* storage) {
  std::vector<int64_t> uids;
  std::vector<std::string> classes;
  std::vector<double> poses, boxes;
  for (const aria::Entity& e : entities) {
    uids.push_back(e.uid);
    classes.push_back(e.class_name);
    const std::array<double, kPoseSize> qt = e.T_world_object.ToQt();
    poses.insert(poses.end(), qt.begin(), qt.end());
    boxes.insert(boxes.end(),
                 {e.box_in_object.min().x(),
                  e.box_in_object.min().y(),
                  e.box_in_object.min().z(),
                  e.box_in_object.max().x(),
                  e.box_in_object.max().y(),
                  e.box_in_object.max().z()});
  }
  storage->Set(&m->entity_uid, uids);
  storage->Strings(&m->entity_class, classes);
  storage->Set(&m->entity_t_world_object, poses);
  storage->Set(&m->entity_box, boxes);
}

template <typename Message>
std::vector<aria::Entity> EntitiesFrom(const Message& m, const std::string& what) {
  const uint32_t count = m.entity_uid._length;
  // In 64 bits: a received count near 2^32 / 7 must not wrap to the length of a short buffer.
  Require(m.entity_class._length == count &&
              m.entity_t_world_object._length == uint64_t{kPoseSize} * count &&
              m.entity_box._length == uint64_t{6} * count,
          what,
          "entity fields of different lengths");
  RequireUnitPoses(m.entity_t_world_object._buffer, count, what + " entity");
  std::vector<aria::Entity> entities;
  for (uint32_t i = 0; i < count; ++i) {
    const double* box = m.entity_box._buffer + 6 * i;
    const Eigen::Vector3d low(box[0], box[1], box[2]), high(box[3], box[4], box[5]);
    Require(low.allFinite() && high.allFinite() && (low.array() < high.array()).all(),
            what,
            "entity " + std::to_string(m.entity_uid._buffer[i]) +
                "'s box is not finite with a positive extent");
    aria::Entity entity;
    entity.uid = m.entity_uid._buffer[i];
    entity.class_name = m.entity_class._buffer[i];
    entity.T_world_object = PoseFrom7(m.entity_t_world_object._buffer + kPoseSize * i);
    entity.box_in_object = Eigen::AlignedBox3d(low, high);
    entities.push_back(entity);
  }
  return entities;
}

}  // namespace

std::vector<aria::Entity> EntitiesFromMessage(const nbv_msgs_msg_dds__SceneCalibration_& msg) {
  return EntitiesFrom(msg, std::string("calibration of scene ") + msg.scene_id);
}

std::unique_ptr<Outgoing<nbv_msgs_msg_dds__Focus_>> ToMessage(const std::string& scene_id,
                                                              const aria::EntityFocus& focus) {
  auto out = std::make_unique<Outgoing<nbv_msgs_msg_dds__Focus_>>();
  out->msg.scene_id = out->storage.String(scene_id);
  EntitiesToMessage({focus.entity}, &out->msg, &out->storage);
  out->msg.entity_weight = focus.entity_weight;
  out->msg.scene_weight = focus.scene_weight;
  return out;
}

aria::EntityFocus FocusFromMessage(const nbv_msgs_msg_dds__Focus_& msg) {
  const std::string what = std::string("focus of scene ") + msg.scene_id;
  Require(msg.entity_uid._length == 1, what, "not exactly one entity");
  Require(std::isfinite(msg.entity_weight) && msg.entity_weight > 0,
          what,
          "entity_weight is not finite and > 0");
  Require(std::isfinite(msg.scene_weight) && msg.scene_weight >= 0,
          what,
          "scene_weight is not finite and >= 0");
  aria::EntityFocus focus;
  focus.entity = EntitiesFrom(msg, what).front();
  focus.entity_weight = msg.entity_weight;
  focus.scene_weight = msg.scene_weight;
  return focus;
}

geometry::CameraModel CameraFromMessage(const nbv_msgs_msg_dds__CameraModel_& msg) {
  return geometry::CameraModel::FromParams(geometry::CameraModelTypeFromString(msg.model),
                                           Values(msg.params),
                                           msg.width,
                                           msg.height,
                                           msg.valid_radius_px,
                                           msg.max_solid_angle_rad);
}

std::unique_ptr<Outgoing<nbv_msgs_msg_dds__SceneCalibration_>> ToMessage(
    const std::string& scene_id,
    const geometry::CameraCalibration& rgb,
    const std::string& mesh_sha256,
    const std::vector<aria::Entity>& entities) {
  auto out = std::make_unique<Outgoing<nbv_msgs_msg_dds__SceneCalibration_>>();
  EntitiesToMessage(entities, &out->msg, &out->storage);
  out->msg.scene_id = out->storage.String(scene_id);
  out->msg.mesh_sha256 = out->storage.String(mesh_sha256);
  out->msg.rgb.label = out->storage.String(rgb.label);
  out->msg.rgb.serial_number = out->storage.String(rgb.serial_number);
  CameraToMessage(rgb.model, &out->msg.rgb.model, &out->storage);
  PoseTo7(rgb.T_device_camera, out->msg.rgb.t_device_camera);
  return out;
}

std::unique_ptr<Outgoing<nbv_msgs_msg_dds__SceneMesh_>> ToMessage(
    const std::string& scene_id,
    const geometry::TriangleMesh& mesh,
    const std::string& mesh_sha256) {
  auto out = std::make_unique<Outgoing<nbv_msgs_msg_dds__SceneMesh_>>();
  out->msg.scene_id = out->storage.String(scene_id);
  out->msg.mesh_sha256 = out->storage.String(mesh_sha256);
  std::vector<float> vertices;
  vertices.reserve(3 * mesh.num_vertices());
  for (const Eigen::Vector3f& v : mesh.vertices)
    vertices.insert(vertices.end(), {v.x(), v.y(), v.z()});
  out->storage.Set(&out->msg.vertices, vertices);
  std::vector<uint32_t> faces;
  faces.reserve(3 * mesh.num_faces());
  for (const auto& f : mesh.faces) faces.insert(faces.end(), f.begin(), f.end());
  out->storage.Set(&out->msg.faces, faces);
  return out;
}

geometry::TriangleMesh MeshFromMessage(const nbv_msgs_msg_dds__SceneMesh_& msg) {
  geometry::TriangleMesh mesh;
  for (uint32_t i = 0; i + 2 < msg.vertices._length; i += 3) {
    mesh.vertices.emplace_back(
        msg.vertices._buffer[i], msg.vertices._buffer[i + 1], msg.vertices._buffer[i + 2]);
  }
  for (uint32_t i = 0; i + 2 < msg.faces._length; i += 3) {
    mesh.faces.push_back(
        {msg.faces._buffer[i], msg.faces._buffer[i + 1], msg.faces._buffer[i + 2]});
  }
  mesh.CheckIndices();
  return mesh;
}

std::unique_ptr<geometry::TriangleMesh> PreparedMeshFromMessage(
    const nbv_msgs_msg_dds__SceneMesh_& msg, const oracle::MeshOptions& options) {
  return std::make_unique<geometry::TriangleMesh>(
      oracle::PrepareMesh(MeshFromMessage(msg), options).mesh);
}

geometry::CameraCalibration CalibrationFromMessage(const nbv_msgs_msg_dds__Calibration_& msg) {
  geometry::CameraCalibration calibration;
  calibration.label = msg.label;
  calibration.serial_number = msg.serial_number;
  calibration.model = CameraFromMessage(msg.model);
  calibration.T_device_camera = PoseFrom7(msg.t_device_camera);
  return calibration;
}

std::unique_ptr<Outgoing<nbv_msgs_msg_dds__Snippet_>> ToMessage(const aria::Snippet& snippet) {
  auto out = std::make_unique<Outgoing<nbv_msgs_msg_dds__Snippet_>>();
  nbv_msgs_msg_dds__Snippet_& m = out->msg;
  m.scene_id = out->storage.String(snippet.scene_id);
  m.snippet_id = snippet.index;
  out->storage.Set(
      &m.timestamps_us,
      std::vector<int64_t>(snippet.timestamps_us.begin(), snippet.timestamps_us.end()));
  std::vector<double> poses(kPoseSize * snippet.T_world_rig.size());
  for (size_t f = 0; f < snippet.T_world_rig.size(); ++f)
    PoseTo7(snippet.T_world_rig[f], poses.data() + kPoseSize * f);
  out->storage.Set(&m.t_world_rig, poses);
  for (int k = 0; k < 3; ++k) m.gravity_world[k] = snippet.gravity_world[k];
  PoseTo7(snippet.T_rig_rgb, m.t_rig_rgb);
  out->storage.Set(&m.point_uids,
                   std::vector<uint64_t>(snippet.point_uids.begin(), snippet.point_uids.end()));
  std::vector<float> xyz;
  xyz.reserve(3 * snippet.num_points());
  for (const Eigen::Vector3f& p : snippet.points_world)
    xyz.insert(xyz.end(), {p.x(), p.y(), p.z()});
  out->storage.Set(&m.points_world, xyz);
  out->storage.Set(&m.inv_dist_std, snippet.inv_dist_std);
  out->storage.Set(&m.dist_std, snippet.dist_std);
  out->storage.Set(&m.num_observations, snippet.num_observations);
  m.point_source = snippet.point_source == aria::SnippetPointSource::kObservations ? 0 : 1;
  m.has_bounds = !snippet.occupancy_bounds.isEmpty();
  for (int k = 0; k < 3; ++k) {
    m.occupancy_bounds[k] = m.has_bounds ? snippet.occupancy_bounds.min()[k] : 0.0;
    m.occupancy_bounds[3 + k] = m.has_bounds ? snippet.occupancy_bounds.max()[k] : 0.0;
  }
  m.episode_step = snippet.episode_step;
  m.episode_start = snippet.episode_start;
  const aria::PointFilterReport& filter = snippet.point_filter;
  m.point_filter = {filter.input,
                    filter.removed_inv_dist_std,
                    filter.removed_dist_std,
                    filter.removed_statistical,
                    filter.removed_radius,
                    filter.removed_voxel};
  m.mesh_sha256 = out->storage.String(snippet.mesh_sha256);
  return out;
}

aria::Snippet FromMessage(const nbv_msgs_msg_dds__Snippet_& m) {
  const std::string message = "snippet " + SnippetName(m.scene_id, m.snippet_id);
  const uint32_t points = m.point_uids._length;
  Require(m.t_world_rig._length == kPoseSize * static_cast<uint64_t>(m.timestamps_us._length),
          message,
          "poses and timestamps of different counts");
  Require(m.points_world._length == 3 * static_cast<uint64_t>(points) &&
              m.inv_dist_std._length == points && m.dist_std._length == points &&
              m.num_observations._length == points,
          message,
          "per-point fields of different lengths");
  RequireUnitPoses(m.t_world_rig._buffer, m.timestamps_us._length, message);
  RequireUnitPoses(m.t_rig_rgb, 1, message + " t_rig_rgb");
  aria::Snippet snippet;
  snippet.scene_id = m.scene_id;
  snippet.index = m.snippet_id;
  snippet.timestamps_us = Values(m.timestamps_us);
  for (uint32_t i = 0; i + kPoseSize <= m.t_world_rig._length; i += kPoseSize) {
    snippet.T_world_rig.push_back(PoseFrom7(m.t_world_rig._buffer + i));
  }
  snippet.gravity_world =
      Eigen::Vector3d(m.gravity_world[0], m.gravity_world[1], m.gravity_world[2]);
  snippet.T_rig_rgb = PoseFrom7(m.t_rig_rgb);
  snippet.point_uids = Values(m.point_uids);
  for (uint32_t i = 0; i + 2 < m.points_world._length; i += 3) {
    snippet.points_world.emplace_back(
        m.points_world._buffer[i], m.points_world._buffer[i + 1], m.points_world._buffer[i + 2]);
  }
  snippet.inv_dist_std = Values(m.inv_dist_std);
  snippet.dist_std = Values(m.dist_std);
  snippet.num_observations = Values(m.num_observations);
  snippet.point_source = m.point_source == 0 ? aria::SnippetPointSource::kObservations
                                             : aria::SnippetPointSource::kFrustum;
  if (m.has_bounds) {
    snippet.occupancy_bounds = Eigen::AlignedBox3d(
        Eigen::Vector3d(m.occupancy_bounds[0], m.occupancy_bounds[1], m.occupancy_bounds[2]),
        Eigen::Vector3d(m.occupancy_bounds[3], m.occupancy_bounds[4], m.occupancy_bounds[5]));
  }
  snippet.episode_step = m.episode_step;
  snippet.episode_start = m.episode_start;
  const nbv_msgs_msg_dds__PointFilterReport_& filter = m.point_filter;
  snippet.point_filter = {filter.input,
                          filter.removed_inv_dist_std,
                          filter.removed_dist_std,
                          filter.removed_statistical,
                          filter.removed_radius,
                          filter.removed_voxel};
  Require(snippet.point_filter.Consistent(),
          message,
          "point filter counts that are negative or remove more points than the input");
  snippet.mesh_sha256 = m.mesh_sha256;
  return snippet;
}

std::unique_ptr<Outgoing<nbv_msgs_msg_dds__CandidateSet_>> ToMessage(
    const std::string& scene_id,
    int snippet_id,
    const oracle::CandidateSet& set,
    const std::string& config_sha256) {
  auto out = std::make_unique<Outgoing<nbv_msgs_msg_dds__CandidateSet_>>();
  nbv_msgs_msg_dds__CandidateSet_& m = out->msg;
  m.scene_id = out->storage.String(scene_id);
  m.snippet_id = snippet_id;
  PoseTo7(set.T_world_reference, m.t_world_reference);
  PoseTo7(set.T_world_sampling, m.t_world_sampling);
  std::vector<double> poses(kPoseSize * set.shell.size());
  std::vector<uint8_t> rejections;
  for (size_t i = 0; i < set.shell.size(); ++i) {
    PoseTo7(set.shell[i].T_world_cam, poses.data() + kPoseSize * i);
    rejections.push_back(static_cast<uint8_t>(set.shell[i].rejection));
  }
  out->storage.Set(&m.shell_t_world_cam, poses);
  out->storage.Set(&m.shell_rejection, rejections);
  out->storage.Set(&m.kept, std::vector<int32_t>(set.kept.begin(), set.kept.end()));
  m.config_sha256 = out->storage.String(config_sha256);
  m.mesh_sha256 = out->storage.String(set.mesh_sha256);
  return out;
}

oracle::CandidateSet FromMessage(const nbv_msgs_msg_dds__CandidateSet_& m) {
  oracle::CandidateSet set;
  set.T_world_reference = PoseFrom7(m.t_world_reference);
  set.T_world_sampling = PoseFrom7(m.t_world_sampling);
  const std::string message = "candidate set " + SnippetName(m.scene_id, m.snippet_id);
  Require(
      m.shell_t_world_cam._length == kPoseSize * static_cast<uint64_t>(m.shell_rejection._length),
      message,
      std::to_string(m.shell_rejection._length) + " rejections and " +
          std::to_string(m.shell_t_world_cam._length) + " pose values (7 per draw)");
  RequireUnitPoses(m.shell_t_world_cam._buffer, m.shell_rejection._length, message);
  for (uint32_t i = 0; i < m.kept._length; ++i) {
    Require(m.kept._buffer[i] >= 0 &&
                static_cast<uint32_t>(m.kept._buffer[i]) < m.shell_rejection._length,
            message,
            "kept index outside the shell");
  }
  for (uint32_t i = 0; i < m.shell_rejection._length; ++i) {
    oracle::Candidate candidate;
    candidate.shell_index = static_cast<int>(i);
    candidate.T_world_cam = PoseFrom7(m.shell_t_world_cam._buffer + kPoseSize * i);
    candidate.rejection = oracle::RejectionReasonFromCode(m.shell_rejection._buffer[i]);
    set.shell.push_back(candidate);
  }
  const std::vector<int32_t> kept = Values(m.kept);
  set.kept.assign(kept.begin(), kept.end());
  set.mesh_sha256 = m.mesh_sha256;
  return set;
}

namespace {

void EntityLabelsToMessage(const oracle::SnippetLabels& labels,
                           nbv_msgs_msg_dds__OracleLabels_* m,
                           MessageStorage* storage) {
  std::vector<aria::Entity> entities;
  std::vector<std::string> status, candidate_status;
  std::vector<double> distance, accuracy_before, completeness_before, rri, accuracy_after,
      completeness_after, total;
  std::vector<int32_t> crop_faces, num_points;
  std::vector<int64_t> points_before;
  for (const oracle::EntityLabel& e : labels.entities) {
    entities.push_back(e.entity);
    status.push_back(ToString(e.status));
    distance.push_back(e.distance_m);
    crop_faces.push_back(e.crop_faces);
    accuracy_before.push_back(e.before.accuracy);
    completeness_before.push_back(e.before.completeness);
    points_before.push_back(e.before.num_points);
  }
  for (size_t c = 0; c < labels.candidates.size(); ++c) {
    for (const oracle::EntityLabel& e : labels.entities) {
      const bool ok = e.status == oracle::EntityLabelStatus::kOk;
      const oracle::EntityCandidateLabel none;
      const oracle::EntityCandidateLabel& label = ok ? e.candidates.at(c) : none;
      candidate_status.push_back(ok ? ToString(label.status) : "");
      rri.push_back(label.rri);
      accuracy_after.push_back(label.after.accuracy);
      completeness_after.push_back(label.after.completeness);
      num_points.push_back(label.num_points);
    }
    total.push_back(labels.candidates[c].rri_total);
  }
  EntitiesToMessage(entities, m, storage);
  storage->Strings(&m->entity_status, status);
  storage->Set(&m->entity_distance_m, distance);
  storage->Set(&m->entity_crop_faces, crop_faces);
  storage->Set(&m->entity_accuracy_before, accuracy_before);
  storage->Set(&m->entity_completeness_before, completeness_before);
  storage->Set(&m->entity_points_before, points_before);
  storage->Strings(&m->entity_candidate_status, candidate_status);
  storage->Set(&m->entity_rri, rri);
  storage->Set(&m->entity_accuracy_after, accuracy_after);
  storage->Set(&m->entity_completeness_after, completeness_after);
  storage->Set(&m->entity_num_points, num_points);
  storage->Set(&m->rri_total, total);
}

void EntityLabelsFromMessage(const nbv_msgs_msg_dds__OracleLabels_& m,
                             const std::string& what,
                             oracle::SnippetLabels* labels) {
  const std::vector<aria::Entity> entities = EntitiesFrom(m, what);
  const uint32_t e = static_cast<uint32_t>(entities.size());
  const uint32_t count = static_cast<uint32_t>(labels->candidates.size());
  const uint64_t cells = uint64_t{count} * e;  // 64 bits: a product that wraps is refused
  Require(m.entity_status._length == e && m.entity_distance_m._length == e &&
              m.entity_crop_faces._length == e && m.entity_accuracy_before._length == e &&
              m.entity_completeness_before._length == e && m.entity_points_before._length == e &&
              m.entity_candidate_status._length == cells && m.entity_rri._length == cells &&
              m.entity_accuracy_after._length == cells &&
              m.entity_completeness_after._length == cells &&
              m.entity_num_points._length == cells && m.rri_total._length == count,
          what,
          "entity label fields of different lengths");
  labels->entities_labeled = true;
  for (uint32_t k = 0; k < e; ++k) {
    oracle::EntityLabel label;
    label.entity = entities[k];
    label.status = oracle::EntityLabelStatusNames().Parse(m.entity_status._buffer[k]);
    label.distance_m = m.entity_distance_m._buffer[k];
    label.crop_faces = m.entity_crop_faces._buffer[k];
    label.before = {m.entity_accuracy_before._buffer[k],
                    m.entity_completeness_before._buffer[k],
                    m.entity_points_before._buffer[k]};
    if (label.status == oracle::EntityLabelStatus::kOk) {
      for (uint32_t c = 0; c < count; ++c) {
        const uint64_t i = uint64_t{c} * e + k;
        oracle::EntityCandidateLabel candidate;
        candidate.status =
            oracle::EntityLabelStatusNames().Parse(m.entity_candidate_status._buffer[i]);
        candidate.rri = m.entity_rri._buffer[i];
        candidate.num_points = m.entity_num_points._buffer[i];
        candidate.after = {m.entity_accuracy_after._buffer[i],
                           m.entity_completeness_after._buffer[i],
                           label.before.num_points + candidate.num_points};
        label.candidates.push_back(candidate);
      }
    }
    labels->entities.push_back(std::move(label));
  }
  for (uint32_t c = 0; c < count; ++c) labels->candidates[c].rri_total = m.rri_total._buffer[c];
}

}  // namespace

std::unique_ptr<Outgoing<nbv_msgs_msg_dds__OracleLabels_>> ToMessage(
    const oracle::SnippetLabels& labels, const geometry::CameraModel& camera) {
  auto out = std::make_unique<Outgoing<nbv_msgs_msg_dds__OracleLabels_>>();
  nbv_msgs_msg_dds__OracleLabels_& m = out->msg;
  m.scene_id = out->storage.String(labels.scene_id);
  m.snippet_id = labels.snippet_index;
  m.mesh_sha256 = out->storage.String(labels.mesh_sha256);
  m.valid = labels.valid;
  m.reason = out->storage.String(ToString(labels.reason));
  m.num_semidense_points = labels.num_semidense_points;
  m.crop_faces = labels.crop_faces;
  for (int k = 0; k < 3; ++k) {
    m.scoring_box[k] = labels.scoring_box.min()[k];
    m.scoring_box[3 + k] = labels.scoring_box.max()[k];
  }
  m.accuracy_before = labels.before.accuracy;
  m.completeness_before = labels.before.completeness;
  m.points_before = labels.before.num_points;
  CameraToMessage(camera, &m.camera, &out->storage);
  std::vector<bool> valid;
  std::vector<std::string> reasons;
  std::vector<double> rri, accuracy, completeness, hit_ratio;
  std::vector<int32_t> points;
  for (const oracle::CandidateLabel& c : labels.candidates) {
    valid.push_back(c.valid);
    reasons.push_back(ToString(c.reason));
    rri.push_back(c.rri);
    accuracy.push_back(c.after.accuracy);
    completeness.push_back(c.after.completeness);
    points.push_back(c.num_points);
    hit_ratio.push_back(c.hit_ratio);
  }
  out->storage.Bools(&m.candidate_valid, valid);
  out->storage.Strings(&m.candidate_reason, reasons);
  out->storage.Set(&m.rri, rri);
  out->storage.Set(&m.accuracy_after, accuracy);
  out->storage.Set(&m.completeness_after, completeness);
  out->storage.Set(&m.num_points, points);
  out->storage.Set(&m.hit_ratio, hit_ratio);
  const oracle::StageTimes& t = labels.times;
  const double times[5] = {
      t.candidates_ms, t.render_ms, t.point_to_mesh_ms, t.mesh_to_points_ms, t.total_ms};
  std::copy(times, times + 5, m.timings_ms);
  m.entities_labeled = labels.entities_labeled;
  if (labels.entities_labeled) EntityLabelsToMessage(labels, &m, &out->storage);
  return out;
}

oracle::SnippetLabels FromMessage(const nbv_msgs_msg_dds__OracleLabels_& m) {
  const uint32_t count = m.rri._length;
  Require(m.candidate_valid._length == count && m.candidate_reason._length == count &&
              m.accuracy_after._length == count && m.completeness_after._length == count &&
              m.num_points._length == count && m.hit_ratio._length == count,
          "labels " + SnippetName(m.scene_id, m.snippet_id),
          "per-candidate fields of different lengths");
  oracle::SnippetLabels labels;
  labels.scene_id = m.scene_id;
  labels.snippet_index = m.snippet_id;
  labels.mesh_sha256 = m.mesh_sha256;
  labels.valid = m.valid;
  labels.reason = oracle::LabelStatusNames().Parse(m.reason);
  labels.num_semidense_points = m.num_semidense_points;
  labels.crop_faces = m.crop_faces;
  labels.scoring_box =
      Eigen::AlignedBox3d(Eigen::Vector3d(m.scoring_box[0], m.scoring_box[1], m.scoring_box[2]),
                          Eigen::Vector3d(m.scoring_box[3], m.scoring_box[4], m.scoring_box[5]));
  labels.before = {m.accuracy_before, m.completeness_before, m.points_before};
  for (uint32_t c = 0; c < m.rri._length; ++c) {
    oracle::CandidateLabel label;
    label.valid = m.candidate_valid._buffer[c];
    label.reason = oracle::LabelStatusNames().Parse(m.candidate_reason._buffer[c]);
    label.rri = m.rri._buffer[c];
    label.num_points = m.num_points._buffer[c];
    label.after = {m.accuracy_after._buffer[c],
                   m.completeness_after._buffer[c],
                   labels.before.num_points + label.num_points};
    label.hit_ratio = m.hit_ratio._buffer[c];
    labels.candidates.push_back(label);
  }
  labels.times = {
      m.timings_ms[0], m.timings_ms[1], m.timings_ms[2], m.timings_ms[3], m.timings_ms[4]};
  if (m.entities_labeled)
    EntityLabelsFromMessage(m, "labels " + SnippetName(m.scene_id, m.snippet_id), &labels);
  return labels;
}

void AttachCandidates(const oracle::CandidateSet& set, oracle::SnippetLabels* labels) {
  const std::string what = labels->scene_id + "/" + std::to_string(labels->snippet_index);
  if (set.kept.size() < labels->candidates.size()) {
    throw ConfigError(what + ": the candidate set keeps " + std::to_string(set.kept.size()) +
                      " candidates, the labels have " + std::to_string(labels->candidates.size()));
  }
  labels->candidate_set = set;
  for (size_t c = 0; c < labels->candidates.size(); ++c) {
    oracle::CandidateLabel& label = labels->candidates[c];
    label.shell_index = set.kept[c];
    if (label.shell_index < 0 || static_cast<size_t>(label.shell_index) >= set.shell.size()) {
      throw ConfigError(what + ": kept candidate " + std::to_string(c) + " names shell draw " +
                        std::to_string(label.shell_index) + " of " +
                        std::to_string(set.shell.size()));
    }
    label.T_world_cam = set.shell[static_cast<size_t>(label.shell_index)].T_world_cam;
  }
}

}  // namespace nbv::components
