// SPDX-License-Identifier: Apache-2.0
#include "vin/features/vin_features.h"

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <unordered_map>

#include "geometry/rig_frames.h"
#include "util/atomic_file.h"
#include "util/errors.h"
#include "util/hash.h"
#include "util/npy.h"
#include "util/options_check.h"
#include "util/parallel.h"

namespace nbv::vin {
namespace {

// Four lanes of float or int (GCC and Clang vector extensions: SSE2 on x86-64, NEON on ARM).
using Float4 = float __attribute__((vector_size(16)));
using Int4 = int __attribute__((vector_size(16)));

// A view: the cone of half angle below 90 deg around a unit axis from an apex, out to a range.
struct ViewCone {
  Eigen::Vector3d apex, axis;
  double cos_half = 0, sin_half = 0;
  double range = std::numeric_limits<double>::infinity();
};

// Where a sphere lies relative to a view, decided with a margin far above rounding, so that
// kInside and kOutside hold for every point of the sphere whatever the per-point test rounds to.
enum class SphereInView { kOutside, kInside, kStraddles };

SphereInView ClassifySphere(const ViewCone& view, const Eigen::Vector3d& centre, double radius) {
  constexpr double kMargin = 1e-6;  // m and cosine; per-point tests round at ~1e-15
  const Eigen::Vector3d to_centre = centre - view.apex;
  const double distance = to_centre.norm();
  if (distance <= radius + kMargin) return SphereInView::kStraddles;
  if (distance - radius > view.range + kMargin) return SphereInView::kOutside;
  // The sphere spans the angles [angle - a, angle + a] from the axis, sin a = radius / distance;
  // with the half angle below 90 deg, angle + a stays below 180 deg, where cos is monotone.
  const double sin_a = radius / distance, cos_a = std::sqrt(1.0 - sin_a * sin_a);
  const double cos_angle = to_centre.dot(view.axis) / distance;
  if (cos_angle < view.cos_half * cos_a - view.sin_half * sin_a - kMargin)
    return SphereInView::kOutside;
  const bool in_cone =
      sin_a < view.sin_half && cos_angle > view.cos_half * cos_a + view.sin_half * sin_a + kMargin;
  return in_cone && distance + radius < view.range - kMargin ? SphereInView::kInside
                                                             : SphereInView::kStraddles;
}

// Half angle of a cone around the optical axis that holds every ray ProjectPoints can accept: a
// pinhole's widest is at a corner of its [0, W] x [0, H] image; a fisheye accepts nothing beyond
// its solid angle.
double ViewConeHalfAngle(const geometry::CameraModel& camera) {
  if (camera.type() == geometry::CameraModelType::kFisheye624) return camera.max_solid_angle_rad();
  double widest = 0;
  for (const double u : {0.0, static_cast<double>(camera.width())}) {
    for (const double v : {0.0, static_cast<double>(camera.height())}) {
      const Eigen::Vector3d ray = camera.Unproject(Eigen::Vector2d(u, v));
      widest = std::max(widest, std::atan2(ray.head<2>().norm(), ray.z()));
    }
  }
  return widest;
}

// Points grouped by cubic cell, each group with a bounding sphere: one view test per group tells a
// candidate which points cannot project into its image (ProjectPoints' may_be_valid).
class PointCells {
 public:
  PointCells(const std::vector<Eigen::Vector3f>& points, double cell_m) {
    // Ids in order of first appearance: they do not depend on hashing.
    struct CellHash {
      size_t operator()(const std::array<int64_t, 3>& key) const {
        uint64_t hash = 0;
        for (const int64_t k : key) hash = HashCombine(hash, static_cast<uint64_t>(k));
        return static_cast<size_t>(hash);
      }
    };
    std::unordered_map<std::array<int64_t, 3>, uint32_t, CellHash> cell_ids;
    std::vector<Eigen::AlignedBox3d> boxes;
    cell_of_point_.reserve(points.size());
    for (const Eigen::Vector3f& point : points) {
      const Eigen::Vector3d p = point.cast<double>();
      // Non-finite points get a cell of their own; ProjectPoints skips them before the flag.
      // Cell indices are clamped so that absurd coordinates stay within int64.
      auto cell = [cell_m](double x) {
        return static_cast<int64_t>(std::clamp(std::floor(x / cell_m), -1e15, 1e15));
      };
      const std::array<int64_t, 3> key =
          p.allFinite() ? std::array<int64_t, 3>{cell(p.x()), cell(p.y()), cell(p.z())}
                        : std::array<int64_t, 3>{INT64_MAX, INT64_MAX, INT64_MAX};
      const auto [it, added] = cell_ids.emplace(key, static_cast<uint32_t>(boxes.size()));
      if (added) boxes.emplace_back();
      if (p.allFinite()) boxes[it->second].extend(p);
      cell_of_point_.push_back(it->second);
    }
    for (const Eigen::AlignedBox3d& box : boxes) {
      centres_.push_back(box.isEmpty() ? Eigen::Vector3d(Eigen::Vector3d::Zero())
                                       : Eigen::Vector3d(box.center()));
      radii_.push_back(box.isEmpty() ? 0.0 : 0.5 * box.diagonal().norm());
    }
  }

