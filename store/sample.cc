// SPDX-License-Identifier: Apache-2.0
#include "store/sample.h"

#include <cstdio>

#include "util/errors.h"

namespace nbv::store {

std::string SampleKey(const std::string& scene_id, int snippet_id) {
  if (scene_id.empty() || scene_id.find_first_of("./ \t\n") != std::string::npos) {
    throw ConfigError("scene id '" + scene_id + "' cannot be a store key (no '.', '/' or spaces)");
  }
  char suffix[16];
  std::snprintf(suffix, sizeof(suffix), "_%06d", snippet_id);
  return scene_id + suffix;
}

}  // namespace nbv::store
