// SPDX-License-Identifier: Apache-2.0
#include "util/parameters.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "util/csv_reader.h"
#include "util/errors.h"
#include "util/yaml_file.h"

namespace nbv {
namespace {

// Shortest text that reads back to the same double ("20", "0.1", "1e-12").
std::string FormatDouble(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

void Flatten(const YAML::Node& node,
             const std::string& prefix,
             const std::string& path,
             std::vector<std::pair<std::string, YAML::Node>>* out) {
  if (node.IsMap()) {
    for (const auto& item : node) {
      if (!item.first.IsScalar()) {
        throw ConfigError(path + ":" + std::to_string(item.first.Mark().line + 1) +
                          ": a parameter name must be a plain word, not a list or mapping");
      }
      const std::string key = item.first.Scalar();
      Flatten(item.second, prefix.empty() ? key : prefix + "." + key, path, out);
    }
  } else {
    out->push_back({prefix, node});
  }
}

}  // namespace

void ParameterSet::Add(const std::string& key, double* value, const std::string& help) {
  AddText(
      key,
      [value] { return FormatDouble(*value); },
      [value](const std::string& text) {
        const auto parsed = ParseDouble(text);
        if (!parsed) throw std::invalid_argument("expected a number, got '" + text + "'");
        *value = *parsed;
      },
      {},
      help);
}

void ParameterSet::Add(const std::string& key, int* value, const std::string& help) {
  AddText(
      key,
      [value] { return std::to_string(*value); },
      [value](const std::string& text) {
        const auto parsed = ParseInt64(text);
        if (!parsed || *parsed < INT32_MIN || *parsed > INT32_MAX) {
          throw std::invalid_argument("expected an integer, got '" + text + "'");
        }
        *value = static_cast<int>(*parsed);
      },
      {},
      help);
}

void ParameterSet::Add(const std::string& key, uint64_t* value, const std::string& help) {
  AddText(
      key,
      [value] { return std::to_string(*value); },
      [value](const std::string& text) {
        const auto parsed = ParseUInt64(text);
        if (!parsed)
          throw std::invalid_argument("expected a non-negative integer, got '" + text + "'");
        *value = *parsed;
      },
      {},
      help);
}

void ParameterSet::Add(const std::string& key, bool* value, const std::string& help) {
  AddText(
      key,
      [value] { return *value ? "true" : "false"; },
      [value](const std::string& text) {
        if (text == "true" || text == "True") {
          *value = true;
        } else if (text == "false" || text == "False") {
          *value = false;
        } else {
          throw std::invalid_argument("expected true or false, got '" + text + "'");
        }
      },
      {"true", "false"},
      help);
}

void ParameterSet::Add(const std::string& key, std::string* value, const std::string& help) {
  AddText(
      key,
      [value] { return *value; },
      [value](const std::string& text) { *value = text; },
      {},
      help);
}

void ParameterSet::AddText(const std::string& key,
                           std::function<std::string()> get,
                           std::function<void(const std::string&)> set,
                           const std::vector<std::string>& choices,
                           const std::string& help) {
  if (entries_.count(key) > 0) throw std::logic_error("parameter '" + key + "' registered twice");
  auto checked_set = [set, choices](const std::string& text) {
    if (!choices.empty() && std::find(choices.begin(), choices.end(), text) == choices.end()) {
      std::string list;
      for (const std::string& choice : choices) list += (list.empty() ? "" : ", ") + choice;
      throw std::invalid_argument("'" + text + "' is not one of: " + list);
    }
    set(text);
  };
  std::string full_help = help;
  if (!choices.empty() && choices.size() > 2) {
    full_help += " (";
    for (size_t i = 0; i < choices.size(); ++i) full_help += (i ? "|" : "") + choices[i];
    full_help += ")";
  }
  entries_[key] = {std::move(get), checked_set, full_help};
  order_.push_back(key);
}

void ParameterSet::Apply(const std::string& key,
                         const std::string& value,
                         const std::string& where) {
  const auto it = entries_.find(key);
  if (it == entries_.end()) throw ConfigError(where + ": unknown parameter '" + key + "'");
  try {
    it->second.set(value);
    assigned_.insert(key);
  } catch (const std::invalid_argument& error) {
    throw ConfigError(where + ": parameter '" + key + "': " + error.what());
  } catch (const ConfigError& error) {
    throw ConfigError(where + ": parameter '" + key + "': " + error.what());
  }
}

void ParameterSet::ApplyNode(const std::string& path, const void* opaque) {
  const YAML::Node& root = *static_cast<const YAML::Node*>(opaque);
  if (root.IsNull()) return;
  if (!root.IsMap())
    throw ConfigError(path + ":" + std::to_string(root.Mark().line + 1) +
                      ": expected a mapping of parameters");
  std::vector<std::pair<std::string, YAML::Node>> values;
  Flatten(root, "", path, &values);
  for (const auto& [key, node] : values) {
    const std::string where = path + ":" + std::to_string(node.Mark().line + 1);
    if (!node.IsScalar())
      throw ConfigError(where + ": parameter '" + key + "' must be a single value");
    Apply(key, node.Scalar(), where);
  }
}

void ParameterSet::LoadYaml(const std::string& path) {
  const YAML::Node root = LoadYamlFile(path);
  ApplyNode(path, &root);
}

void ParameterSet::LoadRosYaml(const std::string& path, const std::string& node) {
  const YAML::Node root = LoadYamlFile(path);
  if (root.IsNull()) return;
  if (!root.IsMap())
    throw ConfigError(path + ": expected '<node>: ros__parameters: {...}' sections");
  for (const std::string& section : {std::string("/**"), node}) {
    if (!root[section]) continue;
    const YAML::Node parameters = root[section]["ros__parameters"];
    if (!parameters) {
      throw ConfigError(path + ":" + std::to_string(root[section].Mark().line + 1) + ": section '" +
                        section + "' has no ros__parameters");
    }
    ApplyNode(path, &parameters);
  }
}

void ParameterSet::Set(const std::string& assignment) {
  const size_t equals = assignment.find('=');
  if (equals == std::string::npos || equals == 0) {
    throw ConfigError("--set '" + assignment + "': expected key=value");
  }
  Apply(assignment.substr(0, equals),
        assignment.substr(equals + 1),
        "--set " + assignment.substr(0, equals));
}

std::string ParameterSet::ToYaml() const {
  // Nested output: consecutive keys that share a prefix are grouped under it.
  std::ostringstream out;
  std::vector<std::string> open;  // current nesting
  for (const std::string& key : order_) {
    std::vector<std::string> parts;
    std::stringstream stream(key);
    for (std::string part; std::getline(stream, part, '.');) parts.push_back(part);
    size_t common = 0;
    while (common < open.size() && common + 1 < parts.size() && open[common] == parts[common])
      ++common;
    open.resize(common);
    for (size_t level = common; level + 1 < parts.size(); ++level) {
      out << std::string(2 * level, ' ') << parts[level] << ":\n";
      open.push_back(parts[level]);
    }
    const Entry& entry = entries_.at(key);
    std::string value = entry.get();
    if (value.empty()) value = "\"\"";
    out << std::string(2 * (parts.size() - 1), ' ') << parts.back() << ": " << value << "  # "
        << entry.help << "\n";
  }
  return out.str();
}

std::map<std::string, std::string> ParameterSet::Values() const {
  std::map<std::string, std::string> values;
  for (const auto& [key, entry] : entries_) values[key] = entry.get();
  return values;
}

}  // namespace nbv
