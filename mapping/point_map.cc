// SPDX-License-Identifier: Apache-2.0
#include "mapping/point_map.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <sstream>
#include <vector>

#include "geometry/rig_frames.h"
#include "oracle/point_cloud_tree.h"
#include "util/atomic_file.h"
#include "util/errors.h"

namespace nbv::mapping {

namespace {

constexpr double kPathSpacingM = 0.1;
constexpr double kRecallVoxelM = 0.05;
constexpr double kHeightBinM = 0.02;

octomap::point3d ToOcto(const Eigen::Vector3d& p) {
  return octomap::point3d(
      static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
}

using VoxelKey = std::array<int64_t, 3>;

VoxelKey RecallKey(const Eigen::Vector3f& p) {
  VoxelKey key;
  for (int a = 0; a < 3; ++a) key[a] = static_cast<int64_t>(std::floor(p[a] / kRecallVoxelM));
  return key;
}

struct RecalledPoint {
  uint64_t uid;
  Eigen::Vector3f position;
};

// The window's points by uid: position and how many window snippets hold it.
using WindowPoints = std::map<uint64_t, std::pair<Eigen::Vector3f, int>>;

// Appends the recalled points within `radius` of `centre` that are not in the window (which
// holds them already). The map is ordered by x first: only the slab of x keys within the radius
// is visited.
void AddRecalled(const Eigen::Vector3d& centre,
                 double radius,
                 const std::map<VoxelKey, RecalledPoint>& recall,
                 const WindowPoints& window_points,
                 std::vector<Eigen::Vector3f>* points) {
  if (radius <= 0 || recall.empty()) return;
  const Eigen::Vector3f c = centre.cast<float>();
  const auto squared = static_cast<float>(radius * radius);
  const auto offset = static_cast<float>(radius);
  const VoxelKey from{RecallKey((c.array() - offset).matrix())[0],
                      std::numeric_limits<int64_t>::min(),
                      std::numeric_limits<int64_t>::min()};
  const int64_t high_x = RecallKey((c.array() + offset).matrix())[0];
  for (auto it = recall.lower_bound(from); it != recall.end() && it->first[0] <= high_x; ++it) {
    const RecalledPoint& p = it->second;
    if ((p.position - c).squaredNorm() <= squared && window_points.count(p.uid) == 0)
      points->push_back(p.position);
  }
}

}  // namespace

struct PointMap::Impl {
  explicit Impl(const oracle::PointPruningOptions& o) : options(o), tree(o.map_resolution_m) {}
  Impl(const Impl& o)
      : options(o.options),
        tree(o.tree),
        window(o.window),
        window_points(o.window_points),
        // The same points in the same order make the same tree.
        point_tree(o.points.empty() ? nullptr : std::make_unique<oracle::PointCloudTree>(o.points)),
        points(o.points),
        recall(o.recall),
        path(o.path),
        up(o.up),
        height_bins(o.height_bins),
        heights(o.heights) {}

