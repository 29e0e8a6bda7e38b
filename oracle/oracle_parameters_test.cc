// SPDX-License-Identifier: Apache-2.0
#include "oracle/oracle_parameters.h"

#include <catch2/catch.hpp>

namespace nbv::oracle {
namespace {

std::string Signature(const std::vector<std::string>& assignments, bool with_other_parameters) {
  LabelerOptions labeler;
  ParameterSet parameters;
  RegisterParameters(&labeler, &parameters);
  double lease_s = 3;  // what a component registers beside the labeler's parameters
  if (with_other_parameters) parameters.Add("lease_s", &lease_s, "not a labeler parameter");
  for (const std::string& assignment : assignments) parameters.Set(assignment);
  return LabelerConfigSignature(parameters);
}

TEST_CASE("LabelerConfigSignature covers what changes a label and nothing else", "[oracle]") {
  const std::string base = Signature({}, false);
  CHECK(base.size() == 64);
  CHECK(Signature({}, true) == base);  // a component's own parameters do not count
  CHECK(Signature({"num_threads=7"}, false) == base);
  CHECK(Signature({"mesh.cache_dir=/elsewhere"}, false) == base);
  CHECK(Signature({"lease_s=1"}, true) == base);
  CHECK(Signature({"candidates.num_candidates=31"}, false) != base);
  CHECK(Signature({"mesh.keep_ratio=0.2"}, false) != base);
  CHECK(Signature({"snippets.stride_frames=5"}, false) != base);
  CHECK(Signature({"entities.max_per_snippet=2"}, false) != base);
}

TEST_CASE("LabelerOptions::Check checks every part and the world bound", "[oracle]") {
  std::string error;
  CHECK(LabelerOptions{}.Check(&error));
  auto refused = [](const std::string& assignment) {
    LabelerOptions labeler;
    ParameterSet parameters;
    RegisterParameters(&labeler, &parameters);
    parameters.Set(assignment);
    std::string error;
    CHECK_FALSE(labeler.Check(&error));
    return error;
  };
  CHECK(refused("candidates.max_radius_m=0.1").find("CandidateOptions::max_radius_m") == 0);
  CHECK(refused("mesh.keep_ratio=0").find("keep_ratio") != std::string::npos);
  CHECK(refused("snippets.frames_per_snippet=0").find("frames_per_snippet") != std::string::npos);
  CHECK(refused("entities.margin_m=-1").find("EntityOptions::margin_m") == 0);
  CHECK(refused("scene.world_bound_m=-1") ==
        "LabelerOptions::scene.world_bound_m = -1; violated: finite, > 0");
}

}  // namespace
}  // namespace nbv::oracle
