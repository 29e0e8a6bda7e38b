// SPDX-License-Identifier: Apache-2.0
#include "planner/tool_parameters.h"

#include <string>

#include "util/errors.h"

namespace nbv::planner {

ToolParameters::ToolParameters() {
  oracle::RegisterParameters(&labeler, &parameters);
  RegisterParameters(&episode, &parameters);
  vin::RegisterParameters(&policy.features, &parameters);
}

void ToolParameters::SetThreads(int threads) {
  if (threads <= 0) return;
  parameters.Set("num_threads=" + std::to_string(threads));
  parameters.Set("vin.num_threads=" + std::to_string(threads));
}

void ToolParameters::Check() const {
  std::string error;
  if (!episode.Check(&error) || !labeler.Check(&error) || !policy.features.Check(&error)) {
    throw ConfigError(error);
  }
}

}  // namespace nbv::planner
