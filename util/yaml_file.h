// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

namespace nbv {

// A YAML file's root node. Throws ConfigError "PATH: cannot open" or "PATH:LINE: invalid YAML:
// ...". For the .cc files that read YAML themselves (link yaml-cpp); others use ParameterSet.
YAML::Node LoadYamlFile(const std::string& path);

}  // namespace nbv