  // 0 for the points of every cell whose sphere lies outside the view, 1 for the others.
  std::vector<uint8_t> MayBeInView(const ViewCone& view) const {
    std::vector<uint8_t> cell_may_be_in(centres_.size());
    for (size_t c = 0; c < centres_.size(); ++c)
      cell_may_be_in[c] = ClassifySphere(view, centres_[c], radii_[c]) != SphereInView::kOutside;
    std::vector<uint8_t> flags(cell_of_point_.size());
    for (size_t i = 0; i < flags.size(); ++i) flags[i] = cell_may_be_in[cell_of_point_[i]];
    return flags;
  }

 private:
  std::vector<uint32_t> cell_of_point_;
  std::vector<Eigen::Vector3d> centres_;
  std::vector<double> radii_;
};

// Marks the voxels that the march from origin towards each point it faces passes before the
// point's own voxel, in steps of half a voxel (ComputeSceneField's free space).
void CarveFrom(const Eigen::Vector3d origin,
               const Eigen::Vector3d forward,
               const std::vector<Eigen::Vector3d>& points_voxel,
               const int n,
               const double half_extent_m,
               const double range_m,
               uint8_t* const observed) {
  const double voxel = 2.0 * half_extent_m / n;  // as VoxelIndices
  const double step = 0.5 * voxel;
  for (const Eigen::Vector3d& p : points_voxel) {
    const Eigen::Vector3d ray = p - origin;
    const double length = ray.norm();
    if (length > range_m || length < 1e-6 || ray.dot(forward) <= 0) continue;
    int px = -1, py = -1, pz = -1;  // read only when point_inside
    const bool point_inside = VoxelIndices(p, n, half_extent_m, &px, &py, &pz);
    const int steps = static_cast<int>(length / step);
    // Only the steps within one step of the cube can land in it: clip the march to the cube
    // grown by a step (slabs), far beyond rounding, and test only those steps.
    double t_in = 0, t_out = length;
    const Eigen::Vector3d direction = ray / length;
    for (int axis = 0; axis < 3; ++axis) {
      const double low = (axis == 1 ? 0.0 : -half_extent_m) - step,
                   high = (axis == 1 ? 2.0 * half_extent_m : half_extent_m) + step;
      if (std::abs(direction[axis]) < 1e-12) {
        if (origin[axis] < low || origin[axis] > high) t_in = t_out + 1;
        continue;
      }
      const double a = (low - origin[axis]) / direction[axis],
                   b = (high - origin[axis]) / direction[axis];
      t_in = std::max(t_in, std::min(a, b));
      t_out = std::min(t_out, std::max(a, b));
    }
    if (t_in > t_out) continue;
    const int first_step = std::max(0, static_cast<int>(std::floor(t_in / step)));
    const int last_step = std::min(steps - 1, static_cast<int>(std::ceil(t_out / step)));
    // Step k's voxel coordinates are affine in k, a + k b (offset by kFloorOffset, so that
    // truncation is floor: the tested steps lie within a voxel of the cube). Evaluated so in
    // float, four steps at a time, they lie within 3e-4 voxels of VoxelOf(origin + ray * (k * step
    // / length))'s while |a| + |k b| < 1000 voxels (five roundings at 2^-24 relative). Where no
    // integer lies within kUndecided of a step's three coordinates, their floors are VoxelOf's
    // indices; the other steps (~0.6 %) take VoxelOf's own arithmetic, and so do all steps of a
    // ray that reaches beyond 1000 voxels (a grid of over ~300 voxels per side).
    constexpr int kFloorOffset = 8;
    constexpr float kUndecided = 1e-3f;
    const float ax = static_cast<float>((origin.x() + half_extent_m) / voxel + kFloorOffset),
                ay = static_cast<float>(origin.y() / voxel + kFloorOffset),
                az = static_cast<float>((origin.z() + half_extent_m) / voxel + kFloorOffset);
    const Eigen::Vector3d b_double = ray * (step / length / voxel);
    const float bx = static_cast<float>(b_double.x()), by = static_cast<float>(b_double.y()),
                bz = static_cast<float>(b_double.z());
    // Step k with VoxelOf's arithmetic: marks its voxel; true at the point's own (the march ends).
    auto exact_step = [&](int k) {
      const double t = static_cast<double>(k) * step / length;
      int x, y, z;
      if (!VoxelIndicesOfCoordinates((origin.x() + ray.x() * t + half_extent_m) / voxel,
                                     (origin.y() + ray.y() * t) / voxel,
                                     (origin.z() + ray.z() * t + half_extent_m) / voxel,
                                     n,
                                     &x,
                                     &y,
                                     &z)) {
        return false;
      }
      if (point_inside && x == px && y == py && z == pz) return true;
      observed[(static_cast<size_t>(z) * n + y) * n + x] = 1;
      return false;
    };
    const double reach = std::max({std::abs(ax), std::abs(ay), std::abs(az)}) +
                         (last_step + 1.0) * b_double.cwiseAbs().maxCoeff();
    if (!(reach < 1000)) {
      for (int k = first_step; k <= last_step; ++k) {
        if (exact_step(k)) break;
      }
      continue;
    }
    for (int first = first_step; first <= last_step; first += 4) {
      const float k = static_cast<float>(first);
      const Float4 ks = Float4{k, k + 1, k + 2, k + 3};
      const Float4 vx = ax + ks * bx, vy = ay + ks * by, vz = az + ks * bz;
      const Int4 x = __builtin_convertvector(vx - kUndecided, Int4),
                 y = __builtin_convertvector(vy - kUndecided, Int4),
                 z = __builtin_convertvector(vz - kUndecided, Int4);
      const Int4 undecided = (x != __builtin_convertvector(vx + kUndecided, Int4)) |
                             (y != __builtin_convertvector(vy + kUndecided, Int4)) |
                             (z != __builtin_convertvector(vz + kUndecided, Int4)) |
                             (vx - kUndecided <= 0) | (vy - kUndecided <= 0) |
                             (vz - kUndecided <= 0);
      const Int4 ix = x - kFloorOffset, iy = y - kFloorOffset, iz = z - kFloorOffset;
      const Int4 inside = (ix >= 0) & (iy >= 0) & (iz >= 0) & (ix < n) & (iy < n) & (iz < n);
      const Int4 cell = (iz * n + iy) * n + ix;
      const Int4 at_point = (ix == px) & (iy == py) & (iz == pz);
      const int lanes = std::min(4, last_step - first + 1);
      bool reached_point = false;
      for (int lane = 0; lane < lanes && !reached_point; ++lane) {
        if (undecided[lane]) {
          reached_point = exact_step(first + lane);
        } else if (inside[lane]) {
          reached_point = point_inside && at_point[lane];
          if (!reached_point) observed[cell[lane]] = 1;
        }
      }
      if (reached_point) break;
    }
  }
}

}  // namespace

bool FeatureOptions::Check(std::string* error) const {
  OptionsCheck check("FeatureOptions", error);
  // At most 1024 voxels per side: the march's four-lane voxel indices are 32-bit ints.
  check
      .Require(
          grid_size >= 2 && grid_size <= 1024, "grid_size", "2 <= grid_size <= 1024", grid_size)
      .Require(half_extent_m > 0, "half_extent_m", "half_extent_m > 0", half_extent_m)
      .Require(semidense_grid >= 1 && pool_grid >= 1,
               "semidense_grid, pool_grid",
               "both >= 1",
               semidense_grid,
               pool_grid)
      .Require(max_points >= 1, "max_points", "max_points >= 1", max_points)
      .Require(num_threads >= 1, "num_threads", "num_threads >= 1", num_threads)
      .Require(carve_frame_stride >= 1, "carve_frame_stride", ">= 1", carve_frame_stride)
      .Require(std::isfinite(carve_range_m) && carve_range_m > 0,
               "carve_range_m",
               "finite, > 0",
               carve_range_m)
      .Require(view_half_angle_deg > 0 && view_half_angle_deg < 90,
               "view_half_angle_deg",
               "0 < angle < 90",
               view_half_angle_deg)
      .Require(max_observations > 0 && max_inv_dist_std > 0,
               "max_observations, max_inv_dist_std",
               "both > 0",
               max_observations,
               max_inv_dist_std);
  return check.ok();
}

geometry::Rigid3d VoxelFrame(const geometry::Rigid3d& T_world_last_rgb,
                             const Eigen::Vector3d& world_up) {
  const Eigen::Matrix3d luf =
      geometry::GravityAlign(geometry::RotateYawCw90(T_world_last_rgb), world_up).RotationMatrix();
  Eigen::Matrix3d voxel;
  voxel.col(0) = luf.col(0);   // left
  voxel.col(1) = luf.col(2);   // forward
  voxel.col(2) = -luf.col(1);  // down
  return geometry::Rigid3d(voxel, T_world_last_rgb.translation);
}

bool SceneField::VoxelOf(const Eigen::Vector3d& p, int* x, int* y, int* z) const {
  return VoxelIndices(p, size, half_extent_m, x, y, z);
}

std::vector<Eigen::Vector3d> SceneField::PooledCellCentres(int pool_grid) const {
  const double half = half_extent_m, coarse = 2.0 * half / pool_grid;
  std::vector<Eigen::Vector3d> centres;
  centres.reserve(static_cast<size_t>(pool_grid) * pool_grid * pool_grid);
  for (int z = 0; z < pool_grid; ++z) {
    for (int y = 0; y < pool_grid; ++y) {
      for (int x = 0; x < pool_grid; ++x)
        centres.emplace_back(
            -half + (x + 0.5) * coarse, (y + 0.5) * coarse, -half + (z + 0.5) * coarse);
    }
  }
  return centres;
}

Eigen::Vector3d SceneField::VoxelCentre(int x, int y, int z) const {
  const double voxel = 2.0 * half_extent_m / size;
  return Eigen::Vector3d(
      -half_extent_m + (x + 0.5) * voxel, (y + 0.5) * voxel, -half_extent_m + (z + 0.5) * voxel);
}

double SceneField::Sample(int channel, const Eigen::Vector3d& p_world) const {
  const Eigen::Vector3d p = T_world_voxel.Inverse() * p_world;
  const double voxel = 2.0 * half_extent_m / size;
  // Continuous voxel coordinates of the point, relative to voxel centres.
  const Eigen::Vector3d f((p.x() + half_extent_m) / voxel - 0.5,
                          p.y() / voxel - 0.5,
                          (p.z() + half_extent_m) / voxel - 0.5);
  if (!(f.minCoeff() >= -0.5 && f.maxCoeff() <= size - 0.5)) return 0.0;
  const Eigen::Vector3d clamped = f.cwiseMax(0.0).cwiseMin(size - 1.0);
  const int x0 = std::min(size - 2, static_cast<int>(clamped.x())),
            y0 = std::min(size - 2, static_cast<int>(clamped.y())),
            z0 = std::min(size - 2, static_cast<int>(clamped.z()));
  const Eigen::Vector3d t = clamped - Eigen::Vector3d(x0, y0, z0);
  double value = 0;
  for (int corner = 0; corner < 8; ++corner) {
    const int dx = corner & 1, dy = (corner >> 1) & 1, dz = (corner >> 2) & 1;
    value += at(channel, x0 + dx, y0 + dy, z0 + dz) * (dx ? t.x() : 1 - t.x()) *
             (dy ? t.y() : 1 - t.y()) * (dz ? t.z() : 1 - t.z());
  }
  return value;
}

void RegisterParameters(FeatureOptions* options, ParameterSet* parameters) {
  parameters->Add("vin.external_field_dir",
                  &options->external_field_dir,
                  "read each snippet's scene field from DIR/<scene_id>/<index>_field.{npy,json} "
                  "instead of computing it");
  parameters->Add("vin.num_threads",
                  &options->num_threads,
                  "threads of the feature computation (same results for any count)");
}

SceneField ComputeSceneField(const aria::Snippet& snippet, const FeatureOptions& options) {
  std::string error;
  if (!options.Check(&error)) throw ConfigError(error);
  if (snippet.T_world_rig.empty())
    throw ConfigError("ComputeSceneField: snippet " + snippet.scene_id + "/" +
                      std::to_string(snippet.index) + " has no frames");
  SceneField field;
  field.size = options.grid_size;
  field.half_extent_m = options.half_extent_m;
  field.T_world_voxel =
      VoxelFrame(snippet.last_T_world_rgb(), geometry::UpFromGravity(snippet.gravity_world));
  const int n = field.size;
  const size_t cells = static_cast<size_t>(n) * n * n;
  field.channels.assign(kNumSceneChannels * cells, 0.0f);
  auto index = [n](int x, int y, int z) { return (static_cast<size_t>(z) * n + y) * n + x; };
  float* occupied = &field.channels[kOccupiedByPoints * cells];
  std::vector<int> counts(cells, 0);
  std::vector<uint8_t> observed(cells, 0);
  const geometry::Rigid3d T_voxel_world = field.T_world_voxel.Inverse();
  std::vector<Eigen::Vector3d> points_voxel;
  points_voxel.reserve(snippet.num_points());
  for (size_t i = 0; i < snippet.num_points(); ++i) {
    points_voxel.push_back(T_voxel_world * snippet.points_world[i].cast<double>());
    int x, y, z;
    if (!field.VoxelOf(points_voxel.back(), &x, &y, &z)) continue;
    occupied[index(x, y, z)] = 1.0f;
  }
  // Observation counts, as EVL's: how many of the snippet's frames have the voxel centre within
  // range and field of view (no occlusion test; the carving below is occlusion-aware).
  const double min_cos = std::cos(options.view_half_angle_deg * M_PI / 180.0);
  const double min_cos2 = min_cos * min_cos, range2 = options.carve_range_m * options.carve_range_m;
  std::vector<Eigen::Vector3d> origins, forwards;
  for (const geometry::Rigid3d& pose : snippet.T_world_rig) {
    origins.push_back(T_voxel_world * pose.translation);
    forwards.push_back(T_voxel_world.rotation * pose.RotationMatrix().col(2));
  }
  // Voxels go in blocks, split in eight while a block straddles a frame's view: a block whose
  // bounding sphere lies inside (or outside) the frame's cone and range by a margin far above
  // rounding gets that frame's count (or not) at once, so per-voxel tests run only next to the
  // cone's surface. The same counts as testing every voxel (tested).
  auto sees = [&](const Eigen::Vector3d& centre, size_t f) {
    // length <= range and ray . forward >= cos(angle) length, without the square root.
    const Eigen::Vector3d ray = centre - origins[f];
    const double squared = ray.squaredNorm(), along = ray.dot(forwards[f]);
    return squared <= range2 && along >= 0 && along * along >= min_cos2 * squared;
  };
  std::vector<ViewCone> views(origins.size());
  for (size_t f = 0; f < origins.size(); ++f) {
    views[f] = {origins[f], forwards[f], min_cos, std::sqrt(1.0 - min_cos2), options.carve_range_m};
  }
  constexpr int kBlock = 8, kFinestBlock = 2;
  auto count_block = [&](auto&& self, const Eigen::Vector3i& first, int extent, size_t f) -> void {
    const Eigen::Vector3i last = (first.array() + extent - 1).min(n - 1).matrix();
    const Eigen::Vector3d low = field.VoxelCentre(first.x(), first.y(), first.z()),
                          high = field.VoxelCentre(last.x(), last.y(), last.z());
    const SphereInView in_view =
        ClassifySphere(views[f], 0.5 * (low + high), 0.5 * (high - low).norm());
    if (in_view == SphereInView::kOutside) return;
    if (in_view == SphereInView::kStraddles && extent > kFinestBlock) {
      const int half = extent / 2;
      for (int child = 0; child < 8; ++child) {
        const Eigen::Vector3i offset(
            (child & 1) * half, ((child >> 1) & 1) * half, (child >> 2) * half);
        if (((first + offset).array() < n).all()) self(self, first + offset, half, f);
      }
      return;
    }
    for (int z = first.z(); z <= last.z(); ++z) {
      for (int y = first.y(); y <= last.y(); ++y) {
        for (int x = first.x(); x <= last.x(); ++x) {
          if (in_view == SphereInView::kInside || sees(field.VoxelCentre(x, y, z), f))
            ++counts[index(x, y, z)];
        }
      }
    }
  };
  const int blocks = (n + kBlock - 1) / kBlock;
  ParallelFor(static_cast<size_t>(blocks), options.num_threads, [&](size_t block_z) {
    for (int block_y = 0; block_y < blocks; ++block_y) {
      for (int block_x = 0; block_x < blocks; ++block_x) {
        const Eigen::Vector3i first(
            block_x * kBlock, block_y * kBlock, static_cast<int>(block_z) * kBlock);
        for (size_t f = 0; f < origins.size(); ++f) count_block(count_block, first, kBlock, f);
      }
    }
  });
  // Free space: march from the frames' positions towards the points they face, marking the voxels
  // passed before the point's own voxel. Each carving frame marks its own grid (in parallel); their
  // union is the same for any thread count.
  std::vector<size_t> carve_frames;
  for (size_t f = 0; f < snippet.T_world_rig.size(); f += options.carve_frame_stride)
    carve_frames.push_back(f);
  std::vector<std::vector<uint8_t>> carved(carve_frames.size(), std::vector<uint8_t>(cells, 0));
  ParallelFor(carve_frames.size(), options.num_threads, [&](size_t c) {
    CarveFrom(origins[carve_frames[c]],
              forwards[carve_frames[c]],
              points_voxel,
              n,
              field.half_extent_m,
              options.carve_range_m,
              carved[c].data());
  });
  for (const std::vector<uint8_t>& grid : carved) {
    for (size_t i = 0; i < cells; ++i) observed[i] |= grid[i];
  }
  // Occupancy prior: 1 in occupied voxels, 0.5 in their 26 neighbours (dilating the few occupied
  // voxels is much cheaper than testing every voxel's neighbourhood).
  float* prior = &field.channels[kOccupancyPrior * cells];
  for (int z = 0; z < n; ++z) {
    for (int y = 0; y < n; ++y) {
      for (int x = 0; x < n; ++x) {
        if (occupied[index(x, y, z)] == 0) continue;
        for (int nz = std::max(z - 1, 0); nz <= std::min(z + 1, n - 1); ++nz) {
          for (int ny = std::max(y - 1, 0); ny <= std::min(y + 1, n - 1); ++ny) {
            for (int nx = std::max(x - 1, 0); nx <= std::min(x + 1, n - 1); ++nx) {
              float& p = prior[index(nx, ny, nz)];
              p = std::max(p, occupied[index(nx, ny, nz)] > 0 ? 1.0f : 0.5f);
            }
          }
        }
      }
    }
  }
  // counts_norm = log1p(count) / log1p(max count); counts are frame counts, so a table serves.
  const int max_count = *std::max_element(counts.begin(), counts.end());
  std::vector<float> counts_norm_of(static_cast<size_t>(max_count) + 1, 0.0f);
  for (int k = 1; k <= max_count; ++k)
    counts_norm_of[k] = static_cast<float>(std::log1p(k) / std::log1p(max_count));
  for (size_t i = 0; i < cells; ++i) {
    const float counts_norm = counts_norm_of[counts[i]];
    const float unknown = 1.0f - counts_norm;
    field.channels[kCountsNorm * cells + i] = counts_norm;
    field.channels[kUnknown * cells + i] = unknown;
    field.channels[kFree * cells + i] = observed[i] && occupied[i] == 0 ? 1.0f : 0.0f;
    field.channels[kNewSurfacePrior * cells + i] = unknown * prior[i];
  }
  return field;
}

std::array<float, ProjectionStats::kCount> ProjectionStats::ToArray() const {
  return {static_cast<float>(coverage),
          static_cast<float>(empty_fraction),
          static_cast<float>(visibility),
          static_cast<float>(depth_mean),
          static_cast<float>(depth_std)};
}

float ReliabilityWeight(int num_observations, float inv_dist_std, const FeatureOptions& options) {
  const double count = std::clamp(
      std::log1p(std::max(0, num_observations)) / std::log1p(options.max_observations), 0.0, 1.0);
  const double certainty = std::clamp(1.0 - inv_dist_std / options.max_inv_dist_std, 0.0, 1.0);
  return static_cast<float>(count * certainty);
}

ProjectionStats ProjectPoints(const std::vector<Eigen::Vector3f>& points,
                              const std::vector<float>& weights,
                              const geometry::CameraModel& camera,
                              const geometry::Rigid3d& T_world_cam,
                              int grid_size,
                              std::vector<float>* grid,
                              const std::vector<uint8_t>* may_be_valid) {
  // A matrix rotates thousands of points faster than the quaternion (rounding differs by ulps).
  const geometry::Rigid3d T_cam_world = T_world_cam.Inverse();
  const Eigen::Matrix3d R_cam_world = T_cam_world.RotationMatrix();
  const Eigen::Vector3d t_cam_world = T_cam_world.translation;
  const int bins = grid_size * grid_size;
  std::vector<int> count(bins, 0);
  std::vector<double> sum(bins, 0.0), sum2(bins, 0.0);
  double weight_finite = 0, weight_valid = 0, depth_sum = 0, depth_sum2 = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) continue;
    const double w = weights.empty() ? 1.0 : weights[i];
    weight_finite += w;
    if (may_be_valid != nullptr && !(*may_be_valid)[i]) continue;
    const Eigen::Vector3d p = R_cam_world * points[i].cast<double>() + t_cam_world;
    Eigen::Vector2d uv;
    if (!(p.z() > 0) || !camera.ProjectWithinAngle(p, &uv)) continue;
    if (!(uv.x() >= 0 && uv.x() < camera.width() && uv.y() >= 0 && uv.y() < camera.height()))
      continue;
    weight_valid += w;
    depth_sum += w * p.z();
    depth_sum2 += w * p.z() * p.z();
    const int bx = std::min(grid_size - 1, static_cast<int>(uv.x() * grid_size / camera.width()));
    const int by = std::min(grid_size - 1, static_cast<int>(uv.y() * grid_size / camera.height()));
    const int bin = by * grid_size + bx;
    ++count[bin];
    sum[bin] += p.z();
    sum2[bin] += p.z() * p.z();
  }
  ProjectionStats stats;
  const int covered =
      static_cast<int>(std::count_if(count.begin(), count.end(), [](int c) { return c > 0; }));
  stats.coverage = static_cast<double>(covered) / bins;
  stats.empty_fraction = 1.0 - stats.coverage;
  stats.visibility = weight_finite > 0 ? weight_valid / weight_finite : 0.0;
  if (weight_valid > 0) {
    stats.depth_mean = depth_sum / weight_valid;
    stats.depth_std =
        std::sqrt(std::max(0.0, depth_sum2 / weight_valid - stats.depth_mean * stats.depth_mean));
  }
  if (grid != nullptr) {
    grid->assign(3 * static_cast<size_t>(bins), 0.0f);
    for (int bin = 0; bin < bins; ++bin) {
      if (count[bin] == 0) continue;
      const double mean = sum[bin] / count[bin];
      (*grid)[bin] = 1.0f;
      (*grid)[bins + bin] = static_cast<float>(mean);
      (*grid)[2 * bins + bin] =
          static_cast<float>(std::sqrt(std::max(0.0, sum2[bin] / count[bin] - mean * mean)));
    }
  }
  return stats;
}

