// SPDX-License-Identifier: Apache-2.0
#include "scene_gen/slam_simulator.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "util/errors.h"
#include "util/options_check.h"
#include "util/parallel.h"
#include "util/random.h"

namespace nbv::scene_gen {
namespace {

using Eigen::Vector3d;
using Eigen::Vector3f;

// Where a tracker locks on: texture on a surface (seen from the front, not grazing), a crease
// (seen from any side), or the outline of a curved surface (seen only while the surface turns
// away from the camera there).
enum class FeatureKind : uint8_t { kTexture, kCrease, kContour };

struct Feature {
  Vector3d position;
  Vector3f normal;  // the surface's (zero for creases)
  FeatureKind kind;
  uint64_t priority;
};

// Smooth 3D value noise in [0, 1]: the procedural texture painted on every surface.
double ValueNoise(const Vector3d& p) {
  const Eigen::Vector3d floor = p.array().floor();
  const Eigen::Vector3d f = p - floor;
  const Eigen::Vector3d w = f.array() * f.array() * (3.0 - 2.0 * f.array());
  auto lattice = [&](int dx, int dy, int dz) {
    uint64_t key =
        static_cast<uint64_t>(static_cast<int64_t>(floor.x()) + dx) * 0x9E3779B97F4A7C15ull ^
        static_cast<uint64_t>(static_cast<int64_t>(floor.y()) + dy) * 0xC2B2AE3D27D4EB4Full ^
        static_cast<uint64_t>(static_cast<int64_t>(floor.z()) + dz) * 0x165667B19E3779F9ull;
    return static_cast<double>(Rng::SplitMix64(&key) >> 11) * 0x1.0p-53;
  };
  double value = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const int dx = corner & 1, dy = (corner >> 1) & 1, dz = (corner >> 2) & 1;
    value += lattice(dx, dy, dz) * (dx ? w.x() : 1 - w.x()) * (dy ? w.y() : 1 - w.y()) *
             (dz ? w.z() : 1 - w.z());
  }
  return value;
}

// Probability that a tracker finds a corner at p: high where the texture changes fast.
double TextureStrength(const Vector3d& p, double frequency) {
  constexpr double kStep = 0.05;
  const Vector3d q = p * frequency;
  const double centre = ValueNoise(q);
  const Vector3d gradient(ValueNoise(q + Vector3d(kStep, 0, 0)) - centre,
                          ValueNoise(q + Vector3d(0, kStep, 0)) - centre,
                          ValueNoise(q + Vector3d(0, 0, kStep)) - centre);
  return std::min(1.0, 2.5 * gradient.norm() / kStep);
}

std::vector<Feature> SampleFeatures(const MeshBuilder& geometry,
                                    const SlamOptions& options,
                                    Rng* rng) {
  const geometry::TriangleMesh& mesh = geometry.mesh();
  const double density[kNumMaterials] = {options.wall_density_per_m2,
                                         options.floor_density_per_m2,
                                         options.ceiling_density_per_m2,
                                         options.furniture_density_per_m2,
                                         options.clutter_density_per_m2};
  const double frequency[kNumMaterials] = {1.5, 3.0, 1.0, 6.0, 10.0};  // texture features per metre
  std::vector<Feature> features;
  for (size_t f = 0; f < mesh.num_faces(); ++f) {
    const int material = static_cast<int>(geometry.face_materials()[f]);
    const double expected = mesh.FaceArea(f) * density[material];
    const int count =
        static_cast<int>(expected) + (rng->Bernoulli(expected - std::floor(expected)) ? 1 : 0);
    const Vector3d a = mesh.vertices[mesh.faces[f][0]].cast<double>();
    const Vector3d b = mesh.vertices[mesh.faces[f][1]].cast<double>();
    const Vector3d c = mesh.vertices[mesh.faces[f][2]].cast<double>();
    const Vector3f normal = (b - a).cross(c - a).normalized().cast<float>();
    for (int k = 0; k < count; ++k) {
      double u = rng->Uniform(), v = rng->Uniform();
      if (u + v > 1) {
        u = 1 - u;
        v = 1 - v;
      }
      const Vector3d p = a + u * (b - a) + v * (c - a);
      if (!rng->Bernoulli(TextureStrength(p, frequency[material]))) continue;
      features.push_back({p, normal, FeatureKind::kTexture, rng->NextU64()});
    }
  }
  for (const FeatureEdge& edge : geometry.feature_edges()) {
    const double length = (edge.b - edge.a).norm();
    const int count = static_cast<int>(length / options.edge_spacing_m);
    for (int k = 0; k < count; ++k) {
      const double s = (k + rng->Uniform()) / std::max(count, 1);
      features.push_back(
          {edge.a + s * (edge.b - edge.a), Vector3f::Zero(), FeatureKind::kCrease, rng->NextU64()});
    }
  }
  for (const SmoothFace& smooth : geometry.smooth_faces()) {
    const double expected = mesh.FaceArea(smooth.face) * options.contour_density_per_m2;
    const int count =
        static_cast<int>(expected) + (rng->Bernoulli(expected - std::floor(expected)) ? 1 : 0);
    const auto& face = mesh.faces[smooth.face];
    for (int k = 0; k < count; ++k) {
      double u = rng->Uniform(), v = rng->Uniform();
      if (u + v > 1) {
        u = 1 - u;
        v = 1 - v;
      }
      const Vector3d p = (1 - u - v) * mesh.vertices[face[0]].cast<double>() +
                         u * mesh.vertices[face[1]].cast<double>() +
                         v * mesh.vertices[face[2]].cast<double>();
      const Vector3f normal = ((1 - u - v) * smooth.corner_normals[0] +
                               u * smooth.corner_normals[1] + v * smooth.corner_normals[2])
                                  .normalized();
      features.push_back({p, normal, FeatureKind::kContour, rng->NextU64()});
    }
  }
  return features;
}

struct RawObservation {
  uint32_t feature;
  uint16_t camera;
};

// Every (feature, camera) that frame `frame` could track: in view, in range, not grazing,
// unoccluded and detected.
std::vector<RawObservation> ObserveFrame(const std::vector<Feature>& features,
                                         const geometry::MeshRaycaster& raycaster,
                                         const DeviceFrame& frame,
                                         int frame_index,
                                         const std::vector<geometry::CameraCalibration>& cameras,
                                         const SlamOptions& options,
                                         uint64_t seed) {
  std::vector<RawObservation> observed;
  const double range2 = options.max_range_m * options.max_range_m;
  const double min_cos_incidence = std::cos(options.max_incidence_deg * M_PI / 180.0);
  const double max_cos_contour = std::sin(options.contour_band_deg * M_PI / 180.0);
  for (size_t c = 0; c < cameras.size(); ++c) {
    const geometry::Rigid3d T_world_camera = frame.T_world_device * cameras[c].T_device_camera;
    const geometry::Rigid3d T_camera_world = T_world_camera.Inverse();
    const Vector3d centre = T_world_camera.translation;
    const Vector3d axis = T_world_camera.RotationMatrix().col(2);
    // A quick cone test before projecting; pinhole models have no solid angle (0): in front.
    const double max_angle = cameras[c].model.max_solid_angle_rad();
    const double min_cos_axis = max_angle > 0 ? std::cos(max_angle) : 0.0;
    for (size_t i = 0; i < features.size(); ++i) {
      const Vector3d ray = features[i].position - centre;
      const double distance2 = ray.squaredNorm();
      if (distance2 > range2 || distance2 < 1e-4) continue;
      const double distance = std::sqrt(distance2);
      if (ray.dot(axis) < min_cos_axis * distance) continue;
      const double facing = -features[i].normal.cast<double>().dot(ray);  // cos * distance
      if (features[i].kind == FeatureKind::kTexture &&
          std::abs(facing) < min_cos_incidence * distance) {
        continue;
      }
      if (features[i].kind == FeatureKind::kContour &&
          (facing < 0 || facing > max_cos_contour * distance)) {
        continue;
      }
      uint64_t key = DeriveSeed(DeriveSeed(seed, i), static_cast<uint64_t>(frame_index) * 8 + c);
      if (static_cast<double>(key >> 11) * 0x1.0p-53 >= options.detection_probability) continue;
      if (!cameras[c].model.Project(T_camera_world * features[i].position)) continue;
      const Vector3f direction = (ray / distance).cast<float>();
      // Stop short so that the feature's own surface does not count as an occluder.
      if (raycaster.Occluded(
              centre.cast<float>(), direction, 0.0f, static_cast<float>(distance * 0.99 - 0.005)))
        continue;
      observed.push_back({static_cast<uint32_t>(i), static_cast<uint16_t>(c)});
    }
  }
  return observed;
}

// Number of frames a feature stays tracked once found: min_observations plus an exponential
// tail, so that most tracks are short and a few long, as in real semi-dense maps.
int TrackLength(uint64_t seed, size_t feature, const SlamOptions& options) {
  Rng rng(DeriveSeed(seed ^ 0x7AC4ull, feature));
  const double extra =
      -std::log(1.0 - rng.Uniform()) * (options.mean_track_length - options.min_observations);
  return std::min(options.min_observations + static_cast<int>(extra), 60);
}

}  // namespace

