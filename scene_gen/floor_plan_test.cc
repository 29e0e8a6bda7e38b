// SPDX-License-Identifier: Apache-2.0
#include "scene_gen/floor_plan.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

namespace nbv::scene_gen {
namespace {

// Rooms a walker reaches from room 0 through the plan's doors (breadth first over the doors).
int ReachableRooms(const FloorPlan& plan) {
  std::vector<bool> reached(plan.rooms.size(), false);
  std::vector<int> frontier = {0};
  reached[0] = true;
  while (!frontier.empty()) {
    const int room = frontier.back();
    frontier.pop_back();
    for (const Door& door : plan.doors) {
      for (const auto& [from, to] :
           {std::pair{door.room_a, door.room_b}, {door.room_b, door.room_a}}) {
        if (from == room && !reached[static_cast<size_t>(to)]) {
          reached[static_cast<size_t>(to)] = true;
          frontier.push_back(to);
        }
      }
    }
  }
  return static_cast<int>(std::count(reached.begin(), reached.end(), true));
}

TEST_CASE("GenerateFloorPlan: up to 10 rooms, each reachable through doors, tiling the house",
          "[scene_gen]") {
  for (int rooms = 1; rooms <= 10; ++rooms) {
    for (uint64_t seed = 1; seed <= 200; ++seed) {
      CAPTURE(rooms, seed);
      FloorPlanOptions options;
      options.num_rooms = rooms;
      Rng rng(seed);
      const FloorPlan plan = GenerateFloorPlan(options, &rng);
      // Recursive halving can leave no room wide enough to split again: then the plan holds fewer
      // rooms than asked (nbv_sim reports the count it got), never more. The lower bound is a
      // regression guard, the worst these seeds gave (3 -> 2, 6 -> 4, 9 -> 6).
      const int got = static_cast<int>(plan.rooms.size());
      CHECK(got <= rooms);
      CHECK(3 * got >= 2 * rooms);
      CHECK(ReachableRooms(plan) == got);
      // The rooms tile the house's rectangle: their areas add up to it, none thinner than allowed.
      double area = 0;
      for (const Room& room : plan.rooms) {
        area += room.box.sizes().prod();
        CHECK(room.box.sizes().minCoeff() >= options.min_room_side_m - 1e-9);
      }
      CHECK(area == Approx(plan.bounds.sizes().prod()));
    }
  }
  FloorPlanOptions too_many;
  too_many.num_rooms = 11;
  std::string error;
  CHECK_FALSE(too_many.Check(&error));
  CHECK(error.find("num_rooms = 11") != std::string::npos);
}

}  // namespace
}  // namespace nbv::scene_gen
