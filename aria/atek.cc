// SPDX-License-Identifier: Apache-2.0
#include "aria/atek.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "aria/scene.h"
#include "geometry/rig_frames.h"
#include "util/errors.h"
#include "util/pth.h"
#include "util/tar_io.h"

namespace nbv::aria {
namespace {

namespace fs = std::filesystem;

constexpr char kRgb[] = "mfcd#camera-rgb+";
constexpr double kAriaRgbMaxSolidAngleRad = 1.0;

// One sample's members by field ("mtd#ts_world_device.pth"), and where it came from.
struct RawSample {
  std::string shard, key;
  std::map<std::string, std::string> fields;
  std::string Where(const std::string& field) const { return shard + ":" + key + "." + field; }
  const std::string& Member(const std::string& field) const {
    const auto it = fields.find(field);
    if (it == fields.end()) throw ParseError(shard, 0, key + "." + field, "missing member");
    return it->second;
  }
  NpyArray Tensor(const std::string& field, const std::vector<int64_t>& shape) const {
    const NpyArray array = ParsePth(Member(field), Where(field));
    bool same = array.shape.size() == shape.size();
    for (size_t d = 0; same && d < shape.size(); ++d)
      same = shape[d] < 0 || array.shape[d] == shape[d];
    if (!same) {
      std::string got, want;
      for (const int64_t n : array.shape) got += (got.empty() ? "" : ", ") + std::to_string(n);
      for (const int64_t n : shape)
        want += (want.empty() ? "" : ", ") + (n < 0 ? std::string("N") : std::to_string(n));
      throw ParseError(shard, 0, key + "." + field, "shape [" + got + "], expected [" + want + "]");
    }
    return array;
  }
  // float32 or float64 elements (ATEK writes both; its loader casts them to float32).
  std::vector<double> Floats(const std::string& field, const std::vector<int64_t>& shape) const {
    const NpyArray array = Tensor(field, shape);
    if (array.descriptor == "<f4") {
      const std::vector<float> values = NpyValues<float>(array, Where(field));
      return std::vector<double>(values.begin(), values.end());
    }
    if (array.descriptor != "<f8")
      throw ParseError(
          shard, 0, key + "." + field, "dtype " + array.descriptor + ", expected float");
    return NpyValues<double>(array, Where(field));
  }
  std::vector<int64_t> Ints(const std::string& field, const std::vector<int64_t>& shape) const {
    const NpyArray array = Tensor(field, shape);
    if (array.descriptor != "<i8")
      throw ParseError(
          shard, 0, key + "." + field, "dtype " + array.descriptor + ", expected int64");
    return NpyValues<int64_t>(array, Where(field));
  }
  [[noreturn]] void Fail(const std::string& field, const std::string& what) const {
    throw ParseError(shard, 0, key + "." + field, what);
  }
};

// Width and height from a JPEG's start-of-frame segment.
std::pair<int, int> JpegSize(const RawSample& sample, const std::string& field) {
  const std::string& b = sample.Member(field);
  auto byte = [&](size_t i) { return static_cast<uint8_t>(b[i]); };
  if (b.size() < 4 || byte(0) != 0xFF || byte(1) != 0xD8) sample.Fail(field, "not a JPEG");
  size_t at = 2;
  while (at + 9 < b.size()) {
    if (byte(at) != 0xFF) sample.Fail(field, "corrupt JPEG segment");
    const uint8_t marker = byte(at + 1);
    const size_t length = static_cast<size_t>(byte(at + 2)) << 8 | byte(at + 3);
    const bool frame =
        marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (frame) {
      const int height = byte(at + 5) << 8 | byte(at + 6);
      const int width = byte(at + 7) << 8 | byte(at + 8);
      if (width <= 0 || height <= 0) sample.Fail(field, "JPEG of zero size");
      return {width, height};
    }
    at += 2 + length;
  }
  sample.Fail(field, "JPEG without a frame header");
}

geometry::Rigid3d Pose(const RawSample& sample,
                       const std::string& field,
                       const std::vector<double>& m,
                       size_t first,
                       double world_bound_m) {
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R(r, c) = m[first + 4 * r + c];
    t[r] = m[first + 4 * r + 3];
  }
  if (!R.allFinite() || !t.allFinite()) sample.Fail(field, "a non-finite pose");
  // float32 rotations are orthonormal to about 1e-7.
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-4 || R.determinant() < 0)
    sample.Fail(field, "a pose whose rotation is not a rotation");
  if (geometry::OutsideWorld(t, world_bound_m))
    sample.Fail(
        field,
        "a position: " + geometry::OutsideWorldMessage(t.cwiseAbs().maxCoeff(), world_bound_m));
  return geometry::Rigid3d::FromRowMajor3x4(m.data() + first);
}

