// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>

namespace nbv {

// A half-open range of indices [first, end) written "A:B", "A:" or ":B"; end < 0 means "to the
// last one".
struct IndexRange {
  int first = 0;
  int end = -1;
};

// Throws ConfigError naming `flag` (e.g. "--snippets") for text of another form.
IndexRange ParseIndexRange(const std::string& text, const std::string& flag);

}  // namespace nbv
