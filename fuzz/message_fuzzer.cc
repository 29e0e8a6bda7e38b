// SPDX-License-Identifier: Apache-2.0
// libFuzzer harness of the conversions of received IDL samples (components/messages/conversions.h):
// the input drives the fields of a Snippet, CandidateSet, OracleLabels (with its camera),
// SceneMesh, SceneCalibration or Focus (entity boxes and labels included), every sequence a buffer
// of exactly its _length (what Cyclone hands a reader), values raw bits (NaN, infinities, huge
// counts) or, at the input's choice, well-formed ones (unit quaternions, matching lengths) so that
// the checks past the first one are reached too. A conversion may refuse a message (ConfigError,
// ParseError, CheckError); it must never read outside a buffer, crash or hang.
#include <fuzzer/FuzzedDataProvider.h>

#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "components/messages/conversions.h"

namespace {

using nbv::components::MessageStorage;

template <typename T>
T Raw(FuzzedDataProvider* f) {
  T value;
  const std::vector<uint8_t> bytes = f->ConsumeBytes<uint8_t>(sizeof(T));
  std::memset(&value, 0, sizeof(T));
  if (!bytes.empty()) std::memcpy(&value, bytes.data(), bytes.size());
  return value;
}

// `count` values: raw bits, or small well-formed numbers.
template <typename T>
std::vector<T> Values(FuzzedDataProvider* f, size_t count, bool well_formed) {
  std::vector<T> values(count);
  for (T& v : values)
    v = well_formed ? static_cast<T>(f->ConsumeIntegralInRange<int>(0, 9)) : Raw<T>(f);
  return values;
}

size_t Count(FuzzedDataProvider* f) { return f->ConsumeIntegralInRange<size_t>(0, 64); }

// Poses: raw bits, or 7 values with a unit quaternion.
std::vector<double> Poses(FuzzedDataProvider* f, size_t count, bool well_formed) {
  std::vector<double> values = Values<double>(f, 7 * count, well_formed);
  for (size_t p = 0; well_formed && p < count; ++p) {
    values[7 * p] = 1.0;
    values[7 * p + 1] = values[7 * p + 2] = values[7 * p + 3] = 0.0;
  }
  if (!well_formed && f->ConsumeBool() && !values.empty()) values.pop_back();  // lengths disagree
  return values;
}

void Snippet(FuzzedDataProvider* f, bool w) {
  nbv_msgs_msg_dds__Snippet_ m{};
  MessageStorage s;
  m.scene_id = s.String(f->ConsumeRandomLengthString(16));
  m.snippet_id = f->ConsumeIntegral<int32_t>();
  const size_t frames = Count(f), points = Count(f);
  s.Set(&m.timestamps_us, Values<int64_t>(f, frames, w));
  s.Set(&m.t_world_rig, Poses(f, w ? frames : Count(f), w));
  for (double& g : m.gravity_world) g = w ? -9.81 : Raw<double>(f);
  s.Set(&m.point_uids, Values<uint64_t>(f, points, w));
  s.Set(&m.points_world, Values<float>(f, w ? 3 * points : Count(f), w));
  s.Set(&m.inv_dist_std, Values<float>(f, w ? points : Count(f), w));
  s.Set(&m.dist_std, Values<float>(f, w ? points : Count(f), w));
  s.Set(&m.num_observations, Values<int32_t>(f, w ? points : Count(f), w));
  m.point_source = f->ConsumeIntegral<uint8_t>();
  m.has_bounds = f->ConsumeBool();
  for (double& b : m.occupancy_bounds) b = Raw<double>(f);
  m.episode_step = f->ConsumeIntegral<int32_t>();
  m.episode_start = f->ConsumeIntegral<int32_t>();
  m.point_filter.input = Raw<int64_t>(f);
  m.point_filter.removed_voxel = Raw<int64_t>(f);
  m.mesh_sha256 = s.String(f->ConsumeRandomLengthString(64));
  nbv::components::FromMessage(m);
}

void CandidateSet(FuzzedDataProvider* f, bool w) {
  nbv_msgs_msg_dds__CandidateSet_ m{};
  MessageStorage s;
  m.scene_id = s.String(f->ConsumeRandomLengthString(16));
  const std::vector<double> reference = Poses(f, 2, true);
  std::copy(reference.begin(), reference.begin() + 7, m.t_world_reference);
  std::copy(reference.begin() + 7, reference.end(), m.t_world_sampling);
  const size_t draws = Count(f);
  s.Set(&m.shell_t_world_cam, Poses(f, draws, w));
  std::vector<uint8_t> rejection = Values<uint8_t>(f, w ? draws : Count(f), false);
  for (uint8_t& r : rejection) r = w ? r % 5 : r;
  s.Set(&m.shell_rejection, rejection);
  s.Set(&m.kept, Values<int32_t>(f, Count(f), w));
  m.config_sha256 = s.String(f->ConsumeRandomLengthString(64));
  m.mesh_sha256 = s.String(f->ConsumeRandomLengthString(64));
  nbv::components::FromMessage(m);
}

void Camera(FuzzedDataProvider* f, bool w, MessageStorage* s, nbv_msgs_msg_dds__CameraModel_* m) {
  m->model = s->String(f->ConsumeBool()   ? "pinhole"
                       : f->ConsumeBool() ? "fisheye624"
                                          : f->ConsumeRandomLengthString(12));
  m->width = w ? f->ConsumeIntegralInRange<int32_t>(1, 64) : f->ConsumeIntegral<int32_t>();
  m->height = w ? f->ConsumeIntegralInRange<int32_t>(1, 64) : f->ConsumeIntegral<int32_t>();
  std::vector<double> params = Values<double>(f, f->ConsumeIntegralInRange<size_t>(0, 20), false);
  if (w) params = {50.0, 50.0, 16.0, 16.0};
  s->Set(&m->params, params);
  m->valid_radius_px = Raw<double>(f);
  m->max_solid_angle_rad = Raw<double>(f);
}

// Entity boxes (nbv/scene_calibration's and nbv/oracle_labels' fields of the same names).
template <typename Message>
size_t Entities(FuzzedDataProvider* f, bool w, MessageStorage* s, Message* m) {
  const size_t e = Count(f);
  s->Set(&m->entity_uid, Values<int64_t>(f, e, w));
  std::vector<std::string> classes(w ? e : Count(f));
  for (std::string& name : classes) name = f->ConsumeRandomLengthString(12);
  s->Strings(&m->entity_class, classes);
  s->Set(&m->entity_t_world_object, Poses(f, e, w));
  std::vector<double> boxes = Values<double>(f, w ? 6 * e : Count(f), w);
  for (size_t k = 0; w && k < e; ++k) boxes[6 * k + 3] = boxes[6 * k] + 1 + boxes[6 * k + 3];
  s->Set(&m->entity_box, boxes);
  return e;
}

void OracleLabels(FuzzedDataProvider* f, bool w) {
  nbv_msgs_msg_dds__OracleLabels_ m{};
  MessageStorage s;
  m.scene_id = s.String(f->ConsumeRandomLengthString(16));
  m.mesh_sha256 = s.String(f->ConsumeRandomLengthString(64));
  m.reason = s.String(f->ConsumeRandomLengthString(24));
  m.valid = f->ConsumeBool();
  m.num_semidense_points = f->ConsumeIntegral<int32_t>();
  m.crop_faces = f->ConsumeIntegral<int32_t>();
  for (double& b : m.scoring_box) b = Raw<double>(f);
  m.accuracy_before = Raw<double>(f);
  m.completeness_before = Raw<double>(f);
  m.points_before = Raw<int64_t>(f);
  Camera(f, w, &s, &m.camera);
  const size_t n = Count(f);
  std::vector<bool> valid(w ? n : Count(f));
  for (size_t i = 0; i < valid.size(); ++i) valid[i] = f->ConsumeBool();
  s.Bools(&m.candidate_valid, valid);
  std::vector<std::string> reasons(w ? n : Count(f));
  for (std::string& reason : reasons) reason = f->ConsumeRandomLengthString(16);
  s.Strings(&m.candidate_reason, reasons);
  s.Set(&m.rri, Values<double>(f, w ? n : Count(f), w));
  s.Set(&m.accuracy_after, Values<double>(f, w ? n : Count(f), w));
  s.Set(&m.completeness_after, Values<double>(f, w ? n : Count(f), w));
  s.Set(&m.num_points, Values<int32_t>(f, w ? n : Count(f), w));
  s.Set(&m.hit_ratio, Values<double>(f, w ? n : Count(f), w));
  for (double& t : m.timings_ms) t = Raw<double>(f);
  m.entities_labeled = f->ConsumeBool();
  const size_t e = Entities(f, w, &s, &m);
  auto strings = [&](dds_sequence_string* sequence, size_t count, const char* well_formed) {
    std::vector<std::string> texts(w ? count : Count(f));
    for (std::string& text : texts) text = w ? well_formed : f->ConsumeRandomLengthString(20);
    s.Strings(sequence, texts);
  };
  strings(&m.entity_status, e, "ok");
  s.Set(&m.entity_distance_m, Values<double>(f, w ? e : Count(f), w));
  s.Set(&m.entity_crop_faces, Values<int32_t>(f, w ? e : Count(f), w));
  s.Set(&m.entity_accuracy_before, Values<double>(f, w ? e : Count(f), w));
  s.Set(&m.entity_completeness_before, Values<double>(f, w ? e : Count(f), w));
  s.Set(&m.entity_points_before, Values<int64_t>(f, w ? e : Count(f), w));
  strings(&m.entity_candidate_status, n * e, "misses_region");
  s.Set(&m.entity_rri, Values<double>(f, w ? n * e : Count(f), w));
  s.Set(&m.entity_accuracy_after, Values<double>(f, w ? n * e : Count(f), w));
  s.Set(&m.entity_completeness_after, Values<double>(f, w ? n * e : Count(f), w));
  s.Set(&m.entity_num_points, Values<int32_t>(f, w ? n * e : Count(f), w));
  s.Set(&m.rri_total, Values<double>(f, w ? n : Count(f), w));
  nbv::components::FromMessage(m);
  nbv::components::CameraFromMessage(m.camera);
}

void SceneMesh(FuzzedDataProvider* f, bool w) {
  nbv_msgs_msg_dds__SceneMesh_ m{};
  MessageStorage s;
  m.scene_id = s.String(f->ConsumeRandomLengthString(16));
  const size_t vertices = Count(f);
  s.Set(&m.vertices, Values<float>(f, w ? 3 * vertices : Count(f), w));
  std::vector<uint32_t> faces = Values<uint32_t>(f, 3 * Count(f), false);
  for (uint32_t& index : faces) index = w && vertices > 0 ? index % vertices : index;
  s.Set(&m.faces, faces);
  nbv::components::MeshFromMessage(m);
}

void SceneCalibration(FuzzedDataProvider* f, bool w) {
  nbv_msgs_msg_dds__SceneCalibration_ m{};
  MessageStorage s;
  m.scene_id = s.String(f->ConsumeRandomLengthString(16));
  m.rgb.label = s.String(f->ConsumeRandomLengthString(16));
  m.rgb.serial_number = s.String(f->ConsumeRandomLengthString(16));
  Camera(f, w, &s, &m.rgb.model);
  const std::vector<double> pose = Poses(f, 1, true);
  std::copy(pose.begin(), pose.end(), m.rgb.t_device_camera);
  Entities(f, w, &s, &m);
  try {  // the boxes are checked whether or not the camera is refused
    nbv::components::EntitiesFromMessage(m);
  } catch (const std::exception&) {
  }
  nbv::components::CalibrationFromMessage(m.rgb);
}

void Focus(FuzzedDataProvider* f, bool w) {
  nbv_msgs_msg_dds__Focus_ m{};
  MessageStorage s;
  m.scene_id = s.String(f->ConsumeRandomLengthString(16));
  Entities(f, w, &s, &m);
  m.entity_weight = w ? f->ConsumeIntegralInRange<int>(0, 3) : Raw<double>(f);
  m.scene_weight = w ? f->ConsumeIntegralInRange<int>(0, 3) : Raw<double>(f);
  nbv::components::FocusFromMessage(m);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider f(data, size);
  const int kind = f.ConsumeIntegralInRange<int>(0, 5);
  const bool well_formed = f.ConsumeBool();
  try {
    switch (kind) {
      case 0:
        Snippet(&f, well_formed);
        break;
      case 1:
        CandidateSet(&f, well_formed);
        break;
      case 2:
        OracleLabels(&f, well_formed);
        break;
      case 3:
        SceneMesh(&f, well_formed);
        break;
      case 4:
        SceneCalibration(&f, well_formed);
        break;
      default:
        Focus(&f, well_formed);
        break;
    }
  } catch (const std::exception&) {
    // A refused message is the conversion working.
  }
  return 0;
}
