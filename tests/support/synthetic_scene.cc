// SPDX-License-Identifier: Apache-2.0
#include "tests/support/synthetic_scene.h"

#include "scene_gen/scene_generator.h"
#include "tests/support/temp_dir.h"

namespace nbv::testing {

const std::string& SmallSyntheticScene() {
  static TempDir dir;
  static const std::string path = [] {
    scene_gen::SceneGeneratorOptions options;
    options.layout.floor_plan.num_rooms = 2;
    options.walk.duration_s = 6.0;
    scene_gen::GenerateScene(options, 5, dir.File("5"));
    return dir.File("5");
  }();
  return path;
}

}  // namespace nbv::testing