geometry::CameraCalibration RgbCalibration(const RawSample& sample) {
  const std::string model = sample.Member(std::string(kRgb) + "camera_model_name.txt");
  if (model.find("FISHEYE624") == std::string::npos)
    sample.Fail(std::string(kRgb) + "camera_model_name.txt",
                "camera model '" + model + "', expected Fisheye624");
  const std::vector<double> params =
      sample.Floats(std::string(kRgb) + "projection_params.pth", {15});
  const std::vector<double> radius =
      sample.Floats(std::string(kRgb) + "camera_valid_radius.pth", {1});
  const std::vector<double> T = sample.Floats(std::string(kRgb) + "t_device_camera.pth", {3, 4});
  const auto [width, height] = JpegSize(sample, std::string(kRgb) + "images_0.jpeg");
  for (const double p : params) {
    if (!std::isfinite(p)) sample.Fail(std::string(kRgb) + "projection_params.pth", "not finite");
  }
  geometry::CameraCalibration rgb;
  rgb.label = "camera-rgb";
  try {
    rgb.model = geometry::CameraModel::FromParams(geometry::CameraModelType::kFisheye624,
                                                  params,
                                                  width,
                                                  height,
                                                  radius[0],
                                                  kAriaRgbMaxSolidAngleRad);
  } catch (const std::exception& error) {
    sample.Fail(std::string(kRgb) + "projection_params.pth", error.what());
  }
  rgb.T_device_camera =
      Pose(sample, std::string(kRgb) + "t_device_camera.pth", T, 0, geometry::kMaxWorldCoordinateM);
  return rgb;
}

bool SameCamera(const geometry::CameraCalibration& a, const geometry::CameraCalibration& b) {
  return a.model.params() == b.model.params() && a.model.width() == b.model.width() &&
         a.model.height() == b.model.height() &&
         a.model.valid_radius_px() == b.model.valid_radius_px() &&
         a.T_device_camera.ToQt() == b.T_device_camera.ToQt();
}

// A sample's frames and per-frame visible points, before they are merged.
struct Frames {
  std::vector<TrajectoryPose> poses;
  struct Seen {
    std::array<float, 3> p;
    float inv_dist_std, dist_std;
  };
  std::vector<Seen> seen;  // every appearance in every frame
};

