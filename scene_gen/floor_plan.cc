// SPDX-License-Identifier: Apache-2.0
#include "scene_gen/floor_plan.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "util/errors.h"
#include "util/options_check.h"

namespace nbv::scene_gen {
namespace {

constexpr double kOpeningMargin = 0.35;  // windows: from wall ends and other openings, m
// Doors keep more distance from the walls that meet theirs, so that a walker passes them with
// clearance to spare.
constexpr double kDoorMargin = 0.65;
// Wall above a door, m. Compared with a micrometre's slack: the training ranges draw ceilings from
// 2.3 m, which is 2.1 + 0.2 in decimal but not in binary (2.1 + 0.2 > 2.3 as doubles).
constexpr double kMinLintelM = 0.2, kLintelSlackM = 1e-6;

// Shared boundary of two rooms: axis (0: vertical line x = c, 1: horizontal y = c), the line
// coordinate and the interval along it. Returns false when they do not touch.
bool SharedEdge(const Eigen::AlignedBox2d& a,
                const Eigen::AlignedBox2d& b,
                int* axis,
                double* line,
                double* from,
                double* to) {
  constexpr double kTolerance = 1e-9;
  for (int k = 0; k < 2; ++k) {
    const int other = 1 - k;
    for (const auto& [p, q] :
         {std::pair{a.max()[k], b.min()[k]}, std::pair{a.min()[k], b.max()[k]}}) {
      if (std::abs(p - q) < kTolerance) {
        *axis = k;
        *line = p;
        *from = std::max(a.min()[other], b.min()[other]);
        *to = std::min(a.max()[other], b.max()[other]);
        if (*to - *from > kTolerance) return true;
      }
    }
  }
  return false;
}

// Finds a free interval of `width` on a wall within [from, to] (wall coordinates).
bool PlaceOpening(const Wall& wall,
                  double from,
                  double to,
                  double width,
                  double margin,
                  Rng* rng,
                  double* s_min) {
  const double low = from + margin, high = to - margin - width;
  if (high < low) return false;
  for (int attempt = 0; attempt < 20; ++attempt) {
    const double s = rng->Uniform(low, high);
    const bool clear =
        std::all_of(wall.openings.begin(), wall.openings.end(), [&](const Opening& o) {
          return s + width + kOpeningMargin <= o.s_min || s >= o.s_max + kOpeningMargin;
        });
    if (clear) {
      *s_min = s;
      return true;
    }
  }
  return false;
}

// Index of the wall that contains the segment of the given axis line over [from, to].
int FindWall(const std::vector<Wall>& walls, int axis, double line, double from, double to) {
  const int other = 1 - axis;
  for (size_t w = 0; w < walls.size(); ++w) {
    const Wall& wall = walls[w];
    if (std::abs(wall.a[axis] - line) > 1e-9 || std::abs(wall.b[axis] - line) > 1e-9) continue;
    const double lo = std::min(wall.a[other], wall.b[other]),
                 hi = std::max(wall.a[other], wall.b[other]);
    if (lo <= from + 1e-9 && hi >= to - 1e-9) return static_cast<int>(w);
  }
  return -1;
}

// Wall coordinate s of a point on the wall's line.
double WallCoordinate(const Wall& wall, const Eigen::Vector2d& p) {
  return (p - wall.a).dot(wall.direction());
}

}  // namespace

bool FloorPlanOptions::Check(std::string* error) const {
  return OptionsCheck("FloorPlanOptions", error)
      .Require(num_rooms >= 1 && num_rooms <= 10, "num_rooms", "1 <= num_rooms <= 10", num_rooms)
      .Require(min_room_side_m >= 2.0, "min_room_side_m", "min_room_side_m >= 2", min_room_side_m)
      .Require(min_room_area_m2 >= min_room_side_m * min_room_side_m &&
                   max_room_area_m2 >= min_room_area_m2,
               "min_room_area_m2, max_room_area_m2",
               "min_room_side_m^2 <= min_room_area_m2 <= max_room_area_m2",
               min_room_area_m2,
               max_room_area_m2)
      .Require(wall_thickness_m > 0 && wall_thickness_m < 0.5,
               "wall_thickness_m",
               "0 < t < 0.5",
               wall_thickness_m)
      .Require(min_wall_height_m >= door_height_m + kMinLintelM - kLintelSlackM &&
                   max_wall_height_m >= min_wall_height_m,
               "min_wall_height_m, max_wall_height_m",
               "door_height_m + 0.2 <= min <= max",
               min_wall_height_m,
               max_wall_height_m)
      .Require(door_width_m >= 0.8 && door_width_m + 2 * kDoorMargin <= min_room_side_m,
               "door_width_m",
               "0.8 <= door_width_m <= min_room_side_m - 1.3",
               door_width_m)
      .ok();
}

FloorPlan GenerateFloorPlan(const FloorPlanOptions& options, Rng* rng) {
  std::string error;
  if (!options.Check(&error)) throw ConfigError(error);
  FloorPlan plan;
  plan.wall_thickness_m = options.wall_thickness_m;
  plan.wall_height_m = rng->Uniform(options.min_wall_height_m, options.max_wall_height_m);

  // House rectangle: total area from the room areas, aspect ratio in [1, 1.6].
  double area = 0;
  for (int r = 0; r < options.num_rooms; ++r)
    area += rng->Uniform(options.min_room_area_m2, options.max_room_area_m2);
  const double aspect = rng->Uniform(1.0, 1.6);
  double width = std::sqrt(area * aspect), depth = std::sqrt(area / aspect);
  const int min_cells = options.num_rooms >= 4 ? 2 : 1;  // 4+ rooms need two rows of rooms
  width =
      std::max(width, options.min_room_side_m * ((options.num_rooms + min_cells - 1) / min_cells));
  depth = std::max(depth, options.min_room_side_m * min_cells);
  plan.bounds = Eigen::AlignedBox2d(Eigen::Vector2d(0, 0), Eigen::Vector2d(width, depth));
  plan.rooms.push_back({plan.bounds, ""});

  const Eigen::Vector2d corners[4] = {{0, 0}, {width, 0}, {width, depth}, {0, depth}};
  for (int k = 0; k < 4; ++k) {
    Wall wall;
    wall.id = static_cast<int>(plan.walls.size());
    wall.a = corners[k];
    wall.b = corners[(k + 1) % 4];
    wall.exterior = true;
    plan.walls.push_back(wall);
  }

  // Recursive cuts: split the largest splittable room across its longer side.
  while (static_cast<int>(plan.rooms.size()) < options.num_rooms) {
    int best = -1;
    for (size_t r = 0; r < plan.rooms.size(); ++r) {
      const Eigen::Vector2d size = plan.rooms[r].box.sizes();
      if (size.maxCoeff() < 2 * options.min_room_side_m) continue;
      if (best < 0 || size.prod() > plan.rooms[best].box.sizes().prod()) best = static_cast<int>(r);
    }
    if (best < 0) break;  // no room can be split further
    const Eigen::AlignedBox2d box = plan.rooms[best].box;
    const int axis = box.sizes().x() >= box.sizes().y() ? 0 : 1;
    const double low = box.min()[axis] + options.min_room_side_m,
                 high = box.max()[axis] - options.min_room_side_m;
    const double mid = 0.5 * (box.min()[axis] + box.max()[axis]);
    const double cut = std::clamp(
        rng->Uniform(mid - 0.12 * box.sizes()[axis], mid + 0.12 * box.sizes()[axis]), low, high);
    Eigen::AlignedBox2d first = box, second = box;
    first.max()[axis] = cut;
    second.min()[axis] = cut;
    plan.rooms[best].box = first;
    plan.rooms.push_back({second, ""});
    Wall wall;
    wall.id = static_cast<int>(plan.walls.size());
    wall.a = box.min();
    wall.a[axis] = cut;
    wall.b = box.max();
    wall.b[axis] = cut;
    plan.walls.push_back(wall);
  }

  // Room kinds, largest first.
  std::vector<int> by_area(plan.rooms.size());
  std::iota(by_area.begin(), by_area.end(), 0);
  std::stable_sort(by_area.begin(), by_area.end(), [&](int a, int b) {
    return plan.rooms[a].box.sizes().prod() > plan.rooms[b].box.sizes().prod();
  });
  static const char* kKinds[] = {"living", "kitchen", "bedroom", "office"};
  for (size_t k = 0; k < by_area.size(); ++k) plan.rooms[by_area[k]].kind = kKinds[k % 4];

  // Doors: a random spanning tree over adjacent room pairs (union-find), then maybe one more.
  struct Adjacency {
    int a, b, axis;
    double line, from, to;
  };
  std::vector<Adjacency> adjacent;
  for (int a = 0; a < static_cast<int>(plan.rooms.size()); ++a) {
    for (int b = a + 1; b < static_cast<int>(plan.rooms.size()); ++b) {
      Adjacency edge{a, b, 0, 0, 0, 0};
      if (SharedEdge(
              plan.rooms[a].box, plan.rooms[b].box, &edge.axis, &edge.line, &edge.from, &edge.to) &&
          edge.to - edge.from >= options.door_width_m + 2 * kDoorMargin) {
        adjacent.push_back(edge);
      }
    }
  }
  for (size_t i = adjacent.size(); i > 1; --i)
    std::swap(adjacent[i - 1], adjacent[rng->UniformInt(i)]);
  std::vector<int> parent(plan.rooms.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  bool extra_door = rng->Bernoulli(0.5);
  int door_count = 0;
  for (const Adjacency& edge : adjacent) {
    const bool joins = find(edge.a) != find(edge.b);
    if (!joins) {
      if (!extra_door) continue;
      extra_door = false;
    }
    const int w = FindWall(plan.walls, edge.axis, edge.line, edge.from, edge.to);
    if (w < 0) continue;
    Wall& wall = plan.walls[w];
    Eigen::Vector2d from_point, to_point;
    from_point[edge.axis] = to_point[edge.axis] = edge.line;
    from_point[1 - edge.axis] = edge.from;
    to_point[1 - edge.axis] = edge.to;
    const double s0 = std::min(WallCoordinate(wall, from_point), WallCoordinate(wall, to_point));
    const double s1 = std::max(WallCoordinate(wall, from_point), WallCoordinate(wall, to_point));
    double s_min = 0;
    if (!PlaceOpening(wall, s0, s1, options.door_width_m, kDoorMargin, rng, &s_min)) continue;
    wall.openings.push_back({Opening::Kind::kDoor,
                             1000 + door_count++,
                             s_min,
                             s_min + options.door_width_m,
                             0.0,
                             options.door_height_m});
    Door door;
    door.wall = w;
    door.room_a = edge.a;
    door.room_b = edge.b;
    door.centre = wall.a + wall.direction() * (s_min + 0.5 * options.door_width_m);
    door.normal = Eigen::Vector2d(-wall.direction().y(), wall.direction().x());
    plan.doors.push_back(door);
    parent[find(edge.a)] = find(edge.b);
  }

  // Windows on the exterior walls of each room.
  int window_count = 0;
  for (const Room& room : plan.rooms) {
    for (int w = 0; w < 4; ++w) {
      Wall& wall = plan.walls[w];
      const int axis = std::abs(wall.a.x() - wall.b.x()) < 1e-9 ? 0 : 1;
      const double line = wall.a[axis];
      if (std::abs(room.box.min()[axis] - line) > 1e-9 &&
          std::abs(room.box.max()[axis] - line) > 1e-9)
        continue;
      if (!rng->Bernoulli(options.window_probability)) continue;
      Eigen::Vector2d p0 = room.box.min(), p1 = room.box.max();
      p0[axis] = p1[axis] = line;
      const double s0 = std::min(WallCoordinate(wall, p0), WallCoordinate(wall, p1));
      const double s1 = std::max(WallCoordinate(wall, p0), WallCoordinate(wall, p1));
      const double window_width = std::min(rng->Uniform(0.8, 1.6), s1 - s0 - 2 * kOpeningMargin);
      double s_min = 0;
      if (window_width < 0.6 ||
          !PlaceOpening(wall, s0, s1, window_width, kOpeningMargin, rng, &s_min))
        continue;
      const double sill = rng->Uniform(0.8, 1.0);
      wall.openings.push_back({Opening::Kind::kWindow,
                               2000 + window_count++,
                               s_min,
                               s_min + window_width,
                               sill,
                               std::min(sill + rng->Uniform(1.0, 1.3), plan.wall_height_m - 0.2)});
    }
  }
  for (Wall& wall : plan.walls) {
    std::sort(wall.openings.begin(), wall.openings.end(), [](const Opening& x, const Opening& y) {
      return x.s_min < y.s_min;
    });
  }
  return plan;
}

}  // namespace nbv::scene_gen