bool SlamOptions::Check(std::string* error) const {
  return OptionsCheck("SlamOptions", error)
      .Require(max_range_m > 0, "max_range_m", "max_range_m > 0", max_range_m)
      .Require(detection_probability > 0 && detection_probability <= 1,
               "detection_probability",
               "0 < p <= 1",
               detection_probability)
      .Require(max_observations_per_image >= 1,
               "max_observations_per_image",
               ">= 1",
               max_observations_per_image)
      .Require(min_observations >= 2, "min_observations", "min_observations >= 2", min_observations)
      .Require(mean_track_length >= min_observations,
               "mean_track_length",
               "mean_track_length >= min_observations",
               mean_track_length)
      .Require(edge_spacing_m > 0, "edge_spacing_m", "edge_spacing_m > 0", edge_spacing_m)
      .Require(contour_density_per_m2 >= 0,
               "contour_density_per_m2",
               "contour_density_per_m2 >= 0",
               contour_density_per_m2)
      .Require(contour_band_deg > 0 && contour_band_deg < 90,
               "contour_band_deg",
               "0 < contour_band_deg < 90",
               contour_band_deg)
      .Require(bearing_std_rad > 0, "bearing_std_rad", "bearing_std_rad > 0", bearing_std_rad)
      .Require(max_inv_dist_std > 0, "max_inv_dist_std", "max_inv_dist_std > 0", max_inv_dist_std)
      .Require(num_threads >= 1, "num_threads", "num_threads >= 1", num_threads)
      .ok();
}

