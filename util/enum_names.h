// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "util/errors.h"

namespace nbv {

// The one table of an enum's names: printing, parsing and the parameter loader's choices all read
// it, so a name is spelled in exactly one place. `what` names the enum in errors ("view mode").
template <typename Enum>
class EnumNames {
 public:
  EnumNames(std::string what, std::vector<std::pair<Enum, std::string>> entries)
      : what_(std::move(what)), entries_(std::move(entries)) {}

  const std::string& Name(Enum value) const {
    for (const auto& [entry, name] : entries_) {
      if (entry == value) return name;
    }
    throw ConfigError(what_ + ": a value without a name (" +
                      std::to_string(static_cast<long long>(value)) + ")");
  }
  // Throws ConfigError naming the enum, the text and every accepted name.
  Enum Parse(const std::string& name) const {
    for (const auto& [entry, entry_name] : entries_) {
      if (entry_name == name) return entry;
    }
    std::string known;
    for (const std::string& choice : Names()) known += (known.empty() ? "" : ", ") + choice;
    throw ConfigError("unknown " + what_ + " '" + name + "'; expected one of: " + known);
  }
  std::vector<std::string> Names() const {
    std::vector<std::string> names;
    for (const auto& entry : entries_) names.push_back(entry.second);
    return names;
  }

 private:
  std::string what_;
  std::vector<std::pair<Enum, std::string>> entries_;
};

}  // namespace nbv
