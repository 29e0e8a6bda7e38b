// SPDX-License-Identifier: Apache-2.0
#include "components/launch/launch_description.h"

#include <cstdlib>

#include "util/errors.h"
#include "util/yaml_file.h"

namespace nbv::launch {
namespace {

std::string Where(const std::string& path, const YAML::Node& node) {
  return path + ":" + std::to_string(node.Mark().line + 1);
}

// The nbv_container command of a `container:` list of {node, args, required} entries.
std::vector<std::string> ContainerCommand(const std::string& path, const YAML::Node& container) {
  if (!container.IsSequence() || container.size() == 0) {
    throw ConfigError(Where(path, container) +
                      ": field 'container' must list at least one {node: NAME, args: [...]}");
  }
  std::vector<std::string> until, nodes;
  for (const YAML::Node& entry : container) {
    if (!entry.IsMap() || !entry["node"]) {
      throw ConfigError(Where(path, entry) + ": every container entry needs 'node'");
    }
    const std::string name = entry["node"].as<std::string>();
    nodes.insert(nodes.end(), {"--node", name});
    if (entry["args"]) {
      if (!entry["args"].IsSequence()) {
        throw ConfigError(Where(path, entry["args"]) + ": field 'args' must be a list");
      }
      for (const YAML::Node& arg : entry["args"])
        nodes.push_back(ExpandVariables(arg.as<std::string>()));
    }
    if (entry["required"] && entry["required"].as<bool>())
      until.insert(until.end(), {"--until", name});
  }
  std::vector<std::string> command = {"nbv_container"};
  command.insert(command.end(), until.begin(), until.end());
  command.insert(command.end(), nodes.begin(), nodes.end());
  return command;
}

}  // namespace

std::string ExpandVariables(const std::string& text) {
  std::string out;
  for (size_t i = 0; i < text.size();) {
    if (text.compare(i, 2, "${") != 0) {
      out += text[i++];
      continue;
    }
    const size_t close = text.find('}', i);
    if (close == std::string::npos) throw ConfigError("unterminated ${ in '" + text + "'");
    std::string name = text.substr(i + 2, close - i - 2), fallback;
    const size_t dash = name.find(":-");
    const bool has_default = dash != std::string::npos;
    if (has_default) {
      fallback = name.substr(dash + 2);
      name = name.substr(0, dash);
    }
    const char* value = std::getenv(name.c_str());
    if (value == nullptr && !has_default)
      throw ConfigError("environment variable " + name + " is not set (in '" + text + "')");
    out += value != nullptr ? value : fallback;
    i = close + 1;
  }
  return out;
}

LaunchDescription LoadLaunchDescription(const std::string& path) {
  const YAML::Node root = LoadYamlFile(path);
  LaunchDescription description;
  if (root["environment"]) {
    for (const auto& item : root["environment"]) {
      description.environment[item.first.as<std::string>()] =
          ExpandVariables(item.second.as<std::string>());
    }
  }
  if (root["max_restarts"]) description.max_restarts = root["max_restarts"].as<int>();
  const YAML::Node processes = root["processes"];
  if (!processes || !processes.IsSequence() || processes.size() == 0) {
    throw ConfigError(path + ": field 'processes' must list at least one process");
  }
  for (const YAML::Node& node : processes) {
    ProcessSpec spec;
    if (!node["name"]) throw ConfigError(Where(path, node) + ": every process needs a 'name'");
    spec.name = node["name"].as<std::string>();
    const bool has_command = static_cast<bool>(node["command"]);
    const bool has_container = static_cast<bool>(node["container"]);
    if (has_command == has_container) {
      throw ConfigError(Where(path, node) + ": process '" + spec.name +
                        "' needs exactly one of 'command' and 'container'");
    }
    if (has_command) {
      if (!node["command"].IsSequence() || node["command"].size() == 0) {
        throw ConfigError(Where(path, node["command"]) +
                          ": field 'command' must be a non-empty list");
      }
      for (const YAML::Node& arg : node["command"])
        spec.command.push_back(ExpandVariables(arg.as<std::string>()));
    } else {
      spec.command = ContainerCommand(path, node["container"]);
    }
    const std::string restart = node["restart"] ? node["restart"].as<std::string>() : "never";
    if (restart != "never" && restart != "on-failure") {
      throw ConfigError(Where(path, node["restart"]) +
                        ": field 'restart' must be never or on-failure, not '" + restart + "'");
    }
    spec.restart_on_failure = restart == "on-failure";
    spec.required = node["required"] && node["required"].as<bool>();
    description.processes.push_back(spec);
  }
  return description;
}

}  // namespace nbv::launch
