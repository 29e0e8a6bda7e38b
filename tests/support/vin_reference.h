// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <vector>

namespace nbv::testing {

// What vin_scorer publishes for one snippet, computed in this process with the library the
// component wraps: the scene's snippet, its candidates (default options, pruned on the prepared
// mesh), the candidate camera of its RGB calibration, and VinScorer::Score of run `run_dir`. Kept
// out of the tests' own files so that they do not include LibTorch (whose glog CHECK macro would
// replace Catch's).
struct ReferenceScores {
  std::vector<float> expected_score, expected_rri;
  int best_index = -1;
};
ReferenceScores ScoreInProcess(const std::string& scene_dir,
                               const std::string& run_dir,
                               int snippet);

}  // namespace nbv::testing
