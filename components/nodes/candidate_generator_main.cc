// SPDX-License-Identifier: Apache-2.0
// The candidate_generator executable: the component (components/nodes/candidate_generator_node.h)
// in a process of its own.
#include "components/nodes/candidate_generator_node.h"

int main(int argc, char** argv) {
  return nbv::components::RunComponentMain(
      argc, argv, nbv::components::CandidateGeneratorComponent());
}
