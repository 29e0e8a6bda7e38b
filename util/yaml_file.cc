// SPDX-License-Identifier: Apache-2.0
#include "util/yaml_file.h"

#include "util/errors.h"

namespace nbv {

YAML::Node LoadYamlFile(const std::string& path) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot open");
  } catch (const YAML::Exception& error) {
    throw ConfigError(path + ":" + std::to_string(error.mark.line + 1) +
                      ": invalid YAML: " + error.msg);
  }
}

}  // namespace nbv