Frames ReadFrames(const RawSample& sample, double world_bound_m) {
  Frames out;
  const std::vector<int64_t> stamps = sample.Ints("mtd#capture_timestamps_ns.pth", {-1});
  const int64_t frames = static_cast<int64_t>(stamps.size());
  if (frames < 2) sample.Fail("mtd#capture_timestamps_ns.pth", "fewer than 2 frames");
  const std::vector<double> T = sample.Floats("mtd#ts_world_device.pth", {frames, 3, 4});
  const std::vector<double> g = sample.Floats("mtd#gravity_in_world.pth", {3});
  const Eigen::Vector3d gravity(g[0], g[1], g[2]);
  if (!geometry::IsPlausibleGravity(gravity))
    sample.Fail("mtd#gravity_in_world.pth", "norm outside [4.9, 19.6] m/s^2");
  for (int64_t f = 0; f < frames; ++f) {
    TrajectoryPose pose;
    const int64_t ns = stamps[f];
    pose.timestamp_us = ns >= 0 ? (ns + 500) / 1000 : -((500 - ns) / 1000);
    if (f > 0 && pose.timestamp_us <= out.poses.back().timestamp_us)
      sample.Fail("mtd#capture_timestamps_ns.pth", "timestamps do not increase");
    pose.T_world_device =
        Pose(sample, "mtd#ts_world_device.pth", T, static_cast<size_t>(12 * f), world_bound_m);
    pose.gravity_world = gravity;
    out.poses.push_back(pose);
  }

  const std::vector<int64_t> lengths = sample.Ints("msdpd#points_world_lengths.pth", {frames});
  const std::vector<double> xyz = sample.Floats("msdpd#points_world+stacked.pth", {-1, 3});
  const int64_t total = static_cast<int64_t>(xyz.size() / 3);
  const std::vector<double> inv = sample.Floats("msdpd#points_inv_dist_std+stacked.pth", {total});
  const std::vector<double> dist = sample.Floats("msdpd#points_dist_std+stacked.pth", {total});
  int64_t row = 0;
  for (int64_t f = 0; f < frames; ++f) {
    if (lengths[f] < 0 || lengths[f] > total - row)
      sample.Fail("msdpd#points_world_lengths.pth", "lengths do not add up to the stacked points");
    const bool empty_frame = lengths[f] == 1 && std::isnan(xyz[3 * row]) &&
                             std::isnan(xyz[3 * row + 1]) && std::isnan(xyz[3 * row + 2]);
    for (int64_t i = row; !empty_frame && i < row + lengths[f]; ++i) {
      const Eigen::Vector3d p(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
      if (!p.allFinite() || geometry::OutsideWorld(p, world_bound_m))
        sample.Fail("msdpd#points_world+stacked.pth",
                    "row " + std::to_string(i) + " is not finite or beyond the world bound of " +
                        std::to_string(world_bound_m) + " m (scene.world_bound_m)");
      if (!(inv[i] >= 0) || !(dist[i] >= 0) || !std::isfinite(inv[i]) || !std::isfinite(dist[i]))
        sample.Fail("msdpd#points_inv_dist_std+stacked.pth",
                    "row " + std::to_string(i) + ": inv_dist_std or dist_std not finite and >= 0");
      out.seen.push_back(
          {{static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())},
           static_cast<float>(inv[i]),
           static_cast<float>(dist[i])});
    }
    row += lengths[f];
  }
  if (row != total)
    sample.Fail("msdpd#points_world_lengths.pth", "lengths do not add up to the stacked points");
  return out;
}

