// SPDX-License-Identifier: Apache-2.0
#include "scene_gen/setting_ranges.h"

#include <catch2/catch.hpp>
#include <map>
#include <set>

#include "scene_gen/scene_generator.h"
#include "tests/support/temp_dir.h"
#include "util/errors.h"

namespace nbv::scene_gen {
namespace {

std::map<std::string, std::string> AsMap(const std::vector<std::string>& assignments) {
  std::map<std::string, std::string> values;
  for (const std::string& a : assignments)
    values[a.substr(0, a.find('='))] = a.substr(a.find('=') + 1);
  return values;
}

TEST_CASE("Setting ranges: each scene draws its settings from its seed, inside the ranges",
          "[scene_gen]") {
  SceneGeneratorOptions options;
  ParameterSet parameters;
  RegisterParameters(&options, &parameters);
  testing::TempDir dir;
  testing::WriteText(dir.File("ranges.yaml"),
                     "layout.floor_plan.num_rooms: {integer: [1, 8]}\n"
                     "layout.furniture.clutter: {uniform: [0.3, 1.8]}\n"
                     "walk.look_around_deg: {choice: [15, 35]}\n");
  const SettingRanges ranges = SettingRanges::Load(dir.File("ranges.yaml"), parameters);
  REQUIRE(ranges.size() == 3);
  std::set<std::string> rooms, looks;
  for (uint64_t seed = 0; seed < 200; ++seed) {
    const std::vector<std::string> drawn = ranges.Draw(seed);
    CHECK(drawn == ranges.Draw(seed));
    REQUIRE(drawn.size() == 3);
    CHECK(drawn[0].rfind("layout.floor_plan.num_rooms=", 0) == 0);  // the file's order
    const auto values = AsMap(drawn);
    rooms.insert(values.at("layout.floor_plan.num_rooms"));
    looks.insert(values.at("walk.look_around_deg"));
    const double clutter = std::stod(values.at("layout.furniture.clutter"));
    CHECK(clutter >= 0.3);
    CHECK(clutter <= 1.8);
    for (const std::string& assignment : drawn) parameters.Set(assignment);  // all valid values
    std::string error;
    CHECK(options.Check(&error));
  }
  CHECK(rooms == std::set<std::string>{"1", "2", "3", "4", "5", "6", "7", "8"});  // inclusive
  CHECK(looks == std::set<std::string>{"15", "35"});

  // A value depends on its seed and key only: another entry leaves it as it was.
  testing::WriteText(dir.File("more.yaml"),
                     "walk.duration_s: {uniform: [6, 14]}\n"
                     "layout.furniture.clutter: {uniform: [0.3, 1.8]}\n");
  const SettingRanges more = SettingRanges::Load(dir.File("more.yaml"), parameters);
  CHECK(AsMap(more.Draw(7)).at("layout.furniture.clutter") ==
        AsMap(ranges.Draw(7)).at("layout.furniture.clutter"));
  CHECK(AsMap(ranges.Draw(7)) != AsMap(ranges.Draw(8)));
}

TEST_CASE("Setting ranges: a bad entry is refused naming the file, line and key", "[scene_gen]") {
  SceneGeneratorOptions options;
  ParameterSet parameters;
  RegisterParameters(&options, &parameters);
  testing::TempDir dir;
  const auto refused = [&](const std::string& text, const std::string& message) {
    testing::WriteText(dir.File("r.yaml"), "walk.duration_s: {uniform: [6, 14]}\n" + text);
    CHECK_THROWS_WITH(SettingRanges::Load(dir.File("r.yaml"), parameters),
                      Catch::Contains(dir.File("r.yaml") + ":2: ") && Catch::Contains(message));
  };
  refused("walk.no_such_key: {uniform: [0, 1]}\n", "walk.no_such_key: not a generator parameter");
  refused("layout.furniture.clutter: {uniform: [2, 1]}\n", "lo > hi");
  refused("layout.furniture.clutter: {uniform: [0, .nan]}\n", "finite number");
  refused("layout.furniture.clutter: {gaussian: [0, 1]}\n", "unknown range kind 'gaussian'");
  refused("layout.furniture.clutter: [0, 1]\n", "expected {uniform");
  refused("layout.floor_plan.num_rooms: {integer: [1.5, 3]}\n", "whole numbers");
  refused("walk.duration_s: {uniform: [1, 2]}\n", "given twice");
  CHECK_THROWS_WITH(SettingRanges::Load(dir.File("missing.yaml"), parameters),
                    Catch::Contains("missing.yaml: cannot read"));
}

}  // namespace
}  // namespace nbv::scene_gen
