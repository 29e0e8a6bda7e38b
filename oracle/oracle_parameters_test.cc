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
}

}  // namespace
}  // namespace nbv::oracle
