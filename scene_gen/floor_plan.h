// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "util/random.h"

namespace nbv::scene_gen {

struct FloorPlanOptions {
  int num_rooms = 3;               // rooms on the plan, [1, 10]
  double min_room_side_m = 2.8;    // no room is narrower
  double min_room_area_m2 = 12.0;  // room areas are drawn in [min, max]
  double max_room_area_m2 = 22.0;
  double wall_thickness_m = 0.10;
  double min_wall_height_m = 2.5;  // ceiling height is drawn in [min, max]
  double max_wall_height_m = 2.9;
  double door_width_m = 1.1;  // wide enough to walk through with 0.3 m camera clearance
  double door_height_m = 2.1;
  double window_probability = 0.7;  // per exterior wall of a room

  bool Check(std::string* error) const;
};

// An opening in a wall, in the wall's coordinates: s along the wall from its start, z up.
struct Opening {
  enum class Kind { kDoor, kWindow };
  Kind kind = Kind::kDoor;
  int id = 0;  // 1000 + k for doors, 2000 + k for windows (as ASE scene language)
  double s_min = 0, s_max = 0, z_min = 0, z_max = 0;
};

// An axis-aligned wall from a to b (on its centre line) with its openings sorted by s.
struct Wall {
  int id = 0;
  Eigen::Vector2d a = Eigen::Vector2d::Zero(), b = Eigen::Vector2d::Zero();
  bool exterior = false;
  std::vector<Opening> openings;

  double length() const { return (b - a).norm(); }
  Eigen::Vector2d direction() const { return (b - a).normalized(); }
};

struct Room {
  Eigen::AlignedBox2d box;  // between wall centre lines
  std::string kind;         // living, kitchen, bedroom, office
};

// A door between two rooms: the points a walker passes through.
struct Door {
  int wall = 0;
  int room_a = 0, room_b = 0;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  Eigen::Vector2d normal = Eigen::Vector2d::Zero();  // across the wall
};

struct FloorPlan {
  Eigen::AlignedBox2d bounds;
  double wall_height_m = 2.7;
  double wall_thickness_m = 0.1;
  std::vector<Room> rooms;
  std::vector<Wall> walls;
  std::vector<Door> doors;
};

// A rectangular house split into rooms by recursive cuts (at most num_rooms: a plan whose rooms
// are all too narrow to split again holds fewer: over seeds 1-200, 7.5 % of 3-room plans, 28 % of
// 5-room and 4-26 % of 6-10 room ones), doors along a random spanning tree of
// the room adjacency (so every room is reachable) plus possibly one more, windows on exterior
// walls. World frame: z up, floor at z = 0, metres.
FloorPlan GenerateFloorPlan(const FloorPlanOptions& options, Rng* rng);

}  // namespace nbv::scene_gen