// The mean over distinct values, accumulated as the Snippetizer merges duplicates.
// The EFM ground-truth boxes of one sample into `entities` (by uid).
void ReadGtBoxes(const RawSample& sample,
                 double world_bound_m,
                 std::map<int64_t, Entity>* entities) {
  constexpr char kPrefix[] = "gt_data#efm_gt+", kPoses[] = "+ts_world_object.pth";
  nlohmann::json gt;
  for (const auto& [field, bytes] : sample.fields) {
    if (field.rfind(kPrefix, 0) != 0 || field.size() < sizeof(kPoses) ||
        field.compare(field.size() - (sizeof(kPoses) - 1), sizeof(kPoses) - 1, kPoses) != 0)
      continue;
    const std::string base = field.substr(0, field.size() - (sizeof(kPoses) - 1)) + "+";
    const std::vector<int64_t> uids = sample.Ints(base + "instance_ids.pth", {-1});
    const int64_t n = static_cast<int64_t>(uids.size());
    const std::vector<double> dims = sample.Floats(base + "object_dimensions.pth", {n, 3});
    const std::vector<double> poses = sample.Floats(field, {n, 3, 4});
    // gt_data.json at the same path: efm_gt -> <timestamp> -> <camera> -> category_names.
    std::vector<std::string> names;
    if (gt.is_null()) {
      gt = nlohmann::json::parse(sample.Member("gt_data.json"), nullptr, false);
      if (gt.is_discarded()) sample.Fail("gt_data.json", "not JSON");
    }
    const std::string path = base.substr(sizeof(kPrefix) - 1);  // "<timestamp>+<camera>+"
    const size_t plus = path.find('+');
    const nlohmann::json* node = &gt;
    for (const std::string& key : {std::string("efm_gt"),
                                   path.substr(0, plus),
                                   path.substr(plus + 1, path.size() - plus - 2)}) {
      node = node->is_object() && node->contains(key) ? &(*node)[key] : nullptr;
      if (node == nullptr) break;
    }
    if (node != nullptr && node->is_object() && node->contains("category_names")) {
      const nlohmann::json& list = (*node)["category_names"];
      if (list.is_array() && static_cast<int64_t>(list.size()) == n &&
          std::all_of(
              list.begin(), list.end(), [](const nlohmann::json& v) { return v.is_string(); }))
        names = list.get<std::vector<std::string>>();
    }
    for (int64_t i = 0; i < n; ++i) {
      Entity entity;
      entity.uid = uids[i];
      entity.class_name = names.empty() ? "" : names[i];
      const Eigen::Vector3d size(dims[3 * i], dims[3 * i + 1], dims[3 * i + 2]);
      if (!size.allFinite() || !(size.array() > 0).all())
        sample.Fail(base + "object_dimensions.pth",
                    "object " + std::to_string(entity.uid) + ": a size that is not finite and > 0");
      entity.T_world_object =
          Pose(sample, field, poses, static_cast<size_t>(12 * i), world_bound_m);
      entity.box_in_object = Eigen::AlignedBox3d(-size / 2, size / 2);
      for (const Eigen::Vector3d& corner : entity.WorldCorners()) {
        if (geometry::OutsideWorld(corner, world_bound_m))
          sample.Fail(
              field,
              "object " + std::to_string(entity.uid) + "'s box: " +
                  geometry::OutsideWorldMessage(corner.cwiseAbs().maxCoeff(), world_bound_m));
      }
      const auto [seen, inserted] = entities->emplace(entity.uid, entity);
      if (!inserted &&
          ((seen->second.T_world_object.translation - entity.T_world_object.translation).norm() >
               0.01 ||
           (seen->second.box_in_object.sizes() - size).norm() > 0.01)) {
        sample.Fail(field,
                    "object " + std::to_string(entity.uid) +
                        " moves between samples; only static objects are read");
      }
    }
  }
}

struct Merged {
  std::set<std::pair<float, float>> values;  // distinct (inv_dist_std, dist_std)
  uint64_t uid = 0;                          // rank in (x, y, z) order, once all are seen
  void Mean(float* inv, float* dist) const {
    float n = 0;
    for (const auto& [i, d] : values) {
      n += 1;
      *inv = n == 1 ? i : *inv + (i - *inv) / n;
      *dist = n == 1 ? d : *dist + (d - *dist) / n;
    }
  }
};

}  // namespace

bool IsAtekDirectory(const std::string& directory) {
  return fs::is_regular_file(fs::path(directory) / "shards-0000.tar");
}

