// SPDX-License-Identifier: Apache-2.0
// The vin_scorer executable: the component (components/vin_scorer/vin_scorer_node.h) in a process
// of its own.
#include "components/vin_scorer/vin_scorer_node.h"

int main(int argc, char** argv) {
  return nbv::components::RunComponentMain(argc, argv, nbv::components::VinScorerComponent());
}
