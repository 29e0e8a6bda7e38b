// SPDX-License-Identifier: Apache-2.0
#include "scene_gen/walk_planner.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <stdexcept>

#include "geometry/rig_frames.h"
#include "util/errors.h"
#include "util/options_check.h"

namespace nbv::scene_gen {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kDegToRad = M_PI / 180.0;

// A 2D grid over the house with, per cell, the distance (m) to the nearest obstacle.
class ClearanceGrid {
 public:
  ClearanceGrid(const SceneGeometry& scene, double resolution) : resolution_(resolution) {
    const FloorPlan& plan = scene.plan;
    origin_ = plan.bounds.min() - Vector2d::Constant(0.3);
    const Vector2d size = plan.bounds.sizes() + Vector2d::Constant(0.6);
    width_ = static_cast<int>(std::ceil(size.x() / resolution));
    height_ = static_cast<int>(std::ceil(size.y() / resolution));
    std::vector<uint8_t> blocked(static_cast<size_t>(width_) * height_, 0);
    auto block_box = [&](const Eigen::AlignedBox2d& box) {
      const int x0 = std::max(0, Cell(box.min().x(), 0)),
                x1 = std::min(width_ - 1, Cell(box.max().x(), 0));
      const int y0 = std::max(0, Cell(box.min().y(), 1)),
                y1 = std::min(height_ - 1, Cell(box.max().y(), 1));
      for (int y = y0; y <= y1; ++y) {
        for (int x = x0; x <= x1; ++x) blocked[Index(x, y)] = 1;
      }
    };
    // Outside the house.
    for (int y = 0; y < height_; ++y) {
      for (int x = 0; x < width_; ++x) {
        if (!plan.bounds.contains(Centre(x, y))) blocked[Index(x, y)] = 1;
      }
    }
    // Walls, except where a door lets a walker through.
    const double t = plan.wall_thickness_m;
    for (const Wall& wall : plan.walls) {
      const Vector2d d = wall.direction(), n(-d.y(), d.x());
      double cursor = -t / 2;
      auto block_span = [&](double s0, double s1) {
        Eigen::AlignedBox2d box;
        box.extend(wall.a + s0 * d + 0.5 * t * n);
        box.extend(wall.a + s1 * d - 0.5 * t * n);
        block_box(box);
      };
      for (const Opening& opening : wall.openings) {
        if (opening.kind != Opening::Kind::kDoor) continue;
        block_span(cursor, opening.s_min);
        cursor = opening.s_max;
      }
      block_span(cursor, wall.length() + t / 2);
    }
    for (const Eigen::AlignedBox2d& footprint : scene.footprints) block_box(footprint);
    ComputeDistances(blocked);
  }

  int width() const { return width_; }
  int height() const { return height_; }
  int Cell(double coordinate, int axis) const {
    return static_cast<int>(std::floor((coordinate - origin_[axis]) / resolution_));
  }
  size_t Index(int x, int y) const { return static_cast<size_t>(y) * width_ + x; }
  Vector2d Centre(int x, int y) const { return origin_ + resolution_ * Vector2d(x + 0.5, y + 0.5); }
  double Distance(int x, int y) const { return distance_[Index(x, y)]; }
  // Conservative clearance at a continuous point: the nearest cell's distance minus half a
  // diagonal.
  double DistanceAt(const Vector2d& p) const {
    const int x = Cell(p.x(), 0), y = Cell(p.y(), 1);
    if (x < 0 || y < 0 || x >= width_ || y >= height_) return 0.0;
    return Distance(x, y) - resolution_ * M_SQRT1_2;
  }

 private:
  // Exact Euclidean distance transform (Felzenszwalb and Huttenlocher), rows then columns.
  void ComputeDistances(const std::vector<uint8_t>& blocked) {
    constexpr double kInf = 1e20;
    std::vector<double> squared(blocked.size());
    for (size_t i = 0; i < blocked.size(); ++i) squared[i] = blocked[i] ? 0.0 : kInf;
    auto transform_1d = [](std::vector<double>& f) {
      const int n = static_cast<int>(f.size());
      std::vector<double> d(n), z(n + 1);
      std::vector<int> v(n);
      int k = 0;
      v[0] = 0;
      z[0] = -kInf;
      z[1] = kInf;
      for (int q = 1; q < n; ++q) {
        double s = ((f[q] + q * q) - (f[v[k]] + v[k] * v[k])) / (2.0 * q - 2.0 * v[k]);
        while (s <= z[k]) {
          --k;
          s = ((f[q] + q * q) - (f[v[k]] + v[k] * v[k])) / (2.0 * q - 2.0 * v[k]);
        }
        ++k;
        v[k] = q;
        z[k] = s;
        z[k + 1] = kInf;
      }
      k = 0;
      for (int q = 0; q < n; ++q) {
        while (z[k + 1] < q) ++k;
        d[q] = (q - v[k]) * (q - v[k]) + f[v[k]];
      }
      f = d;
    };
    std::vector<double> line;
    for (int y = 0; y < height_; ++y) {
      line.assign(squared.begin() + Index(0, y), squared.begin() + Index(0, y) + width_);
      transform_1d(line);
      std::copy(line.begin(), line.end(), squared.begin() + Index(0, y));
    }
    line.resize(height_);
    for (int x = 0; x < width_; ++x) {
      for (int y = 0; y < height_; ++y) line[y] = squared[Index(x, y)];
      transform_1d(line);
      for (int y = 0; y < height_; ++y) squared[Index(x, y)] = line[y];
    }
    distance_.resize(squared.size());
    for (size_t i = 0; i < squared.size(); ++i) distance_[i] = std::sqrt(squared[i]) * resolution_;
  }