  oracle::PointPruningOptions options;
  octomap::OcTree tree;
  // The window: each snippet's uids, and per uid its position and how many window snippets hold
  // it (ordered by uid, so the point queries' tree is built in one order).
  struct WindowSnippet {
    int64_t end_us;
    std::vector<uint64_t> uids;
  };
  std::deque<WindowSnippet> window;
  WindowPoints window_points;
  std::unique_ptr<oracle::PointCloudTree> point_tree;
  std::vector<Eigen::Vector3f> points;  // window_points' and the recalled positions
  // Every point of the recording, the first of each kRecallVoxelM voxel, by voxel (x, y, z).
  std::map<VoxelKey, RecalledPoint> recall;
  std::vector<Eigen::Vector3d> path;
  std::optional<Eigen::Vector3d> up;
  std::map<int64_t, int64_t> height_bins;
  int64_t heights = 0;
};

PointMap::PointMap(const oracle::PointPruningOptions& options) {
  std::string error;
  if (!options.Check(&error)) throw ConfigError(error);
  impl_ = std::make_unique<Impl>(options);
}
PointMap::~PointMap() = default;
PointMap::PointMap(const PointMap& other) : impl_(std::make_unique<Impl>(*other.impl_)) {}
PointMap::PointMap(PointMap&&) noexcept = default;
PointMap& PointMap::operator=(PointMap&&) noexcept = default;

void PointMap::Insert(const aria::Snippet& snippet) {
  Impl& m = *impl_;
  const std::string where = "snippet " + snippet.scene_id + "/" + std::to_string(snippet.index);
  if (snippet.T_world_rig.empty()) throw ConfigError(where + ": no frames");
  if (snippet.point_uids.size() != snippet.points_world.size())
    throw ConfigError(where + ": point uids and points differ in number");
  if (!m.up) m.up = geometry::UpFromGravity(snippet.gravity_world);
  std::vector<Eigen::Vector3d> cameras;
  for (const geometry::Rigid3d& T_world_rig : snippet.T_world_rig) {
    const Eigen::Vector3d centre = (T_world_rig * snippet.T_rig_rgb).translation;
    if (!centre.allFinite()) throw ConfigError(where + ": a non-finite frame pose");
    cameras.push_back(centre);
    if (m.path.empty() || (m.path.back() - centre).norm() >= kPathSpacingM)
      m.path.push_back(centre);
  }

  // New points, grouped by the nearest snippet camera, which is their ray's origin.
  std::vector<octomap::Pointcloud> clouds(cameras.size());
  for (size_t i = 0; i < snippet.points_world.size(); ++i) {
    const Eigen::Vector3f& p = snippet.points_world[i];
    if (!p.allFinite()) throw ConfigError(where + ": point " + std::to_string(i) + " not finite");
    auto [entry, added] = m.window_points.try_emplace(snippet.point_uids[i], p, 0);
    ++entry->second.second;
    if (!added) continue;  // in the window, so in the octree and the recall store already
    if (m.options.recall_radius_m > 0)
      m.recall.try_emplace(RecallKey(p), RecalledPoint{snippet.point_uids[i], p});
    const Eigen::Vector3d q = p.cast<double>();
    size_t nearest = 0;
    for (size_t c = 1; c < cameras.size(); ++c) {
      if ((cameras[c] - q).squaredNorm() < (cameras[nearest] - q).squaredNorm()) nearest = c;
    }
    clouds[nearest].push_back(p.x(), p.y(), p.z());
    m.height_bins[static_cast<int64_t>(std::floor(q.dot(*m.up) / kHeightBinM))] += 1;
    ++m.heights;
  }
  for (size_t c = 0; c < cameras.size(); ++c) {
    if (clouds[c].size() > 0)
      m.tree.insertPointCloud(clouds[c], ToOcto(cameras[c]), m.options.map_max_range_m);
  }

  const int64_t end_us = snippet.timestamps_us.empty() ? 0 : snippet.timestamps_us.back();
  m.window.push_back({end_us, snippet.point_uids});
  const auto window_us = static_cast<int64_t>(std::llround(m.options.window_s * 1e6));
  while (m.window.size() > 1 && m.window.front().end_us < end_us - window_us) {
    for (const uint64_t uid : m.window.front().uids) {
      const auto entry = m.window_points.find(uid);
      if (entry != m.window_points.end() && --entry->second.second == 0)
        m.window_points.erase(entry);
    }
    m.window.pop_front();
  }
  m.points.clear();
  m.points.reserve(m.window_points.size());
  for (const auto& [uid, entry] : m.window_points) m.points.push_back(entry.first);
  AddRecalled(cameras.back(), m.options.recall_radius_m, m.recall, m.window_points, &m.points);
  m.point_tree = m.points.empty() ? nullptr : std::make_unique<oracle::PointCloudTree>(m.points);
}

Occupancy PointMap::At(const Eigen::Vector3d& point) const {
  const octomap::OcTreeNode* node = impl_->tree.search(ToOcto(point));
  if (node == nullptr) return Occupancy::kUnknown;
  return impl_->tree.isNodeOccupied(node) ? Occupancy::kOccupied : Occupancy::kFree;
}

bool PointMap::OccupiedNear(const Eigen::Vector3d& point, double radius) const {
  const octomap::OcTree& tree = impl_->tree;
  const double step = tree.getResolution();
  const int n = static_cast<int>(std::ceil(radius / step));
  for (int dz = -n; dz <= n; ++dz) {
    for (int dy = -n; dy <= n; ++dy) {
      for (int dx = -n; dx <= n; ++dx) {
        const Eigen::Vector3d offset(dx * step, dy * step, dz * step);
        if (offset.norm() > radius + step * 0.5 * std::sqrt(3.0)) continue;
        const octomap::OcTreeNode* node = tree.search(ToOcto(point + offset));
        if (node != nullptr && tree.isNodeOccupied(node)) return true;
      }
    }
  }
  return false;
}

bool PointMap::SegmentCrossesOccupied(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  const octomap::OcTree& tree = impl_->tree;
  octomap::KeyRay ray;
  if (!tree.computeRayKeys(ToOcto(a), ToOcto(b), ray)) return true;  // outside the octree's range
  octomap::OcTreeKey end;
  if (tree.coordToKeyChecked(ToOcto(b), end)) ray.addKey(end);
  for (const octomap::OcTreeKey& key : ray) {
    const octomap::OcTreeNode* node = tree.search(key);
    if (node != nullptr && tree.isNodeOccupied(node)) return true;
  }
  return false;
}

double PointMap::SquaredDistanceToPoints(const Eigen::Vector3d& a,
                                         const Eigen::Vector3d& b,
                                         double upper_bound) const {
  if (!impl_->point_tree) return std::numeric_limits<double>::infinity();
  return impl_->point_tree->NearestSquaredDistance(a, b, b, upper_bound);
}

bool PointMap::PointInCone(const Eigen::Vector3d& apex,
                           const Eigen::Vector3d& axis,
                           double half_angle_rad,
                           double max_distance) const {
  const Eigen::Vector3f o = apex.cast<float>(), u = axis.normalized().cast<float>();
  const float cos_angle = static_cast<float>(std::cos(half_angle_rad));
  const float max_squared = static_cast<float>(max_distance * max_distance);
  for (const Eigen::Vector3f& p : impl_->points) {
    const Eigen::Vector3f d = p - o;
    const float squared = d.squaredNorm();
    if (squared >= max_squared || squared == 0) continue;
    const float along = d.dot(u);
    if (along > 0 && along * along >= cos_angle * cos_angle * squared) return true;
  }
  return false;
}

double PointMap::SquaredDistanceToPath(const Eigen::Vector3d& point) const {
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& p : impl_->path) best = std::min(best, (p - point).squaredNorm());
  return best;
}

const Eigen::Vector3d& PointMap::up() const {
  static const Eigen::Vector3d kUnset = geometry::kWorldUp;
  return impl_->up ? *impl_->up : kUnset;
}

std::optional<std::pair<double, double>> PointMap::FloorAndCeiling() const {
  const Impl& m = *impl_;
  if (m.heights == 0) return std::nullopt;
  const auto quantile = [&](double q) {
    const int64_t rank = static_cast<int64_t>(std::floor(q * static_cast<double>(m.heights - 1)));
    int64_t seen = 0;
    for (const auto& [bin, count] : m.height_bins) {
      seen += count;
      if (seen > rank) return (static_cast<double>(bin) + 0.5) * kHeightBinM;
    }
    return (static_cast<double>(m.height_bins.rbegin()->first) + 0.5) * kHeightBinM;
  };
  return std::make_pair(quantile(0.01), quantile(0.99));
}

Eigen::AlignedBox3d PointMap::PointBounds() const {
  Eigen::AlignedBox3d bounds;
  for (const Eigen::Vector3f& p : impl_->points) bounds.extend(p.cast<double>());
  return bounds;
}

size_t PointMap::num_window_points() const { return impl_->points.size(); }
size_t PointMap::num_recall_voxels() const { return impl_->recall.size(); }
size_t PointMap::num_leaves() const { return impl_->tree.getNumLeafNodes(); }

size_t PointMap::memory_bytes() const {
  const Impl& m = *impl_;
  size_t bytes = m.tree.memoryUsage() + m.path.size() * sizeof(Eigen::Vector3d) +
                 m.points.size() * (sizeof(Eigen::Vector3f) * 3 + 64) + m.height_bins.size() * 48 +
                 m.recall.size() * 64;  // a map node and its key and point
  for (const Impl::WindowSnippet& s : m.window) bytes += s.uids.size() * sizeof(uint64_t);
  return bytes;
}

void PointMap::Save(const std::string& path) const {
  std::ostringstream bytes;
  if (!impl_->tree.writeBinaryConst(bytes))
    throw SystemError(path + ": OctoMap could not encode the map");
  WriteFileAtomically(path, bytes.str());
}

}  // namespace nbv::mapping
