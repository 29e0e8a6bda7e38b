// SPDX-License-Identifier: Apache-2.0
#include "util/options_check.h"

#include <catch2/catch.hpp>

TEST_CASE("OptionsCheck names the struct, fields, values and the first rule broken", "[util]") {
  std::string error;
  nbv::OptionsCheck check("RenderOptions", &error);
  check.Require(true, "a", "a > 0", 1)
      .Require(false, "z_near_m, z_far_m", "0 < z_near_m < z_far_m", 0.1, 0.05)
      .Require(false, "b", "b > 0", -1);
  CHECK_FALSE(check.ok());
  CHECK(error == "RenderOptions::z_near_m, z_far_m = 0.1, 0.05; violated: 0 < z_near_m < z_far_m");
  std::string unused;
  CHECK(nbv::OptionsCheck("Fine", &unused).Require(true, "x", "x > 0", 1).ok());
  CHECK(unused.empty());
}