  double resolution_;
  Vector2d origin_;
  int width_ = 0, height_ = 0;
  std::vector<double> distance_;
};

// A* over free cells (clearance >= min_clearance), 8-connected, preferring cells far from
// obstacles. Returns cell centres from start to goal, or an empty path.
std::vector<Vector2d> FindPath(const ClearanceGrid& grid,
                               int start,
                               int goal,
                               double min_clearance) {
  const size_t cells = static_cast<size_t>(grid.width()) * grid.height();
  std::vector<double> cost(cells, std::numeric_limits<double>::infinity());
  std::vector<int> previous(cells, -1);
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  const int gx = goal % grid.width(), gy = goal / grid.width();
  auto heuristic = [&](int cell) {
    return std::hypot(cell % grid.width() - gx, cell / grid.width() - gy);
  };
  cost[start] = 0;
  open.push({heuristic(start), start});
  while (!open.empty()) {
    const auto [priority, cell] = open.top();
    open.pop();
    if (cell == goal) break;
    if (priority > cost[cell] + heuristic(cell) + 1e-9) continue;
    const int x = cell % grid.width(), y = cell / grid.width();
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = x + dx, ny = y + dy;
        if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= grid.width() || ny >= grid.height())
          continue;
        const double clearance = grid.Distance(nx, ny);
        if (clearance < min_clearance) continue;
        const int next = ny * grid.width() + nx;
        const double step = std::hypot(dx, dy) * (1.0 + 1.5 * std::max(0.0, 1.0 - clearance / 1.0));
        if (cost[cell] + step < cost[next]) {
          cost[next] = cost[cell] + step;
          previous[next] = cell;
          open.push({cost[next] + heuristic(next), next});
        }
      }
    }
  }
  std::vector<Vector2d> path;
  if (previous[goal] < 0 && goal != start) return path;
  for (int cell = goal; cell >= 0; cell = previous[cell])
    path.push_back(grid.Centre(cell % grid.width(), cell / grid.width()));
  std::reverse(path.begin(), path.end());
  return path;
}

// Smooths a polyline by repeated moving averages, keeping a point wherever smoothing would cut
// closer to obstacles than min_clearance.
std::vector<Vector2d> Smooth(const std::vector<Vector2d>& path,
                             const ClearanceGrid& grid,
                             double min_clearance) {
  std::vector<Vector2d> smooth = path;
  constexpr int kHalfWindow = 5;
  for (int pass = 0; pass < 3; ++pass) {
    std::vector<Vector2d> next = smooth;
    for (int i = 1; i + 1 < static_cast<int>(smooth.size()); ++i) {
      Vector2d sum = Vector2d::Zero();
      int count = 0;
      for (int k = std::max(0, i - kHalfWindow);
           k <= std::min<int>(smooth.size() - 1, i + kHalfWindow);
           ++k) {
        sum += smooth[k];
        ++count;
      }
      const Vector2d candidate = sum / count;
      if (grid.DistanceAt(candidate) >= min_clearance) next[i] = candidate;
    }
    smooth = next;
  }
  return smooth;
}

// Cell with the largest clearance among random samples inside a room.
int PickLookPoint(const ClearanceGrid& grid,
                  const Eigen::AlignedBox2d& room,
                  double min_clearance,
                  Rng* rng) {
  int best = -1;
  double best_score = -1;
  for (int sample = 0; sample < 60; ++sample) {
    const Vector2d p(rng->Uniform(room.min().x(), room.max().x()),
                     rng->Uniform(room.min().y(), room.max().y()));
    const int x = grid.Cell(p.x(), 0), y = grid.Cell(p.y(), 1);
    if (x < 0 || y < 0 || x >= grid.width() || y >= grid.height()) continue;
    const double clearance = grid.Distance(x, y);
    if (clearance < min_clearance) continue;
    const double score =
        std::min(clearance, 0.9) + 0.2 * rng->Uniform();  // clear enough, then random
    if (score > best_score) {
      best_score = score;
      best = y * grid.width() + x;
    }
  }
  return best;
}

}  // namespace

