// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "util/parameters.h"

namespace nbv::scene_gen {

// Generator settings drawn per scene from documented ranges, so that a training set varies in
// rooms, clutter, walks, point densities and SLAM noise instead of repeating one preset.
// A ranges file is YAML, one generator parameter (nbv_sim --print-config) per entry:
//
//   layout.floor_plan.num_rooms: {integer: [1, 8]}      # lo..hi inclusive
//   layout.furniture.clutter: {uniform: [0.3, 1.8]}     # lo..hi, to 4 significant digits
//   walk.look_around_deg: {choice: [15, 35, 55]}        # one of the listed values
//
// Each scene's values come from its seed and the key alone (not from the file's order or the other
// entries), so adding a range leaves every other drawn value unchanged.
class SettingRanges {
 public:
  // Parses `path`; every key must be one of `parameters`. Throws ConfigError naming the file, the
  // line and the key for an unknown key, a malformed entry or a range with lo > hi.
  static SettingRanges Load(const std::string& path, const ParameterSet& parameters);

  // The "key=value" assignments of the scene of this seed, in the file's order (for
  // ParameterSet::Set; scene.json records the resulting values).
  std::vector<std::string> Draw(uint64_t seed) const;

  size_t size() const { return ranges_.size(); }

 private:
  enum class Kind { kUniform, kInteger, kChoice };
  struct Range {
    std::string key;
    Kind kind = Kind::kUniform;
    double low = 0, high = 0;          // kUniform, kInteger
    std::vector<std::string> choices;  // kChoice
  };
  std::vector<Range> ranges_;
};

}  // namespace nbv::scene_gen