SlamResult SimulateSlam(const MeshBuilder& geometry,
                        const geometry::MeshRaycaster& raycaster,
                        const std::vector<DeviceFrame>& frames,
                        const std::vector<geometry::CameraCalibration>& cameras,
                        const SlamOptions& options,
                        uint64_t seed) {
  std::string error;
  if (!options.Check(&error)) throw ConfigError(error);
  Rng rng(seed);
  const std::vector<Feature> features = SampleFeatures(geometry, options, &rng);

  // Per-frame visibility, in parallel; each frame's result depends only on its inputs.
  std::vector<std::vector<RawObservation>> per_frame(frames.size());
  ParallelFor(frames.size(), options.num_threads, [&](size_t f) {
    per_frame[f] =
        ObserveFrame(features, raycaster, frames[f], static_cast<int>(f), cameras, options, seed);
  });

  // Tracking, in frame order: each image keeps its max_observations_per_image preferred
  // candidates among the features whose track is not over yet.
  std::vector<int> remaining(features.size());
  for (size_t i = 0; i < features.size(); ++i) remaining[i] = TrackLength(seed, i, options);
  std::vector<std::vector<std::pair<uint32_t, uint16_t>>> tracks(
      features.size());  // (frame, camera)
  for (size_t f = 0; f < frames.size(); ++f) {
    for (uint16_t camera = 0; camera < cameras.size(); ++camera) {
      std::vector<std::pair<uint64_t, uint32_t>> candidates;  // (priority, feature)
      for (const RawObservation& o : per_frame[f]) {
        if (o.camera == camera && remaining[o.feature] > 0)
          candidates.push_back({features[o.feature].priority, o.feature});
      }
      if (static_cast<int>(candidates.size()) > options.max_observations_per_image) {
        std::nth_element(candidates.begin(),
                         candidates.begin() + options.max_observations_per_image,
                         candidates.end());
        candidates.resize(options.max_observations_per_image);
      }
      for (const auto& [priority, feature] : candidates) {
        --remaining[feature];
        tracks[feature].push_back({static_cast<uint32_t>(f), camera});
      }
    }
  }

  SlamResult result;
  result.candidate_features = static_cast<int64_t>(features.size());
  for (const geometry::CameraCalibration& camera : cameras)
    result.observations.camera_serials.push_back(camera.serial_number);
  for (size_t i = 0; i < features.size(); ++i) {
    const auto& track = tracks[i];
    if (static_cast<int>(track.size()) < options.min_observations) continue;
    std::vector<Vector3d> centres;
    for (const auto& [frame, camera] : track) {
      centres.push_back(
          (frames[frame].T_world_device * cameras[camera].T_device_camera).translation);
    }
    double baseline = 0;
    for (const Vector3d& centre : centres)
      baseline = std::max(baseline, (centre - centres.front()).norm());
    if (baseline < options.min_baseline_m) continue;
    // Least-squares triangulation: the bearings to the point change by (offset across the ray) x
    // (inverse depth), so the inverse depth's standard error is the bearing noise over the root
    // sum of squared camera offsets across the mean ray. Long tracks with wide parallax are
    // certain, short or head-on ones are not, and depth error grows with distance squared.
    Vector3d mean_centre = Vector3d::Zero();
    for (const Vector3d& centre : centres) mean_centre += centre;
    mean_centre /= static_cast<double>(centres.size());
    const Vector3d mean_ray = features[i].position - mean_centre;
    const double distance = mean_ray.norm();
    const Vector3d along = mean_ray / distance;
    double spread2 = 0;
    for (const Vector3d& centre : centres) {
      const Vector3d offset = centre - mean_centre;
      spread2 += (offset - offset.dot(along) * along).squaredNorm();
    }
    const double inv_dist_std = options.bearing_std_rad / std::sqrt(spread2);
    if (!(inv_dist_std <= options.max_inv_dist_std)) continue;
    const double dist_std = inv_dist_std * distance * distance;
    const double lateral_std =
        options.bearing_std_rad * distance / std::sqrt(static_cast<double>(centres.size()));

    Rng noise(DeriveSeed(seed ^ 0x5EED5EEDull, i));
    const Vector3d across = along.unitOrthogonal();
    const Vector3d position = features[i].position + noise.Normal(0.0, dist_std) * along +
                              noise.Normal(0.0, lateral_std) * across +
                              noise.Normal(0.0, lateral_std) * along.cross(across);
    std::vector<aria::Observations::Row> rows;
    for (const auto& [frame, camera] : track) {
      const geometry::Rigid3d T_camera_world =
          (frames[frame].T_world_device * cameras[camera].T_device_camera).Inverse();
      const std::optional<Eigen::Vector2d> uv =
          cameras[camera].model.Project(T_camera_world * position);
      if (!uv) continue;
      aria::Observations::Row row;
      row.uid = i + 1;
      row.timestamp_us = frames[frame].timestamp_us;
      row.camera = camera;
      // Pixel noise stays inside the image: a tracker reports only detections in it (and the
      // observation reader refuses pixels outside the camera's image).
      const geometry::CameraModel& model = cameras[camera].model;
      row.u = static_cast<float>(std::clamp(
          uv->x() + noise.Normal(0.0, options.pixel_noise_px), -0.5, model.width() - 0.5));
      row.v = static_cast<float>(std::clamp(
          uv->y() + noise.Normal(0.0, options.pixel_noise_px), -0.5, model.height() - 0.5));
      rows.push_back(row);
    }
    if (static_cast<int>(rows.size()) < options.min_observations) continue;
    aria::SemidensePoint point;
    point.uid = i + 1;
    point.p_world = position;
    point.dist_std = static_cast<float>(dist_std);
    point.inv_dist_std = static_cast<float>(inv_dist_std);
    result.points.push_back(point);
    result.observations.rows.insert(result.observations.rows.end(), rows.begin(), rows.end());
  }
  std::sort(result.observations.rows.begin(),
            result.observations.rows.end(),
            [](const auto& a, const auto& b) {
              return std::tie(a.timestamp_us, a.uid, a.camera) <
                     std::tie(b.timestamp_us, b.uid, b.camera);
            });
  return result;
}

}  // namespace nbv::scene_gen
