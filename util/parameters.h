// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "util/enum_names.h"

namespace nbv {

// The one parameter loader of the project (COLMAP's OptionManager in spirit). A tool or component
// registers the fields of its options structs under dotted keys ("candidates.num_samples"); the
// structs stay the only source of defaults. Values then come from a YAML file (nested maps
// flatten to dotted keys, ROS 2 params style) and from "key=value" overrides, in that order.
// Unknown keys and malformed values throw ConfigError naming the file, line and key.
class ParameterSet {
 public:
  // Registers a field; the pointer must outlive the set. `help` says meaning, unit and range.
  void Add(const std::string& key, double* value, const std::string& help);
  void Add(const std::string& key, int* value, const std::string& help);
  void Add(const std::string& key, uint64_t* value, const std::string& help);
  void Add(const std::string& key, bool* value, const std::string& help);
  void Add(const std::string& key, std::string* value, const std::string& help);
  // An enum (or any value) through its text form; `choices` lists the accepted names.
  void AddText(const std::string& key,
               std::function<std::string()> get,
               std::function<void(const std::string&)> set,
               const std::vector<std::string>& choices,
               const std::string& help);

  // An enum through its one name table (util/enum_names.h); `names` must outlive the set.
  template <typename Enum>
  void AddEnum(const std::string& key,
               Enum* value,
               const EnumNames<Enum>& names,
               const std::string& help) {
    AddText(
        key,
        [value, &names] { return names.Name(*value); },
        [value, &names](const std::string& text) { *value = names.Parse(text); },
        names.Names(),
        help);
  }

  // Applies a YAML file. Throws ConfigError("<file>:<line>: unknown parameter 'x'") etc.
  void LoadYaml(const std::string& path);
  // Applies a ROS 2 style parameter file: the maps under "/**: ros__parameters" (every node) and
  // then "<node>: ros__parameters"; other nodes' sections are ignored.
  void LoadRosYaml(const std::string& path, const std::string& node);
  // Applies one "key=value" override (value in YAML syntax).
  void Set(const std::string& assignment);

  // The current values as a YAML document with the help texts as comments (--print-config).
  std::string ToYaml() const;
  // True once a file or an override assigned `key` (even to its default value).
  bool WasSet(const std::string& key) const { return assigned_.count(key) > 0; }

  // The current values as flat "key: value" pairs, sorted by key (for signatures).
  std::map<std::string, std::string> Values() const;

 private:
  struct Entry {
    std::function<std::string()> get;
    std::function<void(const std::string&)> set;  // throws std::invalid_argument with the rule
    std::string help;
  };
  void Apply(const std::string& key, const std::string& value, const std::string& where);
  void ApplyNode(const std::string& path, const void* node);  // a YAML::Node of parameters

  std::map<std::string, Entry> entries_;
  std::vector<std::string> order_;  // registration order, for printing
  std::set<std::string> assigned_;  // keys a file or an override set
};

}  // namespace nbv
