// SPDX-License-Identifier: Apache-2.0
#include "util/parameters.h"

#include <catch2/catch.hpp>

#include "tests/support/temp_dir.h"
#include "util/errors.h"

namespace nbv {
namespace {

struct Options {
  double radius_m = 0.5;
  int count = 60;
  bool enabled = true;
  std::string mode = "away";
};

ParameterSet Register(Options* options) {
  ParameterSet parameters;
  parameters.Add("shell.radius_m", &options->radius_m, "radius, m");
  parameters.Add("shell.count", &options->count, "samples");
  parameters.Add("enabled", &options->enabled, "switch");
  parameters.AddText(
      "shell.mode",
      [options] { return options->mode; },
      [options](const std::string& v) { options->mode = v; },
      {"away", "towards", "forward"},
      "view mode");
  return parameters;
}

TEST_CASE("ParameterSet: YAML nesting, overrides and printing", "[util]") {
  testing::TempDir dir;
  testing::WriteText(dir.File("p.yaml"),
                     "shell:\n  radius_m: 1.25\n  mode: towards\nenabled: false\n");
  Options options;
  ParameterSet parameters = Register(&options);
  parameters.LoadYaml(dir.File("p.yaml"));
  CHECK(options.radius_m == 1.25);
  CHECK(options.mode == "towards");
  CHECK_FALSE(options.enabled);
  CHECK(options.count == 60);
  parameters.Set("shell.count=12");
  CHECK(options.count == 12);
  const std::string yaml = parameters.ToYaml();
  CHECK(yaml.find("shell:\n  radius_m: 1.25  # radius, m\n") != std::string::npos);
  // The printed configuration reads back to the same values.
  testing::WriteText(dir.File("printed.yaml"), yaml);
  Options reread;
  ParameterSet again = Register(&reread);
  again.LoadYaml(dir.File("printed.yaml"));
  CHECK(again.Values() == parameters.Values());
}

TEST_CASE("ParameterSet: unknown keys and bad values name file, line and key", "[util]") {
  testing::TempDir dir;
  Options options;
  ParameterSet parameters = Register(&options);
  testing::WriteText(dir.File("unknown.yaml"), "shell:\n  radius_m: 1\n  colour: red\n");
  CHECK_THROWS_WITH(
      parameters.LoadYaml(dir.File("unknown.yaml")),
      Catch::Contains("unknown.yaml:3") && Catch::Contains("unknown parameter 'shell.colour'"));
  testing::WriteText(dir.File("bad.yaml"), "shell:\n  count: many\n");
  CHECK_THROWS_WITH(parameters.LoadYaml(dir.File("bad.yaml")),
                    Catch::Contains("bad.yaml:2") && Catch::Contains("'shell.count'") &&
                        Catch::Contains("integer"));
  testing::WriteText(dir.File("choice.yaml"), "shell: {mode: sideways}\n");
  CHECK_THROWS_WITH(parameters.LoadYaml(dir.File("choice.yaml")),
                    Catch::Contains("not one of: away, towards, forward"));
  testing::WriteText(dir.File("broken.yaml"), "shell: [1, 2\n");
  CHECK_THROWS_WITH(parameters.LoadYaml(dir.File("broken.yaml")), Catch::Contains("invalid YAML"));
  CHECK_THROWS_AS(parameters.LoadYaml(dir.File("missing.yaml")), ConfigError);
  // Found by fuzz/ (nbv_fuzz_yaml): a key that is itself a list used to escape as yaml-cpp's
  // "bad conversion".
  testing::WriteText(dir.File("list_key.yaml"), "shell:\n  ? [a, b]\n  : 1\n");
  CHECK_THROWS_WITH(parameters.LoadYaml(dir.File("list_key.yaml")),
                    Catch::Contains("list_key.yaml:2") && Catch::Contains("parameter name"));
  CHECK_THROWS_WITH(parameters.Set("count"), Catch::Contains("expected key=value"));
}

}  // namespace
}  // namespace nbv
