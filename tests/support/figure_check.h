// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

namespace nbv::testing {

// CHECKs that `path` is a PNG that decodes, at least `min_width` x `min_height` pixels, and not
// blank (its pixels are not all one value): a figure, not merely a file.
void CheckFigure(const std::string& path, int min_width = 200, int min_height = 150);

}  // namespace nbv::testing
