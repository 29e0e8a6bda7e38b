// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

#include "tests/support/temp_dir.h"

namespace nbv::testing {

// The scenes the DDS pipeline tests label and the store nbv_label builds from them offline, which
// every pipeline's store must equal byte for byte.
struct PipelineFixture {
  TempDir dir;
  std::vector<std::string> scenes;
  std::string reference_store;
};

// Two small synthetic scenes and their reference store, built once per process (the mesh cache
// is the fixture's own: NBV_CACHE_DIR).
const PipelineFixture& PipelineScenes();

// "scene_dirs=a,b" for sensor_replay.
std::string SceneList(const std::vector<std::string>& scenes);

// Samples of `store` durable but not finalised yet (pending/*.tar).
size_t Pending(const std::string& store);
// True once the store holds `count` pending samples; false after 60 s.
bool WaitForPending(const std::string& store, size_t count);

// CHECKs that `store` equals `reference` byte for byte (manifest, index, shards) and verifies.
void CheckSameAsReference(const std::string& store,
                          const std::string& reference = PipelineScenes().reference_store);

}  // namespace nbv::testing