SceneField LoadExternalSceneField(const std::string& dir,
                                  const std::string& scene_id,
                                  int snippet_index,
                                  double expected_half_extent_m) {
  char name[32];
  std::snprintf(name, sizeof(name), "%06d_field", snippet_index);
  const std::string base = dir + "/" + scene_id + "/" + name;
  const NpyArray array = ParseNpy(ReadFile(base + ".npy"), base + ".npy");
  const std::vector<int64_t>& shape = array.shape;
  if (array.descriptor != "<f4")
    throw ParseError(base + ".npy", "dtype '" + array.descriptor + "', expected float32 ('<f4')");
  if (shape.size() != 4 || shape[0] != kNumSceneChannels || shape[1] != shape[2] ||
      shape[1] != shape[3] || shape[1] < 2) {
    throw ParseError(base + ".npy", "shape: expected [6, V, V, V] with V >= 2");
  }
  SceneField field;
  field.size = static_cast<int>(shape[1]);
  field.channels.resize(static_cast<size_t>(array.num_elements()));
  std::memcpy(field.channels.data(), array.data.data(), field.channels.size() * sizeof(float));
  for (const float v : field.channels) {
    if (!std::isfinite(v)) throw ParseError(base + ".npy", "holds a non-finite value");
  }
  nlohmann::json meta;
  try {
    meta = nlohmann::json::parse(ReadFile(base + ".json"));
  } catch (const nlohmann::json::exception& error) {
    throw ParseError(base + ".json", error.what());
  }
  const nlohmann::json& pose = meta["T_world_voxel"];
  if (!pose.is_array() || pose.size() != 12)
    throw ParseError(base + ".json", 0, "T_world_voxel", "expected 12 numbers (3 x 4 row-major)");
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  for (int i = 0; i < 12; ++i) {
    if (!pose[i].is_number())
      throw ParseError(
          base + ".json", 0, "T_world_voxel", "entry " + std::to_string(i) + " is not a number");
    m(i / 4, i % 4) = pose[i].get<double>();
  }
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  if (!(R.transpose() * R).isIdentity(1e-4) || R.determinant() < 0) {
    throw ParseError(base + ".json", 0, "T_world_voxel", "the 3 x 3 part is not a rotation");
  }
  field.T_world_voxel = geometry::Rigid3d::FromMatrix(m);
  if (!meta["half_extent_m"].is_number() ||
      std::abs(meta["half_extent_m"].get<double>() - expected_half_extent_m) > 1e-6) {
    throw ParseError(base + ".json",
                     0,
                     "half_extent_m",
                     "expected " + std::to_string(expected_half_extent_m) +
                         " (the cube the network was trained on)");
  }
  field.half_extent_m = meta["half_extent_m"].get<double>();
  return field;
}

