// SPDX-License-Identifier: Apache-2.0
#include "util/index_range.h"

#include <limits>

#include "util/csv_reader.h"
#include "util/errors.h"

namespace nbv {

IndexRange ParseIndexRange(const std::string& text, const std::string& flag) {
  const size_t colon = text.find(':');
  const auto a = ParseInt64(text.substr(0, colon));
  const auto b =
      colon == std::string::npos ? std::optional<int64_t>() : ParseInt64(text.substr(colon + 1));
  const bool a_empty = colon == 0, b_empty = colon != std::string::npos && colon + 1 == text.size();
  const auto fits = [](const std::optional<int64_t>& v) {
    return !v || (*v >= 0 && *v <= std::numeric_limits<int>::max());
  };
  if (colon == std::string::npos || (!a && !a_empty) || (!b && !b_empty) || !fits(a) || !fits(b)) {
    throw ConfigError(flag + " '" + text + "': expected A:B, A: or :B with indices >= 0");
  }
  IndexRange range;
  range.first = a ? static_cast<int>(*a) : 0;
  range.end = b ? static_cast<int>(*b) : -1;
  return range;
}

}  // namespace nbv
