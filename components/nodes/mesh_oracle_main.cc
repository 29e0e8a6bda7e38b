// SPDX-License-Identifier: Apache-2.0
// The mesh_oracle executable: the component (components/nodes/mesh_oracle_node.h) in a process of
// its own.
#include "components/nodes/mesh_oracle_node.h"

int main(int argc, char** argv) {
  return nbv::components::RunComponentMain(argc, argv, nbv::components::MeshOracleComponent());
}