SnippetFeatures ComputeSnippetFeatures(const aria::Snippet& snippet,
                                       const std::vector<geometry::Rigid3d>& T_world_cams,
                                       const geometry::CameraModel& camera,
                                       const FeatureOptions& options) {
  SnippetFeatures features;
  features.field =
      options.external_field_dir.empty()
          ? ComputeSceneField(snippet, options)
          : LoadExternalSceneField(
                options.external_field_dir, snippet.scene_id, snippet.index, options.half_extent_m);
  // A deterministic subset of at most max_points points, with their reliability weights.
  const size_t stride =
      std::max<size_t>(1, (snippet.num_points() + options.max_points - 1) / options.max_points);
  std::vector<Eigen::Vector3f> points;
  std::vector<float> weights;
  for (size_t i = 0; i < snippet.num_points(); i += stride) {
    points.push_back(snippet.points_world[i]);
    weights.push_back(
        ReliabilityWeight(snippet.num_observations.empty() ? 1 : snippet.num_observations[i],
                          snippet.inv_dist_std.empty() ? 0.0f : snippet.inv_dist_std[i],
                          options));
  }
  // Pooled voxel centres in the world frame.
  std::vector<Eigen::Vector3f> pooled;
  for (const Eigen::Vector3d& centre : features.field.PooledCellCentres(options.pool_grid))
    pooled.push_back((features.field.T_world_voxel * centre).cast<float>());
  // Candidates in parallel, each into its own slots.
  const size_t count = T_world_cams.size(),
               grid_values =
                   3 * static_cast<size_t>(options.semidense_grid * options.semidense_grid);
  features.semidense_stats.resize(count);
  features.semidense_grids.resize(count * grid_values);
  features.voxel_evidence.resize(count);
  features.voxel_stats.resize(count);
  // Most points lie outside a candidate's view: cells of them are dismissed by one cone test.
  const PointCells cells(points, 0.25);
  const double view_cone = ViewConeHalfAngle(camera);
  // A fisheye may see 90 deg and more off its axis: then no cell is dismissed.
  const bool cull = view_cone < M_PI / 2 - 1e-6;
  ParallelFor(count, options.num_threads, [&](size_t c) {
    const geometry::Rigid3d& T_world_cam = T_world_cams[c];
    std::vector<float> grid;
    std::vector<uint8_t> may_be_valid;
    if (cull) {
      may_be_valid = cells.MayBeInView({T_world_cam.translation,
                                        T_world_cam.RotationMatrix().col(2),
                                        std::cos(view_cone),
                                        std::sin(view_cone)});
    }
    features.semidense_stats[c] = ProjectPoints(points,
                                                weights,
                                                camera,
                                                T_world_cam,
                                                options.semidense_grid,
                                                &grid,
                                                cull ? &may_be_valid : nullptr)
                                      .ToArray();
    std::copy(grid.begin(),
              grid.end(),
              features.semidense_grids.begin() + static_cast<std::ptrdiff_t>(c * grid_values));
    features.voxel_evidence[c] =
        static_cast<float>(features.field.Sample(kCountsNorm, T_world_cam.translation));
    features.voxel_stats[c] =
        ProjectPoints(pooled, {}, camera, T_world_cam, options.semidense_grid, nullptr).ToArray();
  });
  return features;
}

}  // namespace nbv::vin
