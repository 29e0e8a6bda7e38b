// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "util/parameters.h"

namespace nbv {

// The parameter options every command-line tool shares: --config FILE (YAML), --set key=value
// (repeatable, applied after the file) and --print-config. Header-only, for executables that link
// CLI11.
struct ParameterCli {
  std::string config;
  std::vector<std::string> overrides;
  bool print_config = false;

  // Adds the three options to a CLI11 app or subcommand; `what` names the parameters in the help.
  void AddTo(CLI::App* app, const std::string& what = "parameters") {
    app->add_option("--config", config, "YAML file of " + what + " (see --print-config)");
    app->add_option("--set", overrides, "Override a parameter: key=value (repeatable)");
    app->add_flag(
        "--print-config", print_config, "Print every parameter with its value (YAML) and exit");
  }
  // Applies --config, then every --set in order.
  void Apply(ParameterSet* parameters) const {
    if (!config.empty()) parameters->LoadYaml(config);
    for (const std::string& assignment : overrides) parameters->Set(assignment);
  }
};

}  // namespace nbv
