// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <map>
#include <string>
#include <vector>

namespace nbv::launch {

// One process of a launch description.
struct ProcessSpec {
  std::string name;
  std::vector<std::string> command;  // command[0] is looked up next to nbv_launch if not a path
  bool restart_on_failure = false;   // restart (at most max_restarts times) if it exits non-zero
  bool required = false;             // the launch ends when every required process has exited
};

// A launch file (YAML):
//   environment: {NAME: value, ...}          # ${VAR} expands from the environment
//   processes:
//     - {name: n, command: [exe, arg, ...], restart: on-failure|never, required: true|false}
//     - name: n                              # several components in one nbv_container process
//       container:
//         - {node: store_writer, args: [--set, ...], required: true}  # ends when these return
//         - {node: mesh_oracle, args: [...]}
//       restart: on-failure
//       required: true
// Processes start in order and stop in reverse order. Throws ConfigError naming file, line, field.
struct LaunchDescription {
  std::map<std::string, std::string> environment;
  std::vector<ProcessSpec> processes;
  int max_restarts = 5;
};

LaunchDescription LoadLaunchDescription(const std::string& path);

// Expands ${VAR} and ${VAR:-default} from the environment; an unset variable without default
// throws ConfigError naming it.
std::string ExpandVariables(const std::string& text);

}  // namespace nbv::launch