bool WalkOptions::Check(std::string* error) const {
  return OptionsCheck("WalkOptions", error)
      .Require(duration_s > 0, "duration_s", "duration_s > 0", duration_s)
      .Require(frame_rate_hz > 0, "frame_rate_hz", "frame_rate_hz > 0", frame_rate_hz)
      .Require(min_eye_height_m > 0.5 && max_eye_height_m >= min_eye_height_m,
               "min_eye_height_m, max_eye_height_m",
               "0.5 < min_eye_height_m <= max_eye_height_m",
               min_eye_height_m,
               max_eye_height_m)
      .Require(walking_speed_mps > 0.05 && walking_speed_mps < 3,
               "walking_speed_mps",
               "0.05 < v < 3",
               walking_speed_mps)
      .Require(clearance_m >= 0 && planning_margin_m >= 0,
               "clearance_m, planning_margin_m",
               "both >= 0",
               clearance_m,
               planning_margin_m)
      .Require(grid_resolution_m > 0.005 && grid_resolution_m <= 0.2,
               "grid_resolution_m",
               "0.005 < r <= 0.2",
               grid_resolution_m)
      .ok();
}

std::vector<WalkFrame> PlanWalk(const SceneGeometry& scene, const WalkOptions& options, Rng* rng) {
  std::string error;
  if (!options.Check(&error)) throw ConfigError(error);
  const ClearanceGrid grid(scene, options.grid_resolution_m);
  const double path_clearance = options.clearance_m + options.planning_margin_m;
  const FloorPlan& plan = scene.plan;

  // Room visiting order: a depth-first tour over the door graph from a random room, walking
  // back through the doors; repeated (reversed) until the walk is long enough.
  std::vector<std::vector<int>> neighbours(plan.rooms.size());
  for (const Door& door : plan.doors) {
    neighbours[door.room_a].push_back(door.room_b);
    neighbours[door.room_b].push_back(door.room_a);
  }
  std::vector<int> tour;
  std::vector<bool> visited(plan.rooms.size(), false);
  const int first_room = static_cast<int>(rng->UniformInt(plan.rooms.size()));
  std::function<void(int)> visit = [&](int room) {
    visited[room] = true;
    tour.push_back(room);
    for (const int next : neighbours[room]) {
      if (visited[next]) continue;
      visit(next);
      tour.push_back(room);
    }
  };
  visit(first_room);

  // Look-around points along the tour, then paths between consecutive reachable ones.
  struct Leg {
    std::vector<Vector2d> path;
    bool pause_at_end = false;
  };
  std::vector<Leg> legs;
  const double needed_length = options.duration_s * options.walking_speed_mps * 1.4 + 2.0;
  double length = 0;
  int current = -1;
  for (int round = 0; round < 20 && length < needed_length; ++round) {
    const std::vector<int> order =
        round % 2 == 0 ? tour : std::vector<int>(tour.rbegin(), tour.rend());
    for (const int room : order) {
      if (length >= needed_length) break;
      const int goal =
          PickLookPoint(grid, plan.rooms[room].box, std::max(path_clearance, 0.55), rng);
      if (goal < 0) continue;
      if (current < 0) {
        current = goal;
        continue;
      }
      if (goal == current) continue;
      std::vector<Vector2d> path =
          FindPath(grid, current, goal, path_clearance + options.grid_resolution_m);
      if (path.size() < 2) continue;
      path = Smooth(path, grid, path_clearance);
      for (size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
      legs.push_back({path, rng->Bernoulli(options.pause_probability)});
      current = goal;
    }
  }
  if (legs.empty()) throw ConfigError("the scene has no walkable path between rooms");

  // Walk: sample at the frame rate with a speed that varies slowly, pausing at some points.
  const double period = 1.0 / options.frame_rate_hz;
  const int num_frames =
      static_cast<int>(std::floor(options.duration_s * options.frame_rate_hz + 1e-9));
  const double eye_height = rng->Uniform(options.min_eye_height_m, options.max_eye_height_m);
  const double phase[6] = {rng->Uniform(0, 2 * M_PI),
                           rng->Uniform(0, 2 * M_PI),
                           rng->Uniform(0, 2 * M_PI),
                           rng->Uniform(0, 2 * M_PI),
                           rng->Uniform(0, 2 * M_PI),
                           rng->Uniform(0, 2 * M_PI)};
  std::vector<Vector2d> positions;
  std::vector<double> pause_weight;  // 1 while standing, for a wider look-around
  size_t leg = 0, point = 0;
  double along = 0.0, pause_left = 0.0, t = 0.0;
  Vector2d position = legs[0].path[0];
  while (static_cast<int>(positions.size()) < num_frames) {
    positions.push_back(position);
    pause_weight.push_back(pause_left > 0 ? 1.0 : 0.0);
    t += period;
    if (pause_left > 0) {
      pause_left -= period;
      continue;
    }
    double step = options.walking_speed_mps *
                  (1.0 + 0.25 * std::sin(2 * M_PI * 0.05 * t + phase[0])) * period;
    while (step > 0) {
      const std::vector<Vector2d>& path = legs[leg].path;
      if (point + 1 >= path.size()) {
        if (leg + 1 == legs.size()) {  // the walk is over: stand and look around until the end
          pause_left = options.duration_s;
          break;
        }
        if (legs[leg].pause_at_end) pause_left = rng->Uniform(1.0, 2.5);
        ++leg;  // legs are consecutive: each starts where the previous one ended
        point = 0;
        along = 0;
        if (pause_left > 0) break;
        continue;
      }
      const double segment = (path[point + 1] - path[point]).norm();
      if (along + step < segment) {
        along += step;
        step = 0;
      } else {
        step -= segment - along;
        along = 0;
        ++point;
      }
      position =
          point + 1 < path.size()
              ? Vector2d(path[point] + (path[point + 1] - path[point]) *
                                           (segment > 0 ? along / std::max(segment, 1e-9) : 0))
              : path.back();
    }
  }

  // Heading: the direction of travel over the next half second, low-pass filtered so that the
  // head turns smoothly; kept while standing.
  std::vector<double> heading(positions.size(), 0.0);
  Vector2d direction(1, 0);
  const int look_ahead = std::max(1, static_cast<int>(std::round(0.5 * options.frame_rate_hz)));
  for (size_t i = 0; i < positions.size(); ++i) {
    const Vector2d ahead = positions[std::min(positions.size() - 1, i + look_ahead)] - positions[i];
    if (ahead.norm() > 0.05) direction = (0.8 * direction + 0.2 * ahead.normalized()).normalized();
    heading[i] = std::atan2(direction.y(), direction.x());
  }
  for (size_t i = 1; i < heading.size(); ++i) {  // unwrap
    while (heading[i] - heading[i - 1] > M_PI) heading[i] -= 2 * M_PI;
    while (heading[i] - heading[i - 1] < -M_PI) heading[i] += 2 * M_PI;
  }

  std::vector<WalkFrame> frames;
  double pause_smooth = 0;
  for (size_t i = 0; i < positions.size(); ++i) {
    const double time = i * period;
    pause_smooth += 0.1 * (pause_weight[i] - pause_smooth);
    const double amplitude = options.look_around_deg * kDegToRad * (1.0 + 1.2 * pause_smooth);
    const double yaw = heading[i] + amplitude * std::sin(2 * M_PI * 0.11 * time + phase[1]) +
                       0.3 * amplitude * std::sin(2 * M_PI * 0.37 * time + phase[2]);
    const double pitch = (-10.0 + 12.0 * std::sin(2 * M_PI * 0.07 * time + phase[3]) +
                          4.0 * std::sin(2 * M_PI * 0.31 * time + phase[4])) *
                         kDegToRad;
    const double roll = 2.0 * kDegToRad * std::sin(2 * M_PI * 0.13 * time + phase[5]);
    const Vector3d forward(
        std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch));
    const Vector3d left = geometry::kWorldUp.cross(forward).normalized();
    const Vector3d up = forward.cross(left);
    Eigen::Matrix3d luf;
    luf.col(0) = left;
    luf.col(1) = up;
    luf.col(2) = forward;
    luf = luf * Eigen::AngleAxisd(roll, Vector3d::UnitZ()).toRotationMatrix();
    const double bob = 0.015 * std::sin(2 * M_PI * 1.8 * time) * (1.0 - pause_smooth);
    const geometry::Rigid3d T_world_luf(
        luf, Vector3d(positions[i].x(), positions[i].y(), eye_height + bob));
    WalkFrame frame;
    frame.timestamp_us = static_cast<int64_t>(i) * static_cast<int64_t>(std::llround(1e6 * period));
    // Aria's raw axes are the LUF axes before the rig-basis correction.
    frame.T_world_head = geometry::UndoRotateYawCw90(T_world_luf);
    frames.push_back(frame);
  }
  return frames;
}

}  // namespace nbv::scene_gen
