// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

namespace nbv::testing {

// A small synthetic scene (2 rooms, 6 s walk: 5 snippets) generated once per test process into a
// temporary directory that lives until the process ends. For tests that need a real scene on disk.
const std::string& SmallSyntheticScene();

}  // namespace nbv::testing