AtekShards ReadAtekShards(const std::string& directory, double world_bound_m) {
  std::vector<std::string> shards;
  for (const fs::directory_entry& entry : fs::directory_iterator(directory)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && name.rfind("shards-", 0) == 0 &&
        entry.path().extension() == ".tar")
      shards.push_back(entry.path().string());
  }
  std::sort(shards.begin(), shards.end());
  // Shard by shard, each sample reduced to its frames and camera as soon as it is complete, so
  // only one shard's bytes (8 samples of JPEGs and depth maps) are held at a time.
  AtekShards out;
  std::vector<Frames> frames;
  std::map<std::array<float, 3>, Merged> table;  // every point of every sample, by coordinates
  std::map<int64_t, Entity> entities;
  std::set<std::string> keys;
  std::string first_key;
  auto reduce = [&](const RawSample& sample) {
    const geometry::CameraCalibration rgb = RgbCalibration(sample);
    if (frames.empty()) {
      out.rgb = rgb;
      first_key = sample.key;
      const auto name = sample.fields.find("sequence_name.txt");
      if (name != sample.fields.end()) out.sequence_name = name->second;
    } else if (!SameCamera(rgb, out.rgb)) {
      sample.Fail(std::string(kRgb) + "projection_params.pth",
                  "a camera other than the first sample's (" + first_key + ")");
    }
    frames.push_back(ReadFrames(sample, world_bound_m));
    ReadGtBoxes(sample, world_bound_m, &entities);
    for (const Frames::Seen& s : frames.back().seen)
      table[s.p].values.insert({s.inv_dist_std, s.dist_std});
  };
  for (const std::string& shard : shards) {
    std::vector<RawSample> samples;
    for (auto& [name, bytes] : ReadTar(shard)) {
      // webdataset: the key is everything before the first '.'.
      const size_t dot = name.find('.');
      if (dot == std::string::npos || dot == 0)
        throw ParseError(shard, 0, name, "member without a key");
      const std::string key = name.substr(0, dot);
      if (samples.empty() || samples.back().key != key) {
        if (!keys.insert(key).second) throw ParseError(shard, 0, key, "sample key seen before");
        samples.push_back({shard, key, {}});
      }
      samples.back().fields[name.substr(dot + 1)] = std::move(bytes);
    }
    for (const RawSample& sample : samples) reduce(sample);
  }
  if (frames.empty()) throw ParseError(directory, "the ATEK shards hold no sample");
  for (auto& [p, merged] : table) {
    SemidensePoint point;
    point.uid = merged.uid = out.points.size();
    point.p_world = Eigen::Vector3d(p[0], p[1], p[2]);
    merged.Mean(&point.inv_dist_std, &point.dist_std);
    out.points.push_back(point);
  }

  const std::string scene_id = SceneIdOf(directory);
  std::map<int64_t, TrajectoryPose> poses;
  for (size_t s = 0; s < frames.size(); ++s) {
    Snippet snippet;
    snippet.scene_id = scene_id;
    snippet.index = static_cast<int>(s);
    for (const TrajectoryPose& pose : frames[s].poses) {
      snippet.timestamps_us.push_back(pose.timestamp_us);
      snippet.T_world_rig.push_back(pose.T_world_device);
      poses.emplace(pose.timestamp_us, pose);
    }
    snippet.gravity_world = *frames[s].poses.front().gravity_world;
    std::map<uint64_t, int32_t> appearances;  // by uid, so P_t is ordered by uid
    for (const Frames::Seen& seen : frames[s].seen) ++appearances[table.at(seen.p).uid];
    for (const auto& [uid, count] : appearances) {
      const SemidensePoint& point = out.points[uid];
      snippet.point_uids.push_back(uid);
      snippet.points_world.push_back(point.p_world.cast<float>());
      snippet.inv_dist_std.push_back(point.inv_dist_std);
      snippet.dist_std.push_back(point.dist_std);
      snippet.num_observations.push_back(count);
      snippet.occupancy_bounds.extend(point.p_world);
    }
    out.snippets.push_back(std::move(snippet));
  }
  for (auto& [stamp, pose] : poses) out.poses.push_back(pose);
  for (auto& [uid, entity] : entities) out.entities.push_back(std::move(entity));
  return out;
}

}  // namespace nbv::aria
